within;
model SampledPI "First-order plant under a PI controller sampled with when sample(0, Ts) (test model)"
  parameter Real Ts = 0.1 "Sampling interval [s] (fixed when the FMU is built: a constant of the FMU)";
  parameter Real K = 2 "Proportional gain";
  parameter Real Ti = 0.5 "Integral time [s]";
  parameter Real T = 1 "Plant time constant [s]";
  parameter Real r = 1 "Setpoint";
  Real y(start = 0, fixed = true) "Plant output";
  discrete Real e(start = 0) "Sampled control error";
  discrete Real I(start = 0) "Integral of the error (rectangle rule)";
  discrete Real u(start = 0) "Controller output, held between samples";
  Integer k(start = 0) "Number of samples taken";
equation
  T*der(y) = -y + u;
  when sample(0, Ts) then
    e = r - y;
    I = pre(I) + Ts*e;
    u = K*(e + I/Ti);
    k = pre(k) + 1;
  end when;
  annotation (experiment(StopTime = 3, Tolerance = 1e-10),
    Documentation(info = "<html><p>At t_k = k Ts: e_k = r - y(t_k), I_k = I_(k-1) + Ts e_k,
u_k = K (e_k + I_k/Ti); u is held until the next sample and the plant T dy/dt = -y + u
integrates it.</p></html>"));
end SampledPI;
