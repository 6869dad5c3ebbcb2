within KaplanHydro.Units;
type MassFlowRate = Real (final quantity="MassFlowRate", final unit="kg/s") "Mass flow rate"
  annotation (Documentation(info="<html><p>Mass flow rate [kg/s].</p></html>"));
