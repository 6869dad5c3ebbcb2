within KaplanHydro.Units;
type Density = Real (final quantity="Density", final unit="kg/m3", min=0) "Density"
  annotation (Documentation(info="<html><p>Density [kg/m3].</p></html>"));
