within KaplanHydro.Units;
type AngularVelocity = Real (final quantity="AngularVelocity", final unit="rad/s", displayUnit="rev/min") "Angular velocity"
  annotation (Documentation(info="<html><p>Angular velocity [rad/s].</p></html>"));
