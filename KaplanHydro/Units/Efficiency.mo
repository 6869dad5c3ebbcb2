within KaplanHydro.Units;
type Efficiency = Real (final quantity="Efficiency", final unit="1") "Efficiency"
  annotation (Documentation(info="<html><p>Efficiency [1].</p></html>"));
