within KaplanHydro.Units;
type Area = Real (final quantity="Area", final unit="m2") "Area"
  annotation (Documentation(info="<html><p>Area [m2].</p></html>"));
