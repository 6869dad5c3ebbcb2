within KaplanHydro.Units;
type Mass = Real (final quantity="Mass", final unit="kg", min=0) "Mass"
  annotation (Documentation(info="<html><p>Mass [kg].</p></html>"));
