within KaplanHydro.Units;
type PressureDifference = Real (final quantity="Pressure", final unit="Pa", displayUnit="kPa", nominal=1e5) "Pressure difference"
  annotation (Documentation(info="<html><p>Pressure difference [Pa].</p></html>"));
