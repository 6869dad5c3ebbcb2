within KaplanHydro.Units;
type Volume = Real (final quantity="Volume", final unit="m3") "Volume"
  annotation (Documentation(info="<html><p>Volume [m3].</p></html>"));
