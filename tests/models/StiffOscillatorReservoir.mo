within;
model StiffOscillatorReservoir "A 0.5 s damped oscillation next to a 10 h reservoir lag over a day (stiff test model)"
  parameter Real f_fast = 2 "Natural frequency of the fast mode [Hz]";
  parameter Real zeta = 0.2 "Damping ratio of the fast mode";
  parameter Real T_res = 36000 "Time constant of the reservoir [s]";
  parameter Real P = 21600 "Period of the sinusoidal set-point [s]";
  final parameter Real w = 2*3.141592653589793*f_fast "Natural angular frequency [rad/s]";
  Real q(start=0, fixed=true) "Fast mode, driven by the set-point";
  Real v(start=0, fixed=true) "Rate of the fast mode";
  Real h(start=0.5, fixed=true) "Reservoir state";
equation
  der(q) = v;
  der(v) = w^2*(sin(2*3.141592653589793*time/P) - q) - 2*zeta*w*v;
  T_res*der(h) = q - h;
  annotation (experiment(StopTime=86400, Tolerance=1e-8),
    Documentation(info="<html><p>A lightly damped second-order mode of period 0.5 s
(eigenvalues -2.5 +- 12.3i 1/s, like a pipe's acoustic mode) under a 6 h sinusoidal
set-point, feeding a 10 h first-order lag. Linear with a sinusoidal input, it has a
closed-form solution.</p></html>"));
end StiffOscillatorReservoir;
