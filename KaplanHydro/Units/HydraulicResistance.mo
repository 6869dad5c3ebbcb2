within KaplanHydro.Units;
type HydraulicResistance = Real (final quantity="HydraulicResistance", final unit="Pa.s2/m6") "Quadratic hydraulic loss coefficient (pressure drop per squared volume flow rate)"
  annotation (Documentation(info="<html><p>Quadratic hydraulic loss coefficient (pressure drop per squared volume flow rate) [Pa.s2/m6].</p></html>"));
