within KaplanHydro.Examples.BaseClasses;
partial model PartialGovernedKaplanUnit
  "Reference Kaplan unit with generator, speed governor and cam, at rest at a gate node of the cam; waterway to the turbine and electrical side left open"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Data.ReferenceKaplanUnit unit "Rated data of the unit" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.HillChart chart "Hill chart of the runner" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.CamTable cam "Cam of the unit" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Units.PerUnit y_op = 0.6 "Gate opening at the start (a node of the cam)"
    annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.PerUnit b_op = KaplanHydro.Functions.Interpolate2D(y_op, unit.H_r, cam.gate, cam.head, cam.blade)
    "On-cam blade opening at the start" annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_op = KaplanHydro.Functions.Interpolate2D(y_op, b_op, chart.y, chart.b, chart.Q11)
    *unit.D^2*sqrt(unit.H_r) "Flow at the start: Q11(y_op, b_op)*D^2*sqrt(H_r)" annotation (Dialog(group="Operating point"));
  parameter Real n11_op = unit.n_r*unit.D/sqrt(unit.H_r) "Unit speed at rated speed and head [rpm]"
    annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.Power P_op = environment.rho*environment.g*unit.D^3*unit.H_r
    *KaplanHydro.Functions.Interpolate2D(y_op, b_op, chart.y, chart.b, chart.eta_ref)
    *KaplanHydro.Functions.Interpolate2D(y_op, b_op, chart.y, chart.b, chart.Q11)/(2*3.141592653589793*chart.n11_ref/60)
    *KaplanHydro.Functions.Interpolate2D(n11_op, b_op, chart.n11, chart.b, chart.kT)*unit.w_r
    "Shaft power at the start: rho*g*D^3*H_r*cT(y_op, b_op, n11_op)*w_r (the turbine's torque law)"
    annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.Time Tw = unit.Tw "Water starting time used by the tuning rules"
    annotation (Dialog(group="Governor tuning"));
  parameter KaplanHydro.Units.Time Tm = 2*unit.H_inertia "Mechanical starting time 2H used by the tuning rules"
    annotation (Dialog(group="Governor tuning"));
  parameter KaplanHydro.Units.PerUnit Rt = (2.3 - (Tw - 1)*0.15)*Tw/Tm
    "Temporary droop (Kundur section 9.2: [2.3 - (Tw - 1)*0.15]*Tw/Tm)" annotation (Dialog(group="Governor tuning"));
  parameter KaplanHydro.Units.Time Tr = (5.0 - (Tw - 1)*0.5)*Tw
    "Reset time (Kundur section 9.2: [5.0 - (Tw - 1)*0.5]*Tw)" annotation (Dialog(group="Governor tuning"));

  inner KaplanHydro.Environment environment annotation (Placement(transformation(extent={{-100,80},{-80,100}})));
  KaplanHydro.Components.Waterway.WaterSource source(Q_fixed=Q_op) "River inflow equal to the initial turbine flow"
    annotation (Placement(transformation(extent={{-100,0},{-80,20}})));
  KaplanHydro.Components.Waterway.Dam dam(A=1e7, h_start=unit.H_r) "Large head pond: the head stays at H_r"
    annotation (Placement(transformation(extent={{-70,0},{-50,20}})));
  KaplanHydro.Components.Turbines.HillChartKaplanTurbine turbine(D=unit.D, chart=chart) "Runner"
    annotation (Placement(transformation(extent={{0,-10},{20,10}})));
  KaplanHydro.Components.Waterway.Tailwater tailwater annotation (Placement(transformation(extent={{40,-10},{60,10}})));
  KaplanHydro.Components.Electrical.SynchronousGenerator generator(P_r=unit.P_r, H=unit.H_inertia, J=unit.J,
    w_start=unit.w_r) "Generator; J is that of the whole unit, the runner's flange drives it directly"
    annotation (Placement(transformation(extent={{0,-50},{20,-30}})));
  KaplanHydro.Control.Governors.DroopPIDGovernor governor(Rp=0.04, Kp=1/Rt, Ki=1/(Rt*Tr), Kd=0, Ta=0.2,
    rate_open=0.1, rate_close=0.1, g_start=y_op)
    "Speed governor: PI from the temporary-droop rules, 4 % droop, full stroke in 10 s"
    annotation (Placement(transformation(extent={{-60,50},{-40,70}})));
  KaplanHydro.Components.Turbines.Combinator combinator(cam=cam) "Cam: blade command from gate and head"
    annotation (Placement(transformation(extent={{-20,50},{0,70}})));
  KaplanHydro.Components.Turbines.Servomotor bladeServo(T=3, rate_open=1/30, rate_close=1/30, x_start=b_op)
    "Blade servomotor: T = 3 s, full stroke in 30 s" annotation (Placement(transformation(extent={{20,50},{40,70}})));

equation
  connect(source.port, dam.port_a) annotation (Line(points={{-80,10},{-76,10},{-76,14},{-70,14}}, color={0,127,255}));
  connect(turbine.port_b, tailwater.port) annotation (Line(points={{20,0},{40,0}}, color={0,127,255}));
  connect(turbine.flange, generator.flange_a) annotation (Line(points={{10,-10},{10,-20},{-6,-20},{-6,-40},{0,-40}}));
  connect(generator.dw, governor.dw) annotation (Line(points={{10,-51},{10,-60},{-80,-60},{-80,60},{-62,60}}, color={0,0,127}));
  connect(governor.gate, turbine.y_in) annotation (Line(points={{-39,60},{-30,60},{-30,30},{6,30},{6,12}}, color={0,0,127}));
  connect(governor.gate, combinator.gate) annotation (Line(points={{-39,60},{-30,60},{-30,64},{-22,64}}, color={0,0,127}));
  combinator.head = turbine.H_net;
  connect(combinator.blade, bladeServo.u) annotation (Line(points={{1,60},{18,60}}, color={0,0,127}));
  connect(bladeServo.x, turbine.b_in) annotation (Line(points={{41,60},{50,60},{50,30},{14,30},{14,12}}, color={0,0,127}));

  annotation (Documentation(info="<html>
<p>The common part of the governed examples of the
<a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">reference Kaplan unit</a> (30 MW, 20 m, H = 3 s,
T<sub>w</sub> = 1.5 s): head pond, runner, tailwater,
<a href=\"modelica://KaplanHydro.Components.Electrical.SynchronousGenerator\">generator</a> (J of the whole unit, the
runner's flange drives it directly), <a href=\"modelica://KaplanHydro.Control.Governors.DroopPIDGovernor\">speed
governor</a> on the gate, and cam with blade servo. An extending example adds the water passage between
<code>dam.port_b</code> and <code>turbine.port_a</code> and what the generator's <code>port</code> feeds.</p>
<h4>Steady start</h4>
<p>Computed from the parameters, as in <a href=\"modelica://KaplanHydro.Examples.DoubleRegulationStep\">DoubleRegulationStep</a>:
gate y_op and head H_r = 20 m are nodes of the cam, so the blades start on the cam at b_op; the flow is
Q_op = Q11(y_op, b_op)&middot;D<sup>2</sup>&radic;H_r (a water passage without friction: the net head is the reservoir level)
and the shaft power P_op = &rho;gD<sup>3</sup>H_r&middot;c<sub>T</sub>(y_op, b_op, n11_op)&middot;&omega;<sub>r</sub>, the turbine's own torque law at
rated speed, with &rho; and g of the <code>environment</code>. The extending example lets the electrical side take P_op
at rated frequency; the governor starts at rest at g_start = y_op.</p>
<h4>Governor settings</h4>
<ul>
<li>PI from the classical temporary-droop rules for T<sub>w</sub> = 1.5 s and T<sub>m</sub> = 2H = 6 s (Kundur, Power System
Stability and Control, section 9.2): R<sub>t</sub> = [2.3 &minus; (T<sub>w</sub> &minus; 1)&middot;0.15]&middot;T<sub>w</sub>/T<sub>m</sub> = 0.556,
T<sub>r</sub> = [5.0 &minus; (T<sub>w</sub> &minus; 1)&middot;0.5]&middot;T<sub>w</sub> = 7.13 s, as the equivalent PI K<sub>p</sub> = 1/R<sub>t</sub> = 1.80,
K<sub>i</sub> = 1/(R<sub>t</sub>T<sub>r</sub>) = 0.252 1/s. The rules assume a turbine whose power follows the gate with unit gain;
the Kaplan runner's gain with the blades held is only about 0.37 (DoubleRegulationStep: +0.1 gate gives +1.1 MW at once,
+3.1 MW on the cam), so the loop is slower than the rules intend until the blades have followed.</li>
<li>Permanent droop R<sub>p</sub> = 4 % from the gate position, the usual setting for load sharing (Kundur section 9.1).</li>
<li>Gate servo: T<sub>a</sub> = 0.2 s, full stroke in 10 s both ways (rate 0.1 /s). Blade servo: T = 3 s, full stroke in 30 s
(faster than DoubleRegulationStep's T = 10 s, which shows off-cam running: in a speed loop a slow blade servo makes the
power overshoot when the blades catch up with a gate the governor has already over-opened).</li>
</ul>
</html>"));
end PartialGovernedKaplanUnit;
