within;
model PIStepTest "Open-loop step response of Control.LimitedPI (test model)"
  parameter Real e_step = 0.5 "Height of the setpoint step at t = 10 s";
  parameter Real m_step = 0 "Height of the measurement step at t = t_reverse (reverses the error if > e_step)";
  parameter Real t_reverse = 40 "Time of the measurement step [s]";
  KaplanHydro.Control.Step setpoint(height=e_step, offset=0, startTime=10);
  KaplanHydro.Control.Step measurement(height=m_step, offset=0, startTime=t_reverse);
  KaplanHydro.Control.LimitedPI pi(K=2, Ti=5, y_min=-1, y_max=3, x_start=0.1);
equation
  connect(setpoint.y, pi.u_s);
  connect(measurement.y, pi.u_m);
  annotation (experiment(StopTime=60, Tolerance=1e-6),
    Documentation(info="<html><p>Drives the controller with a setpoint step against a measurement
that is constant until t_reverse, so its output is the open-loop step response; a measurement
step larger than the setpoint step then reverses the error.</p></html>"));
end PIStepTest;
