within;
model SteadyTank "Tank with a square-root outflow and a first-order lag, started in steady state (test model)"
  parameter Real A(unit="m2") = 2 "Tank area";
  parameter Real k = 0.5 "Outflow coefficient [m2.5/s]: Q_out = k*sqrt(h)";
  parameter Real T(unit="s") = 5 "Time constant of the level sensor";
  parameter Real Q1(unit="m3/s") = 1 "Inflow before the step";
  parameter Real Q2(unit="m3/s") = 1.5 "Inflow after the step";
  parameter Real t_step(unit="s") = 50 "Time of the inflow step";
  Real Q_in(unit="m3/s") "Inflow";
  Real h(unit="m", start=1) "Level";
  Real y(unit="m", start=0) "Measured level";
initial equation
  der(h) = 0;
  der(y) = 0;
equation
  Q_in = if time < t_step then Q1 else Q2;
  A*der(h) = Q_in - k*sqrt(h);
  T*der(y) = h - y;
  annotation (experiment(StopTime=150, Interval=0.5, Tolerance=1e-06),
    Documentation(info="<html><p>A steady-state start: der(h) = der(y) = 0 at t = 0 gives
h = y = (Q1/k)<sup>2</sup> = 4 m. The start values are only guesses.</p></html>"));
end SteadyTank;
