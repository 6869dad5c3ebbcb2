within;
model LagChain "A chain of N equal first-order lags driven by a unit step, written with an array and a for loop (test model)"
  parameter Integer N = 3 "Number of lags";
  parameter Real T = 0.5 "Time constant of each lag";
  parameter Real tau[N] = fill(T, N) "Time constant of each lag, as an array parameter";
  Real x[N](each start = 0, each fixed = true) "Lag outputs";
  Real y[N] "Copies of the outputs (an array equation)";
  Real last "The last lag's output";
equation
  tau[1]*der(x[1]) = 1 - x[1];
  for i in 2:N loop
    tau[i]*der(x[i]) = x[i - 1] - x[i];
  end for;
  y = x;
  last = x[end];
  annotation (experiment(StopTime=10, Tolerance=1e-8),
    Documentation(info="<html><p>x<sub>1</sub> follows a unit step, x<sub>i</sub> follows x<sub>i-1</sub>, each with time
constant T: x<sub>n</sub>(t) = 1 &minus; e<sup>&minus;t/T</sup> &Sigma;<sub>k&lt;n</sub> (t/T)<sup>k</sup>/k!.</p></html>"));
end LagChain;
