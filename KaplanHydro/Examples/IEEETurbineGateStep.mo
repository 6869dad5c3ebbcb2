within KaplanHydro.Examples;
model IEEETurbineGateStep "IEEE per-unit turbine of the reference unit: gate step, plain and with the GovHydro4 Kaplan option"
  extends KaplanHydro.Icons.Example;

  parameter Real G_op = 0.6 "Gate opening before the step [pu]" annotation (Dialog(group="Step"));
  parameter Real G_step = 0.1 "Height of the gate step [pu]" annotation (Dialog(group="Step"));
  parameter KaplanHydro.Units.Time t_step = 10 "Time of the gate step" annotation (Dialog(group="Step"));

  KaplanHydro.Control.Step gate(offset=G_op, height=G_step, startTime=t_step) "Gate opening [pu]"
    annotation (Placement(transformation(extent={{-80,20},{-60,40}})));
  KaplanHydro.Control.Constant speedDeviation(k=0) "Speed deviation [pu]: on a stiff grid"
    annotation (Placement(transformation(extent={{-80,-40},{-60,-20}})));
  KaplanHydro.Components.Turbines.IEEEHydroTurbine turbine(Tw=1.5, G_start=G_op) "Plain IEEE turbine"
    annotation (Placement(transformation(extent={{-20,20},{0,40}})));
  KaplanHydro.Components.Turbines.IEEEHydroTurbine kaplan(Tw=1.5, G_start=G_op, use_kaplan=true)
    "With the GovHydro4 Kaplan option (typical tables, Tblade = 100 s)"
    annotation (Placement(transformation(extent={{-20,-40},{0,-20}})));

equation
  connect(gate.y, turbine.G) annotation (Line(points={{-59,30},{-40,30},{-40,34},{-22,34}}, color={0,0,127}));
  connect(gate.y, kaplan.G) annotation (Line(points={{-59,30},{-40,30},{-40,-26},{-22,-26}}, color={0,0,127}));
  connect(speedDeviation.y, turbine.dw) annotation (Line(points={{-59,-30},{-50,-30},{-50,26},{-22,26}}, color={0,0,127}));
  connect(speedDeviation.y, kaplan.dw) annotation (Line(points={{-59,-30},{-50,-30},{-50,-34},{-22,-34}}, color={0,0,127}));

  annotation (
    experiment(StopTime=400, Interval=0.1, Tolerance=1e-06),
    Documentation(info="<html>
<p>Gate step 0.6 &rarr; 0.7 pu at t = 10 s into the
<a href=\"modelica://KaplanHydro.Components.Turbines.IEEEHydroTurbine\">IEEE 1992 per-unit turbine</a> with
the reference unit's T<sub>w</sub> = 1.5 s, A<sub>t</sub> = 1.1, q<sub>nl</sub> = 0.08, on a stiff grid
(&Delta;&omega; = 0).</p>
<ul>
<li><code>turbine</code>: the power first drops (the water column must accelerate; the initial jump
is &minus;2A<sub>t</sub>(1 &minus; q<sub>nl</sub>/q<sub>0</sub>)&middot;&Delta;G = &minus;0.19 pu) and then rises with the time constant
&frac12;q<sub>0</sub>T<sub>w</sub> &asymp; 0.5 s to A<sub>t</sub>(0.7 &minus; 0.08) = 0.682 pu.</li>
<li><code>kaplan</code>: the GovHydro4 Kaplan option; the effective opening follows the power-vs-gate
table (0.632 &rarr; 0.796), the blades follow their cam (0.3835 &rarr; 0.667) with T<sub>blade</sub> = 100 s,
so the power settles in two stages: the water column within seconds, the off-cam loss over
minutes.</li>
</ul>
</html>"));
end IEEETurbineGateStep;
