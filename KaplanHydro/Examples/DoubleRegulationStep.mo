within KaplanHydro.Examples;
model DoubleRegulationStep "Reference Kaplan unit on a stiff grid: gate step, the blades follow through cam and servo"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Data.ReferenceKaplanUnit unit "Rated data of the unit"
    annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.HillChart chart "Hill chart of the runner" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.CamTable cam "Cam of the unit" annotation (Dialog(group="Unit"));
  parameter Real y_op = 0.6 "Gate opening before the step (a node of the cam)" annotation (Dialog(group="Step"));
  parameter Real y_step = 0.1 "Height of the gate step" annotation (Dialog(group="Step"));
  parameter KaplanHydro.Units.Time t_step = 20 "Time of the gate step" annotation (Dialog(group="Step"));
  parameter Real b_op = KaplanHydro.Functions.Interpolate2D(y_op, unit.H_r, cam.gate, cam.head, cam.blade)
    "On-cam blade opening before the step" annotation (Dialog(group="Step"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_op = KaplanHydro.Functions.Interpolate2D(y_op, b_op, chart.y, chart.b, chart.Q11)
    *unit.D^2*sqrt(unit.H_r) "Flow before the step: Q11(y_op, b_op)*D^2*sqrt(H_r)" annotation (Dialog(group="Step"));

  inner KaplanHydro.Environment environment annotation (Placement(transformation(extent={{-100,80},{-80,100}})));
  KaplanHydro.Components.Waterway.WaterSource source(Q_fixed=Q_op) "River inflow equal to the initial turbine flow"
    annotation (Placement(transformation(extent={{-100,0},{-80,20}})));
  KaplanHydro.Components.Waterway.Dam dam(A=1e7, h_start=unit.H_r) "Large head pond: the head stays at H_r"
    annotation (Placement(transformation(extent={{-70,0},{-50,20}})));
  KaplanHydro.Components.Waterway.Penstock penstock(L=unit.L_water, A=unit.A_water, Cf=0, Q_start=Q_op)
    "Water passage of the unit (Tw = 1.5 s, losses neglected)"
    annotation (Placement(transformation(extent={{-40,-10},{-20,10}})));
  KaplanHydro.Components.Turbines.HillChartKaplanTurbine turbine(D=unit.D, chart=chart) "Runner"
    annotation (Placement(transformation(extent={{0,-10},{20,10}})));
  KaplanHydro.Components.Waterway.Tailwater tailwater annotation (Placement(transformation(extent={{40,-10},{60,10}})));
  KaplanHydro.Components.Mechanics.TurbineInertia inertia(J=unit.J, Km=0, fix_w_start=true, w_start=unit.w_r)
    "Turbine and generator rotor, starting at synchronous speed"
    annotation (Placement(transformation(extent={{0,-50},{20,-30}})));
  KaplanHydro.Components.Mechanics.GridGenerator generator(w_sync=unit.w_r) "Stiff grid"
    annotation (Placement(transformation(extent={{40,-50},{60,-30}})));
  KaplanHydro.Control.Step gateCommand(offset=y_op, height=y_step, startTime=t_step) "Gate opening command"
    annotation (Placement(transformation(extent={{-100,50},{-80,70}})));
  KaplanHydro.Components.Turbines.Servomotor gateServo(T=0.2, rate_open=0.1, rate_close=0.1, x_start=y_op)
    "Gate servomotor: full stroke in 10 s" annotation (Placement(transformation(extent={{-60,50},{-40,70}})));
  KaplanHydro.Components.Turbines.Combinator combinator(cam=cam) "Cam: blade command from gate and head"
    annotation (Placement(transformation(extent={{-20,50},{0,70}})));
  KaplanHydro.Components.Turbines.Servomotor bladeServo(T=10, rate_open=1/30, rate_close=1/30, x_start=b_op)
    "Blade servomotor: T = 10 s, full stroke in 30 s" annotation (Placement(transformation(extent={{20,50},{40,70}})));

equation
  connect(source.port, dam.port_a) annotation (Line(points={{-80,10},{-76,10},{-76,14},{-70,14}}, color={0,127,255}));
  connect(dam.port_b, penstock.port_a) annotation (Line(points={{-50,4},{-46,4},{-46,0},{-40,0}}, color={0,127,255}));
  connect(penstock.port_b, turbine.port_a) annotation (Line(points={{-20,0},{0,0}}, color={0,127,255}));
  connect(turbine.port_b, tailwater.port) annotation (Line(points={{20,0},{40,0}}, color={0,127,255}));
  connect(turbine.flange, inertia.flange_a) annotation (Line(points={{10,-10},{10,-20},{-6,-20},{-6,-40},{0,-40}}));
  connect(inertia.flange_b, generator.flange) annotation (Line(points={{20,-40},{40,-40}}));
  connect(gateCommand.y, gateServo.u) annotation (Line(points={{-79,60},{-64,60}}, color={0,0,127}));
  connect(gateServo.x, turbine.y_in) annotation (Line(points={{-39,60},{-30,60},{-30,30},{6,30},{6,12}}, color={0,0,127}));
  connect(gateServo.x, combinator.gate) annotation (Line(points={{-39,60},{-30,60},{-30,64},{-22,64}}, color={0,0,127}));
  combinator.head = turbine.H_net;
  connect(combinator.blade, bladeServo.u) annotation (Line(points={{1,60},{18,60}}, color={0,0,127}));
  connect(bladeServo.x, turbine.b_in) annotation (Line(points={{41,60},{50,60},{50,30},{14,30},{14,12}}, color={0,0,127}));

  annotation (
    experiment(StopTime=150, Interval=0.1, Tolerance=1e-06),
    Documentation(info="<html>
<p>Double regulation of the <a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">reference Kaplan
unit</a> (30 MW, 20 m) on a stiff grid: at t = 20 s the gate command steps from 0.6 to 0.7. The gate
servo moves in about 1 s; the <a href=\"modelica://KaplanHydro.Components.Turbines.Combinator\">cam</a>
raises the blade command at once, but the blade servo (T = 10 s) follows slowly. While the blades
lag, the unit runs off-cam: the turbine's efficiency <code>turbine.eta</code> dips from 0.926 to
0.922 right after the gate step and recovers to 0.926 as the blades reach the cam, while the power
rises in two stages, 20.2 &rarr; 21.3 MW with the gate and on to 23.3 MW with the blades.</p>
<p>The start is a steady state computed from the parameters: gate y_op = 0.6 and head H_r = 20 m are
nodes of the cam, so the blades start on the cam at b_op, and the penstock flow starts at
Q_op = Q11(y_op, b_op)&middot;D<sup>2</sup>&radic;H_r (the penstock has no friction, so the net head is the
reservoir level). The rotor starts at synchronous speed and settles within a fraction of a second
to the grid generator's small load slip. The head pond (10 km<sup>2</sup>) keeps the level within a
millimetre.</p>
</html>"));
end DoubleRegulationStep;
