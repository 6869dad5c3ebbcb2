within;
model FreeParameterTank "Tank whose outflow coefficient is determined at initialisation (test model)"
  parameter Real A(unit="m2") = 2 "Tank area";
  parameter Real h0(unit="m") = 9 "Level at which the tank is in steady state at the start";
  parameter Real Q1(unit="m3/s") = 1.5 "Inflow before the step";
  parameter Real Q2(unit="m3/s") = 2 "Inflow after the step";
  parameter Real t_step(unit="s") = 20 "Time of the inflow step";
  parameter Real k(fixed=false, start=1) "Outflow coefficient [m2.5/s], from the steady start";
  parameter Real k_double = 2*k "A parameter bound to the free one";
  Real Q_in(unit="m3/s") "Inflow";
  Real h(unit="m", start=h0, fixed=true) "Level";
  Real Q_out(unit="m3/s") "Outflow";
initial equation
  der(h) = 0;
equation
  Q_in = if time < t_step then Q1 else Q2;
  Q_out = k*sqrt(h);
  A*der(h) = Q_in - Q_out;
  annotation (experiment(StopTime=300, Interval=0.5, Tolerance=1e-06),
    Documentation(info="<html><p>h starts at h0 (fixed) and der(h) = 0 there: the initialisation
determines k = Q1/sqrt(h0) = 0.5. After the inflow step the level settles at
(Q2/k)<sup>2</sup> = h0&middot;(Q2/Q1)<sup>2</sup> = 16 m.</p></html>"));
end FreeParameterTank;
