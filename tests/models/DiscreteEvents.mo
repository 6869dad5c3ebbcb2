within;
model DiscreteEvents "edge, change, pre, initial(), elsewhen and sample(start, interval) on x = sin(time) (test model)"
  Real x(start = 0, fixed = true) "x = sin(time)";
  Boolean up "x > 0.5";
  Integer n_rise(start = 0) "Rising edges of up";
  Integer n_change(start = 0) "Changes of up";
  discrete Real t_rise(start = -1) "Time of the last rising edge of up [s]";
  discrete Real x_init(start = -1) "x + 2 at initialisation";
  Integer m(start = 0) "1 at initialisation, times 10 at each rise of up, plus 1 when time > 7";
  Integer n_sample(start = 0) "Ticks of sample(1, 2)";
  Integer level "2 while up, else 1";
  Integer n_any(start = 0) "Firings of when {x > 0.9, x < -0.9}";
equation
  der(x) = cos(time);
  up = x > 0.5;
  level = if up then 2 else 1;
  when edge(up) then
    n_rise = pre(n_rise) + 1;
    t_rise = time;
  end when;
  when change(up) then
    n_change = pre(n_change) + 1;
  end when;
  when initial() then
    x_init = x + 2;
  end when;
  when initial() then
    m = 1;
  elsewhen up then
    m = pre(m)*10;
  elsewhen time > 7 then
    m = pre(m) + 1;
  end when;
  when sample(1, 2) then
    n_sample = pre(n_sample) + 1;
  end when;
  when {x > 0.9, x < -0.9} then
    n_any = pre(n_any) + 1;
  end when;
  annotation (experiment(StopTime = 10, Tolerance = 1e-10),
    Documentation(info = "<html><p>x = sin(t) rises through 0.5 at pi/6 + 2 pi k and falls at
5 pi/6 + 2 pi k; sample(1, 2) ticks at 1, 3, 5, 7, 9; x rises above 0.9 at asin(0.9) + 2 pi k
and falls below -0.9 at pi + asin(0.9) + 2 pi k.</p></html>"));
end DiscreteEvents;
