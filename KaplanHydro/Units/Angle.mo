within KaplanHydro.Units;
type Angle = Real (final quantity="Angle", final unit="rad", displayUnit="deg") "Angle"
  annotation (Documentation(info="<html><p>Angle [rad].</p></html>"));
