within KaplanHydro.Units;
type PerUnit = Real (final quantity="PerUnit", final unit="1") "Per-unit quantity"
  annotation (Documentation(info="<html><p>A quantity in per unit of a base value stated by the component
that uses it (for example rated power, rated speed or rated flow).</p></html>"));
