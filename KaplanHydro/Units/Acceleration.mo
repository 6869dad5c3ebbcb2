within KaplanHydro.Units;
type Acceleration = Real (final quantity="Acceleration", final unit="m/s2") "Acceleration"
  annotation (Documentation(info="<html><p>Acceleration [m/s2].</p></html>"));
