within KaplanHydro.Units;
type AngularAcceleration = Real (final quantity="AngularAcceleration", final unit="rad/s2") "Angular acceleration"
  annotation (Documentation(info="<html><p>Angular acceleration [rad/s2].</p></html>"));
