within KaplanHydro.Components.Turbines;
block Servomotor "Gate or blade servomotor: first-order lag with rate limits and position limits"
  parameter KaplanHydro.Units.Time T = 0.2 "Time constant of the position loop"
    annotation (Dialog(group="Dynamics"));
  parameter Real rate_open = 0.1 "Largest opening rate [1/s] (full stroke in 1/rate_open seconds)"
    annotation (Dialog(group="Dynamics"));
  parameter Real rate_close = 0.1 "Largest closing rate [1/s], a positive number"
    annotation (Dialog(group="Dynamics"));
  parameter Real x_min = 0 "Lowest position [1]" annotation (Dialog(group="Limits"));
  parameter Real x_max = 1 "Highest position [1]" annotation (Dialog(group="Limits"));
  parameter Real x_start = 0.5 "Position at the start [1], within [x_min, x_max]"
    annotation (Dialog(tab="Initialization"));

  KaplanHydro.Interfaces.RealInput u "Commanded position [1]"
    annotation (Placement(transformation(extent={{-140,-20},{-100,20}})));
  KaplanHydro.Interfaces.RealOutput x "Position [1]"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));

  Real x_state(start=x_start, fixed=true) "Position [1]";
  Real u_limited "Command limited to [x_min, x_max]";
  Real v "Stroke rate [1/s]";

equation
  assert(T > 0, "Servomotor: time constant T = " + String(T) + " s must be positive");
  assert(rate_open > 0 and rate_close > 0, "Servomotor: rate limits rate_open = " + String(rate_open)
    + " and rate_close = " + String(rate_close) + " 1/s must be positive");
  assert(x_max > x_min, "Servomotor: position limits x_min = " + String(x_min) + " and x_max = " + String(x_max)
    + " must satisfy x_min < x_max");
  assert(x_start >= x_min and x_start <= x_max, "Servomotor: start position x_start = " + String(x_start)
    + " lies outside [x_min, x_max]");

  u_limited = min(max(u, x_min), x_max);
  v = min(max((u_limited - x_state)/T, -rate_close), rate_open);
  der(x_state) = v;
  x = x_state;

  annotation (
    defaultComponentName="servo",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{-70,30},{30,-30}}, lineColor={0,0,0}, fillColor={215,215,215}, fillPattern=FillPattern.Solid),
        Rectangle(extent={{-20,30},{-10,-30}}, lineColor={0,0,0}, fillColor={95,95,95}, fillPattern=FillPattern.Solid),
        Rectangle(extent={{-10,5},{80,-5}}, lineColor={0,0,0}, fillColor={95,95,95}, fillPattern=FillPattern.Solid),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-110},{150,-150}}, textString="T=%T", textColor={0,0,0})}),
    Documentation(info="<html>
<p>Hydraulic servomotor of the wicket gate or of the runner blades, positions per unit of the
stroke:</p>
<p>dx/dt = min(max((min(max(u, x_min), x_max) &minus; x)/T, &minus;rate_close), rate_open),
x(0) = x_start.</p>
<p>For small errors the servo is a first-order lag of time constant T; for large ones its speed
is limited by the oil flow to rate_open and rate_close (full stroke in 1/rate seconds). Limiting
the command to [x_min, x_max] keeps the position within its limits without events, because a
first-order lag starting inside the limits never leaves them.</p>
<h4>Typical values</h4>
<ul>
<li>Wicket gate: T of 0.1&ndash;0.5 s, full stroke in 5&ndash;15 s (rates 0.07&ndash;0.2 /s), closing
usually slower than water hammer would allow opening.</li>
<li>Runner blades: much slower, a full stroke in 20&ndash;60 s and T of several seconds, which is
why a Kaplan unit runs off-cam for tens of seconds after a gate step (GovHydro4 uses a
typical blade time constant of 100 s).</li>
</ul>
</html>"));
end Servomotor;
