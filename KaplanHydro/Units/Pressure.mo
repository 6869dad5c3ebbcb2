within KaplanHydro.Units;
type Pressure = Real (final quantity="Pressure", final unit="Pa", displayUnit="bar", nominal=1e5) "Pressure"
  annotation (Documentation(info="<html><p>Pressure [Pa].</p></html>"));
