within;
model StiffServoReservoir "A 0.1 s servo driving a 10 h reservoir lag over a day (stiff test model)"
  parameter Real T_servo = 0.1 "Time constant of the servo [s]";
  parameter Real T_res = 36000 "Time constant of the reservoir [s]";
  parameter Real P = 21600 "Period of the sinusoidal set-point [s]";
  parameter Real h_start = 0.5 "Initial reservoir state";
  Real u "Set-point of the servo";
  Real y(start=0, fixed=true) "Servo position";
  Real h(start=h_start, fixed=true) "Reservoir state";
equation
  u = sin(2*3.141592653589793*time/P);
  T_servo*der(y) = u - y;
  T_res*der(h) = y - h;
  annotation (experiment(StopTime=86400, Tolerance=1e-8),
    Documentation(info="<html><p>Two linear first-order lags in series with time constants
0.1 s and 10 h (eigenvalues -10 1/s and -2.8e-5 1/s) under a 6 h sinusoidal set-point: once the
servo's start-up transient has decayed the solution is smooth on the slow time scale, but an
explicit integrator stays bounded to steps below about 0.33 s by the servo's eigenvalue. Being
linear with a sinusoidal input, it has a closed-form solution.</p></html>"));
end StiffServoReservoir;
