within KaplanHydro.Units;
type Power = Real (final quantity="Power", final unit="W", displayUnit="MW") "Power"
  annotation (Documentation(info="<html><p>Power [W].</p></html>"));
