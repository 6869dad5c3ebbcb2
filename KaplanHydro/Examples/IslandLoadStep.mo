within KaplanHydro.Examples;
model IslandLoadStep "Reference Kaplan unit alone on an island: 10 % load step, the governor holds the frequency with 4 % droop"
  extends KaplanHydro.Examples.BaseClasses.PartialGovernedKaplanUnit(y_op=0.6);

  parameter KaplanHydro.Units.Power dP_step = 0.1*unit.P_r "Load step (10 % of the rated power)"
    annotation (Dialog(group="Load step"));
  parameter KaplanHydro.Units.Time t_step = 10 "Time of the load step" annotation (Dialog(group="Load step"));

  KaplanHydro.Components.Waterway.Penstock penstock(L=unit.L_water, A=unit.A_water, Cf=0, Q_start=Q_op)
    "Water passage of the unit, rigid (Tw = 1.5 s, losses neglected)"
    annotation (Placement(transformation(extent={{-40,-10},{-20,10}})));
  KaplanHydro.Components.Electrical.IslandLoad load(P_load=P_op, P_base=unit.P_r, dP_step=dP_step, t_step=t_step)
    "Island load of constant power, starting at the unit's power"
    annotation (Placement(transformation(extent={{50,-50},{70,-30}})));

equation
  connect(dam.port_b, penstock.port_a) annotation (Line(points={{-50,4},{-46,4},{-46,0},{-40,0}}, color={0,127,255}));
  connect(penstock.port_b, turbine.port_a) annotation (Line(points={{-20,0},{0,0}}, color={0,127,255}));
  connect(generator.port, load.port) annotation (Line(points={{20,-40},{50,-40}}, color={0,0,255}));

  annotation (
    experiment(StopTime=100, Interval=0.1, Tolerance=1e-06),
    Documentation(info="<html>
<p>The <a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">reference Kaplan unit</a> (30 MW, 20 m, H = 3 s,
T<sub>w</sub> = 1.5 s) alone on an island: the
<a href=\"modelica://KaplanHydro.Components.Electrical.SynchronousGenerator\">generator</a> feeds an
<a href=\"modelica://KaplanHydro.Components.Electrical.IslandLoad\">IslandLoad</a> of constant power (no frequency
dependence, the hardest case), the <a href=\"modelica://KaplanHydro.Control.Governors.DroopPIDGovernor\">governor</a>
moves the gate from the generator's speed deviation, and the blades follow the gate through the cam and the blade
servo (settings and steady start: <a href=\"modelica://KaplanHydro.Examples.BaseClasses.PartialGovernedKaplanUnit\">PartialGovernedKaplanUnit</a>).
The water passage is rigid (<code>penstock</code>, T<sub>w</sub> = 1.5 s). At t = 10 s the load steps up by 10 % of the
rated power (3 MW).</p>
<h4>What one sees</h4>
<p>The unit starts at rest at gate 0.6 on the cam, delivering P_op = 20.21 MW to a load of the same size. After the step
the rotor decelerates at first at 2H&middot;d&Delta;&omega;/dt = &minus;0.1 pu (&minus;0.83 Hz/s). The governor opens the gate, but
the water column first answers the opening with a small power dip (to 19.97 MW at t = 10.8 s, the non-minimum-phase
response of the water passage, T<sub>w</sub> = 1.5 s) and the blades lag behind the cam, so the power catches up
slowly: the frequency falls to <b>46.36 Hz</b> (&minus;7.3 %) at t = 16.0 s, with the gate at its widest, 0.796, at
t = 18.1 s. When the blades follow, the power overshoots (25.6 MW at t = 21.3 s) and the frequency swings back up to
51.19 Hz at t = 27.4 s; it stays within 0.05 Hz of its final value from t = 72 s on and within 0.01 Hz from t = 92 s on.
The final frequency is the droop offset: with R<sub>p</sub> = 4 % on the gate the steady speed deviation is
&minus;R<sub>p</sub>&middot;&Delta;g, where &Delta;g = 0.0978 is the gate opening the unit on the cam needs for the extra 3 MW (at the
slightly lower speed), i.e. &minus;0.391 %, <b>49.804 Hz</b>. The net head dips to 19.14 m while the water column
accelerates.</p>
<p>The deep dip is that of a 10 % step on a unit alone with H = 3 s and a constant-power load: the governor settings
from the temporary-droop rules are made for a turbine whose power follows the gate with unit gain, while a Kaplan runner
with the blades held gives only about a third of that (see PartialGovernedKaplanUnit). A frequency-dependent load
(<code>load.D_load</code> &gt; 0) or a larger share of the island held by other units makes it shallower.
tests/test_governed_unit.py checks the rest before the step and the droop offset against the cam computed in
Python from the hill chart.</p>
<h4>Why a permanent droop</h4>
<p>R<sub>p</sub> = 4 %, not isochronous (R<sub>p</sub> = 0): it is the setting of a unit that shares an island or a grid with
others (load sharing by droop, Kundur, Power System Stability and Control, section 9.1), and the steady frequency
offset then checks the droop against the unit's own power-versus-gate slope on the cam. With
<code>governor.Rp = 0</code> the unit is isochronous and the frequency returns to 50 Hz.</p>
</html>"));
end IslandLoadStep;
