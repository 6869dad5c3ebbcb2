within KaplanHydro.Examples;
model DamLevelControl "Dam-level control with a limited PI acting on the wicket gate (thesis section 4.2.3, Figs 4.2, 4.6-4.9)"
  extends KaplanHydro.Examples.BaseClasses.PartialOperatingPoint(h_op=h_set, dam(h_start=h_start));

  parameter KaplanHydro.Units.Height h_set = 6 "Dam-level setpoint (thesis section 4.2.3)"
    annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.Height h_start = 5.5 "Initial dam level, below h_set so that the gate saturates"
    annotation (Dialog(group="Initialization"));

  KaplanHydro.Control.Constant setpoint(k=h_set) "Dam-level setpoint"
    annotation (Placement(transformation(extent={{-66,60},{-46,80}})));
  KaplanHydro.Control.LimitedPI pi(
    K=36.9,
    Ti=1554,
    y_min=0.43,
    y_max=1.4,
    x_start=delta_op) "Dam-level controller commanding the gate angle"
    annotation (Placement(transformation(extent={{-40,60},{-20,80}})));

equation
  connect(setpoint.y, pi.u_s)
    annotation (Line(points={{-45,70},{-42,70}}, color={0,0,127}));
  connect(dam.level, pi.u_m)
    annotation (Line(points={{-49,26},{-30,26},{-30,58}}, color={0,0,127}));
  connect(pi.y, gate.delta_in)
    annotation (Line(points={{-19,70},{0,70},{0,26}}, color={0,0,127}));

  annotation (
    experiment(StopTime=400000, Interval=100, Tolerance=1e-06),
    Documentation(info="<html>
<p>The dam-level control loop of thesis Fig. 4.2: a
<a href=\"modelica://KaplanHydro.Control.LimitedPI\">LimitedPI</a> compares the dam level
<code>dam.level</code> with the setpoint h_set = 6 m and commands the wicket-gate angle.
A larger angle moves the vanes away from their optimum (&delta;<sub>0</sub> = 25&deg;),
raises the gate loss and so throttles the outflow: the level rises. The controller output
is limited to [0.43, 1.4] rad as in the thesis (1.4 rad &asymp; 80&deg; end stop; 0.43 rad
&asymp; 24&deg;, just below the optimum, which keeps the loop on the monotonic branch of the
U-shaped loss curve 2 &minus; cos(&delta; &minus; &delta;<sub>0</sub>), where linear design applies).
The thesis rounds 80&deg; to 1.4 rad; the gate's end stop is exactly 80&deg; = 1.3963 rad, so
while the controller output sits at 1.4 rad the gate clips it to 1.3963 rad.</p>
<h4>Inflow</h4>
<p>The thesis does not state the inflow of its closed-loop runs. It is chosen here, as in
<a href=\"modelica://KaplanHydro.Examples.GateStepResponse\">GateStepResponse</a>, so that
h_set is the steady level at the operating-point gate angle &delta;_op = 1.247 rad, the
point where the controller was designed: Q_op = 110.67 m<sup>3</sup>/s, the positive root
of &rho;gh_set = C(&delta;_op)&middot;Q<sup>2</sup> + b&middot;Q (see there). The
controller's integral part starts at &delta;_op, so a start at h_set would be a
bumpless steady state.</p>
<p>With this inflow the gate can hold steady levels only between 5.81 m (&delta; = 0.43 rad)
and 6.07 m (&delta; = 1.4 rad): the gate is a weak actuator for the level, which is why the
loop saturates easily.</p>
<h4>Scenario</h4>
<p>The dam starts at h_start = 5.5 m, below the setpoint. The controller demands more
than the end stop, the output saturates at 1.4 rad and the level rises slowly (time
constant about 20 600 s) towards 6 m. Without anti-windup the integral part grows during
the saturated phase and the level overshoots the setpoint (the peak of thesis Fig. 4.6);
with the default back-calculation it does not.</p>
<h4>Controller parameters</h4>
<p>The defaults K = 36.9 rad/m, Ti = 1554 s follow the thesis's procedure on this
library's plant: the step of <a href=\"modelica://KaplanHydro.Examples.GateStepResponse\">GateStepResponse</a>
identifies G<sub>0</sub> = 0.474/(1 + 20 740 s) (m/rad), and the loop-shaping design of thesis
eqs 4.3&ndash;4.6 with &omega;<sub>c</sub> = 0.001 rad/s and &phi;<sub>m</sub> = 60&deg; gives
K and Ti (<code>scripts/design_pi.py</code>). The thesis's values K = 7.4, Ti = 1467.7 s
belong to its own identified model 1.5/(1 + 13 400 s); its hand-tuned values
K = 0.00003, Ti = 2 s (Figs 4.8&ndash;4.9) make an essentially integral-only controller
with K/Ti = 1.5&middot;10<sup>&minus;5</sup> rad/(m&middot;s), tuned for that model's
threefold larger gain. Both can be set on <code>pi</code>.</p>
<h4>Results (h_start = 5.5 m, StopTime 400 000 s)</h4>
<table border=\"1\" cellspacing=\"0\" cellpadding=\"2\">
<tr><th>Controller</th><th>Anti-windup</th><th>Settled to &plusmn;1 cm after</th><th>Overshoot</th><th>Output range [rad]</th></tr>
<tr><td>K = 36.9, Ti = 1554 s</td><td>BackCalculation</td><td>40 100 s</td><td>0.24 cm</td><td>1.210 &ndash; 1.4</td></tr>
<tr><td>K = 36.9, Ti = 1554 s</td><td>ConditionalIntegration</td><td>40 100 s</td><td>0.10 cm</td><td>1.231 &ndash; 1.4</td></tr>
<tr><td>K = 36.9, Ti = 1554 s</td><td>None</td><td>186 200 s</td><td>7.19 cm</td><td>0.43 &ndash; 1.4</td></tr>
<tr><td>K = 7.4, Ti = 1467.7 s (thesis)</td><td>None</td><td>190 700 s</td><td>7.19 cm</td><td>0.43 &ndash; 1.4</td></tr>
<tr><td>K = 0.00003, Ti = 2 s (thesis, tuned)</td><td>any</td><td>302 500 s</td><td>4.63 cm</td><td>1.247 &ndash; 1.369</td></tr>
</table>
<p>Without anti-windup the integral part winds up during the eleven saturated hours of the
rise; the level then climbs to the top of the gate's range (6.07 m) and the unwinding
integrator throws the gate to the opposite limit: the peak of thesis Fig. 4.6. The thesis's
remedy, the slow tuned controller, never saturates but on this plant takes 3.5 days and still
overshoots by 4.6 cm; anti-windup removes the peak while keeping the designed bandwidth.</p>
</html>"));
end DamLevelControl;
