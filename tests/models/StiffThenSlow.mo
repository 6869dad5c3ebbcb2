within;
model StiffThenSlow "A servo that is fast (0.1 s) until t = 2000 s and slow (2000 s) after it (stiff test model)"
  parameter Real T_fast = 0.1 "Time constant of the servo before t_switch [s]";
  parameter Real T_slow = 2000 "Time constant of the servo after t_switch [s]";
  parameter Real t_switch = 2000 "Time at which the servo becomes slow [s]";
  parameter Real P = 3600 "Period of the sinusoidal set-point [s]";
  Real y(start=0, fixed=true) "Servo position";
  Real h(start=0.5, fixed=true) "Reservoir state";
equation
  (if time < t_switch then T_fast else T_slow)*der(y) = sin(2*3.141592653589793*time/P) - y;
  10000*der(h) = y - h;
  annotation (experiment(StopTime=20000, Tolerance=1e-8),
    Documentation(info="<html><p>Stiff (eigenvalue -10 1/s next to -1e-4 1/s) before
t_switch and not stiff after it: the automatic Co-Simulation integrator choice must go to
the implicit method and come back to the explicit one.</p></html>"));
end StiffThenSlow;
