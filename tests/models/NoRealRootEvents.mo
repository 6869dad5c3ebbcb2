within;
model NoRealRootEvents "NoRealRoot whose block is also read by an event indicator and a when-clause (test model)"
  parameter Real t_end(unit="s") = 0.999 "Time after which z*z = t_end - time has no real solution";
  Real z(start = 1) "Unknown of the nonlinear block z*z = t_end - time";
  Real x(start = 0, fixed = true) "State driven by z, so that the derivatives need the block";
  Real w "Reads z through a relation: an event indicator computed on the block";
  Integer n(start = 0, fixed = true) "Times z fell below 0.25: a discrete update computed on the block";
equation
  z*z = t_end - time;
  der(x) = z;
  w = if z > 0.5 then z else 0.5;
  when z < 0.25 then
    n = pre(n) + 1;
  end when;
  annotation (experiment(StopTime=3, Interval=0.01, Tolerance=1e-06),
    Documentation(info="<html><p>The model NoRealRoot (z = sqrt(t_end - t), no real solution after
t_end) with the block also solved by the event indicators (the relations z &gt; 0.5 and z &lt; 0.25),
by the discrete update of n and by the directional derivatives, so that each of those paths can be
called at a time after t_end on its own.</p></html>"));
end NoRealRootEvents;
