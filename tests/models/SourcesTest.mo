within;
model SourcesTest "Control.Constant, Step and Ramp side by side, each integrated once (test model)"
  KaplanHydro.Control.Constant const(k=6);
  KaplanHydro.Control.Step step(height=0.1, offset=1.247, startTime=50);
  KaplanHydro.Control.Ramp ramp(height=-2, duration=20, offset=1, startTime=30);
  Real x_step(start=0, fixed=true) "Integral of step.y";
  Real x_ramp(start=0, fixed=true) "Integral of ramp.y";
equation
  // The integrals give the model states, without which rumoca 0.10.2's native simulator
  // evaluates time-dependent outputs only once.
  der(x_step) = step.y;
  der(x_ramp) = ramp.y;
  annotation (experiment(StopTime=100, Tolerance=1e-6),
    Documentation(info="<html><p>Signal sources with the integrals of their outputs.</p></html>"));
end SourcesTest;
