within;
model SlowRoot "Nonlinear equations with triple roots: Newton converges only linearly (test model)"
  parameter Real k = 1e6 "Scale of the cubic residuals: Newton (stopping at residual 1e-12) ends within 1e-6 of a root";
  parameter Real c = 1e-9 "Linear part of the residuals: keeps each root simple (a regular Jacobian at the root)";
  parameter Real y_start = 0 "Start value of y, where the start problem's Newton iteration begins";
  Real z(start = 0) "Unknown of the run-time block k*(z - time)^3 + c*(z - time) = 0 (root z = time)";
  Real x(start = 0, fixed = true) "State driven by z, so that the derivatives need the block";
  Real y(start = y_start) "State fixed by the initial equation k*y^3 + c*y = 0 (root y = 0)";
initial equation
  k*y^3 + c*y = 0;
equation
  k*(z - time)^3 + c*(z - time) = 0;
  der(x) = z;
  der(y) = 0;
  annotation (experiment(StopTime=1, Interval=0.1, Tolerance=1e-06),
    Documentation(info="<html><p>At a triple root Newton's method converges linearly: each iteration
multiplies the distance e to the root by 2/3, and the residual k&middot;e<sup>3</sup> falls below the
iteration's stopping threshold 1e-12 once |e| &lt; (1e-12/k)<sup>1/3</sup> = 1e-6 (k = 1e6). The
linear part c&middot;e (c = 1e-9, a thousandth of the cubic part there) keeps the Jacobian regular at
the root itself, so that a Newton iteration that starts on the root stays there. The
scaled Newton step there is |e|/3/(1 + |z|), between about 1e-7 and 3.4e-7: a solve that is
accepted at a relative tolerance of 1e-6 and refused at 1e-9. z starts at its root (z = time = 0) and
y at y_start: with the default 0 the start is exact, with y_start = 1 the start problem's Newton
iteration ends at the same distance from the root y = 0.</p></html>"));
end SlowRoot;
