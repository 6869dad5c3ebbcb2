within KaplanHydro.Units;
type Length = Real (final quantity="Length", final unit="m") "Length"
  annotation (Documentation(info="<html><p>Length [m].</p></html>"));
