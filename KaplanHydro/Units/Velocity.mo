within KaplanHydro.Units;
type Velocity = Real (final quantity="Velocity", final unit="m/s") "Velocity"
  annotation (Documentation(info="<html><p>Velocity [m/s].</p></html>"));
