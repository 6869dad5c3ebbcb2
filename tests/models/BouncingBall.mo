within;
model BouncingBall "Ball dropped from rest that bounces with restitution e: when h < 0 then reinit(v, -e*pre(v)) (test model)"
  parameter Real h0 = 1 "Drop height [m]";
  parameter Real e = 0.8 "Coefficient of restitution";
  parameter Real g = 9.81 "Gravitational acceleration [m/s2]";
  Real h(start = h0, fixed = true) "Height above the ground [m]";
  Real v(start = 0, fixed = true) "Velocity, upwards positive [m/s]";
  Integer n(start = 0) "Number of bounces so far";
  discrete Real t_bounce(start = -1) "Time of the last bounce [s]";
equation
  der(h) = v;
  der(v) = -g;
  when h < 0 then
    reinit(v, -e*pre(v));
    n = pre(n) + 1;
    t_bounce = time;
  end when;
  annotation (experiment(StopTime = 2.7, Tolerance = 1e-10),
    Documentation(info = "<html><p>Free fall from h0 at rest; every impact reverses and scales the
velocity by e. Closed form: the first impact at t1 = sqrt(2 h0/g), impact k+1 a flight time
2 e^k g t1/g later; the impacts accumulate at t1 (1 + e)/(1 - e) (4.06 s here), so the experiment
stops at 2.7 s after five bounces.</p></html>"));
end BouncingBall;
