within KaplanHydro.Units;
type Height = Real (final quantity="Length", final unit="m") "Height of a water column"
  annotation (Documentation(info="<html><p>Height of a water column [m].</p></html>"));
