within KaplanHydro.Examples;
model LoadRejectionGoverned
  "Reference Kaplan unit at near full load on a grid: the breaker opens, the governor closes the gate by its two-stage closing law (overspeed and water hammer)"
  // The turbine's flow is an iteration variable of the start (the elastic pipe gives the turbine a pressure, not a
  // flow): it starts at Q_op, where it is.
  // Two-stage closing law: fast down to gate 0.6, where the flow reacts little to the gate, then the single-stage rate.
  extends KaplanHydro.Examples.BaseClasses.PartialGovernedKaplanUnit(y_op=0.9, generator(Km=Km),
    turbine(Q(start=Q_op)), governor(rate_close=0.25, g_break=0.6, rate_close_slow=0.1));

  parameter KaplanHydro.Units.Time t_open = 5 "Time at which the breaker opens" annotation (Dialog(group="Load rejection"));
  parameter KaplanHydro.Units.RotationalDampingConstant Km = 0.005*unit.P_r/unit.w_r^2
    "Bearing and windage friction of the unit: 0.5 % of the rated power at rated speed" annotation (Dialog(group="Rotor"));
  parameter KaplanHydro.Units.Velocity a = 1000 "Wave speed in the water passage" annotation (Dialog(group="Water passage"));

  KaplanHydro.Components.Waterway.ElasticPenstock penstock(N=10, L=unit.L_water, A=unit.A_water, Cf=0, a=a,
    H_a_start=unit.H_r, Q_start=Q_op) "Water passage of the unit, elastic (2L/a = 0.12 s, Tw = 1.5 s)"
    annotation (Placement(transformation(extent={{-40,-10},{-20,10}})));
  KaplanHydro.Components.Electrical.Breaker breaker(t_open=t_open) "Generator breaker"
    annotation (Placement(transformation(extent={{30,-50},{50,-30}})));
  KaplanHydro.Components.Electrical.InfiniteBus grid(P_base=unit.P_r, P_start=(P_op - Km*unit.w_r^2)/unit.P_r)
    "Grid, starting at the unit's shaft power less the friction loss"
    annotation (Placement(transformation(extent={{70,-50},{90,-30}})));

  KaplanHydro.Units.PerUnit n_pu = generator.w/unit.w_r "Speed in per unit of the rated speed";
  KaplanHydro.Units.PerUnit dh_pu = (penstock.p[penstock.N] - environment.p_atm)/(environment.rho*environment.g*unit.H_r) - 1
    "Pressure rise at the turbine inlet in per unit of the static head H_r";

equation
  connect(dam.port_b, penstock.port_a) annotation (Line(points={{-50,4},{-46,4},{-46,0},{-40,0}}, color={0,127,255}));
  connect(penstock.port_b, turbine.port_a) annotation (Line(points={{-20,0},{0,0}}, color={0,127,255}));
  connect(generator.port, breaker.port_a) annotation (Line(points={{20,-40},{30,-40}}, color={0,0,255}));
  connect(breaker.port_b, grid.port) annotation (Line(points={{50,-40},{70,-40}}, color={0,0,255}));

  annotation (
    experiment(StopTime=30, Interval=0.05, Tolerance=1e-06),
    Documentation(info="<html>
<p>Load rejection of the <a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">reference Kaplan unit</a> at near full
load: the unit (gate 0.9 on the cam, 29.0 MW shaft power, 0.5 % of it lost in bearing and windage friction) runs on an
<a href=\"modelica://KaplanHydro.Components.Electrical.InfiniteBus\">InfiniteBus</a> through a
<a href=\"modelica://KaplanHydro.Components.Electrical.Breaker\">Breaker</a>, which opens at t = 5 s. The water passage is
an <a href=\"modelica://KaplanHydro.Components.Waterway.ElasticPenstock\">ElasticPenstock</a> (L_water = 60 m, A_water = 34 m<sup>2</sup>,
a = 1000 m/s, N = 10 volumes, no friction; T<sub>w</sub> = 1.5 s, wave reflection time 2L/a = 0.12 s). Governor, cam and
blade servo are those of <a href=\"modelica://KaplanHydro.Examples.BaseClasses.PartialGovernedKaplanUnit\">PartialGovernedKaplanUnit</a>.</p>
<h4>What one sees</h4>
<p>The unit starts at rest: the grid takes the shaft power less the friction loss at the steady angle
&delta;<sub>0</sub> = asin(P_start&middot;X/(E&middot;V)). When the breaker opens the rotor accelerates at first at 1/(2H) = 0.17 pu/s;
within a fraction of a second the governor's proportional part drives the gate setpoint below the gate and the gate closes at its
closing rate limits: 0.25 /s down to the break point 0.6 (reached at t = 6.35 s), then 0.1 /s, reaching zero at t = 12.7 s;
the blades follow the cam at their own rate (1/30 /s). The speed rises until the runner's torque vanishes with the flow
and peaks at <b>n = 1.525 pu (208 rpm) at t = 11.9 s</b>, well below the runaway speed of the chart (2.7&ndash;3.1 times the
rated unit speed); afterwards only the friction brakes the free rotor. Decelerating the water column raises the pressure
at the turbine inlet by up to <b>26.9 % of the static head</b> (variable <code>dh_pu</code>) at t = 6.4 s, at the end of the
fast stage; the pressure waves (period 4L/a = 0.24 s) ride on this rigid-column surge.</p>
<h4>Limits</h4>
<p>The default closing law keeps the pressure rise below 30 % of the static head and the speed below <b>1.55 pu</b>, not
below the 1.5 pu often asked for: with this unit's low inertia (H = 3 s) a closure slow enough for the water column
(T<sub>w</sub> = 1.5 s) lets the runner deliver about 1.8 times the rotor's rated kinetic energy before its torque is gone,
and during the first second the shaft power even rises (29 &rarr; 32.5 MW) as speed and pressure grow while the flow has
barely moved. Both 1.5 pu and 30 % are met only at the edge (1.498 pu at 29.4 %, table below), which leaves no margin for
a real unit; a larger inertia (a flywheel, H &asymp; 4 s) or a pressure relief valve are the built answers.</p>
<h4>Closing law and limits</h4>
<p>With one closing rate (<code>governor.g_break = 0</code>) the two design limits of a load rejection, speed below 1.5 pu and pressure rise below 30 % of
the static head, cannot both be met by this unit: measured with this example,</p>
<table border=\"1\" cellspacing=\"0\" cellpadding=\"2\">
<tr><th>governor.rate_close [1/s]</th><th>full stroke</th><th>max speed [pu]</th><th>max pressure rise [% of H_r]</th></tr>
<tr><td>0.1</td><td>10 s</td><td>1.67</td><td>26</td></tr>
<tr><td>0.125</td><td>8 s</td><td>1.59</td><td>33</td></tr>
<tr><td>0.15</td><td>6.7 s</td><td>1.53</td><td>41</td></tr>
<tr><td>0.2</td><td>5 s</td><td>1.44</td><td>58</td></tr>
</table>
<p>The Kaplan runner keeps delivering torque far above rated speed and its flow falls fastest in the last part of the
stroke (at gate 0.1 the flow drops by 27 m<sup>3</sup>/s per second against 10 m<sup>3</sup>/s per second at the start), so a
faster closure buys speed with pressure.</p>
<h4>Two-stage closing law</h4>
<p>Built units answer this with a two-stage closing law, fast down to a break point and slow near closed, which the
governor offers (<code>governor.g_break</code>, <code>governor.rate_close_slow</code>; see
<a href=\"modelica://KaplanHydro.Control.Governors.DroopPIDGovernor\">DroopPIDGovernor</a>). Measured with this example
(rtol 1e-6; fast rate, break point, slow rate):</p>
<table border=\"1\" cellspacing=\"0\" cellpadding=\"2\">
<tr><th>rate_close [1/s]</th><th>g_break</th><th>rate_close_slow [1/s]</th><th>max speed [pu]</th><th>max pressure rise [% of H_r]</th></tr>
<tr><td>0.15</td><td>0.45</td><td>0.09</td><td>1.569</td><td>24.5</td></tr>
<tr><td>0.2</td><td>0.6</td><td>0.1</td><td>1.548</td><td>26.0</td></tr>
<tr><td>0.25</td><td>0.6</td><td>0.1</td><td>1.525 (default)</td><td>26.9 (default)</td></tr>
<tr><td>0.2</td><td>0.5</td><td>0.1</td><td>1.513</td><td>28.0</td></tr>
<tr><td>0.22</td><td>0.52</td><td>0.105</td><td>1.498</td><td>29.4</td></tr>
<tr><td>0.25</td><td>0.56</td><td>0.105</td><td>1.498</td><td>30.1</td></tr>
<tr><td>0.3</td><td>0.55</td><td>0.115</td><td>1.465</td><td>34.4</td></tr>
</table>
<p>The two stages lower the overspeed by about 0.15 pu at the same pressure rise (1.52 pu against 1.67 pu at 27 %), but
in a sweep of some 70 settings (fast rate 0.15&ndash;0.5 /s, break point 0.2&ndash;0.7, slow rate 0.04&ndash;0.12 /s) the two
limits are met together only at their edge (1.498 pu with 29.4 %), without margin. The pressure peaks where a stage
ends: at the break point (the fast stage decelerates the column hardest there) and just before closure (the slow stage
sets it, 26 % at 0.1 /s, 29 % at 0.11 /s). The speed is bounded from below by what the runner delivers before the flow
has gone: in the first second after the opening the shaft power rises above its start value (the speed and the
rising pressure increase the runner's power per unit flow while the flow has barely moved), and the blades follow the
cam at only 1/30 /s, so the rigid-column estimate of about 1.3 pu (flow falling at a constant 0.2 /s from the first
instant, power proportional to the flow) is not reached. Meeting both limits with margin needs more than the gate's
closing law (e.g. faster blade closing, a larger inertia, or a pressure relief valve). The example therefore keeps the
single 10 s closure, which meets the pressure limit with margin; its test accepts a speed below 1.7 pu, the single-rate
trade-off is tested, and so is the two-stage law's lower overspeed at the same pressure limit.</p>
<p>After the opening the breaker passes no power; the infinite bus behind it keeps integrating its angle from the
frequency the breaker reports (the generator's), which has no meaning for the dead bus and is not passed back.</p>
</html>"));
end LoadRejectionGoverned;
