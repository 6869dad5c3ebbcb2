within KaplanHydro.Examples.FCR;
partial model PartialFCRBench
  "FCR test bench: reference Kaplan unit on a 50 Hz bus, the test frequency replacing the governor's frequency input"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Data.ReferenceKaplanUnit unit "Rated data of the unit" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.HillChart chart "Hill chart of the runner" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.CamTable cam "Cam of the unit" annotation (Dialog(group="Unit"));
  replaceable parameter KaplanHydro.Control.Governors.FCRN fcr constrainedby KaplanHydro.Control.Governors.FCRSettings
    "Governor settings of the reserve" annotation (Dialog(group="Reserve"));
  parameter KaplanHydro.Units.PerUnit y_op = 0.6 "Gate opening of the operating point (the unit starts at rest there)"
    annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.Height H_op = 20
    "Head of the operating point, the head pond's level above the tailwater (default: the unit's rated head H_r)"
    annotation (Dialog(group="Operating point"));
  parameter Boolean elastic = false "= true: elastic water passage (ElasticPenstock), else rigid"
    annotation (Evaluate=true, Dialog(group="Water passage"), choices(checkBox=true));
  parameter KaplanHydro.Units.Velocity a = 1000 "Wave speed of the elastic water passage"
    annotation (Dialog(group="Water passage", enable=elastic));
  parameter KaplanHydro.Units.PerUnit b_op = KaplanHydro.Functions.Interpolate2D(y_op, H_op, cam.gate, cam.head, cam.blade)
    "On-cam blade opening at the operating point" annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_op = KaplanHydro.Functions.Interpolate2D(y_op, b_op, chart.y, chart.b, chart.Q11)
    *unit.D^2*sqrt(H_op) "Flow at the operating point: Q11(y_op, b_op)*D^2*sqrt(H_op)"
    annotation (Dialog(group="Operating point"));
  parameter Real n11_op = unit.n_r*unit.D/sqrt(H_op) "Unit speed at rated speed and the head H_op [rpm]"
    annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.Power P_op = environment.rho*environment.g*unit.D^3*H_op
    *KaplanHydro.Functions.Interpolate2D(y_op, b_op, chart.y, chart.b, chart.eta_ref)
    *KaplanHydro.Functions.Interpolate2D(y_op, b_op, chart.y, chart.b, chart.Q11)/(2*3.141592653589793*chart.n11_ref/60)
    *KaplanHydro.Functions.Interpolate2D(n11_op, b_op, chart.n11, chart.b, chart.kT)*unit.w_r
    "Shaft power at the operating point: rho*g*D^3*H_op*cT(y_op, b_op, n11_op)*w_r (the turbine's torque law)"
    annotation (Dialog(group="Operating point"));

  inner KaplanHydro.Environment environment annotation (Placement(transformation(extent={{-100,80},{-80,100}})));
  KaplanHydro.Components.Waterway.WaterSource source(Q_fixed=Q_op) "River inflow equal to the initial turbine flow"
    annotation (Placement(transformation(extent={{-100,0},{-80,20}})));
  KaplanHydro.Components.Waterway.Dam dam(A=1e7, h_start=H_op) "Large head pond: the head stays at H_op"
    annotation (Placement(transformation(extent={{-70,0},{-50,20}})));
  KaplanHydro.Components.Waterway.Penstock penstock(L=unit.L_water, A=unit.A_water, Cf=0, Q_start=Q_op) if not elastic
    "Water passage of the unit, rigid (Tw = 1.5 s, losses neglected)"
    annotation (Placement(transformation(extent={{-40,10},{-20,30}})));
  KaplanHydro.Components.Waterway.ElasticPenstock elasticPenstock(N=10, L=unit.L_water, A=unit.A_water, Cf=0, a=a,
    H_a_start=H_op, Q_start=Q_op) if elastic "Water passage of the unit, elastic (4L/a = 0.24 s for a = 1000 m/s)"
    annotation (Placement(transformation(extent={{-40,-30},{-20,-10}})));
  KaplanHydro.Components.Turbines.HillChartKaplanTurbine turbine(D=unit.D, chart=chart, Q(start=Q_op)) "Runner"
    annotation (Placement(transformation(extent={{0,-10},{20,10}})));
  KaplanHydro.Components.Waterway.Tailwater tailwater annotation (Placement(transformation(extent={{40,-10},{60,10}})));
  KaplanHydro.Components.Electrical.SynchronousGenerator generator(P_r=unit.P_r, H=unit.H_inertia, J=unit.J,
    w_start=unit.w_r) "Generator; J is that of the whole unit"
    annotation (Placement(transformation(extent={{0,-50},{20,-30}})));
  KaplanHydro.Components.Electrical.InfiniteBus grid(P_base=unit.P_r, P_start=P_op/unit.P_r)
    "The 50 Hz grid, starting at the unit's shaft power" annotation (Placement(transformation(extent={{50,-50},{70,-30}})));
  KaplanHydro.Control.Governors.DroopPIDGovernor governor(Rp=fcr.Rp, Kp=fcr.Kp, Ki=fcr.Ki, Kd=0, Ta=0.2,
    rate_open=0.1, rate_close=0.1, g_start=y_op, use_frequency_filter=true, T_meas=fcr.T_meas, db=fcr.db,
    dw_limit=fcr.dw_limit, use_power_droop=fcr.use_power_droop, P_ref=P_op/unit.P_r, T_p=fcr.T_p)
    "Speed governor with the reserve's settings; gate servo as the reference unit's (Ta = 0.2 s, full stroke in 10 s)"
    annotation (Placement(transformation(extent={{-60,50},{-40,70}})));
  KaplanHydro.Control.Governors.Backlash gateBacklash(b=fcr.b_gate) "Backlash of the gate linkage"
    annotation (Placement(transformation(extent={{-30,50},{-10,70}})));
  KaplanHydro.Components.Turbines.Combinator combinator(cam=cam) "Cam: blade command from gate and head"
    annotation (Placement(transformation(extent={{0,50},{20,70}})));
  KaplanHydro.Components.Turbines.Servomotor bladeServo(T=3, rate_open=1/30, rate_close=1/30, x_start=b_op)
    "Blade servomotor: T = 3 s, full stroke in 30 s" annotation (Placement(transformation(extent={{30,50},{50,70}})));
  KaplanHydro.Control.Governors.Backlash bladeBacklash(b=fcr.b_blade) "Backlash of the blade linkage"
    annotation (Placement(transformation(extent={{60,50},{80,70}})));
  KaplanHydro.Control.Governors.FCRTestSignal signal "Test frequency" annotation (Placement(transformation(extent={{-100,50},{-80,70}})));

  KaplanHydro.Units.Frequency f_test = signal.f "Test frequency fed to the governor's frequency input";
  Real P_MW = generator.P_el/1e6 "Measured quantity: electrical power at the generator's terminals [MW]";
  Real dP_MW = (generator.P_el - P_op)/1e6 "Activation: electrical power less its value at the start [MW]";
  KaplanHydro.Interfaces.RealOutput P_pu "Electrical power in pu of the rated power, the power droop's measurement"
    annotation (Placement(transformation(extent={{100,-70},{120,-50}})));

equation
  assert(H_op >= cam.head[1] and H_op <= cam.head[size(cam.head, 1)], "PartialFCRBench: operating head H_op = "
    + String(H_op) + " m lies outside the cam's head range [" + String(cam.head[1]) + ", "
    + String(cam.head[size(cam.head, 1)]) + "] m");
  assert(y_op > cam.gate[1] and y_op < cam.gate[size(cam.gate, 1)], "PartialFCRBench: operating point y_op = "
    + String(y_op) + " lies outside the unit's gate range (" + String(cam.gate[1]) + ", "
    + String(cam.gate[size(cam.gate, 1)]) + ")");
  connect(source.port, dam.port_a) annotation (Line(points={{-80,10},{-76,10},{-76,14},{-70,14}}, color={0,127,255}));
  connect(dam.port_b, penstock.port_a) annotation (Line(points={{-50,4},{-46,4},{-46,20},{-40,20}}, color={0,127,255}));
  connect(penstock.port_b, turbine.port_a) annotation (Line(points={{-20,20},{-10,20},{-10,0},{0,0}}, color={0,127,255}));
  connect(dam.port_b, elasticPenstock.port_a) annotation (Line(points={{-50,4},{-46,4},{-46,-20},{-40,-20}}, color={0,127,255}));
  connect(elasticPenstock.port_b, turbine.port_a) annotation (Line(points={{-20,-20},{-10,-20},{-10,0},{0,0}}, color={0,127,255}));
  connect(turbine.port_b, tailwater.port) annotation (Line(points={{20,0},{40,0}}, color={0,127,255}));
  connect(turbine.flange, generator.flange_a) annotation (Line(points={{10,-10},{10,-20},{-6,-20},{-6,-40},{0,-40}}));
  connect(generator.port, grid.port) annotation (Line(points={{20,-40},{50,-40}}, color={0,0,255}));
  // The test signal replaces the governor's frequency measurement input; the generator stays on the bus.
  governor.dw = (signal.f - signal.f_n)/signal.f_n;
  P_pu = generator.P_el/unit.P_r;
  connect(P_pu, governor.P_meas) annotation (Line(points={{110,-60},{-70,-60},{-70,54},{-62,54}}, color={0,0,127}));
  gateBacklash.u = governor.gate;
  gateBacklash.u_rate = governor.vg;
  connect(gateBacklash.y, turbine.y_in) annotation (Line(points={{-9,60},{-4,60},{-4,30},{6,30},{6,12}}, color={0,0,127}));
  connect(gateBacklash.y, combinator.gate) annotation (Line(points={{-9,60},{-4,60},{-4,64},{-2,64}}, color={0,0,127}));
  combinator.head = turbine.H_net;
  connect(combinator.blade, bladeServo.u) annotation (Line(points={{21,60},{28,60}}, color={0,0,127}));
  bladeBacklash.u = bladeServo.x;
  bladeBacklash.u_rate = bladeServo.v;
  connect(bladeBacklash.y, turbine.b_in) annotation (Line(points={{81,60},{90,60},{90,30},{14,30},{14,12}}, color={0,0,127}));

  annotation (Documentation(info="<html>
<p>The common part of the FCR test benches (<a href=\"modelica://KaplanHydro.Examples.FCR\">Examples.FCR</a>): the
<a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">reference Kaplan unit</a> (30 MW, 20 m, H = 3 s,
T<sub>w</sub> = 1.5 s) with hill-chart runner, cam and blade servo as in
<a href=\"modelica://KaplanHydro.Examples.BaseClasses.PartialGovernedKaplanUnit\">PartialGovernedKaplanUnit</a>, on the 50 Hz
<a href=\"modelica://KaplanHydro.Components.Electrical.InfiniteBus\">InfiniteBus</a>. The governor's speed input is the
test frequency, dw = (f_test &minus; f_n)/f_n, not the generator's speed: the field-test set-up of the requirement
document (section 5 of its 2023 edition). The measured quantity is the electrical power <code>P_MW</code>; its change
from the start is <code>dP_MW</code>.</p>
<h4>Settings</h4>
<p>The record <code>fcr</code> (<a href=\"modelica://KaplanHydro.Control.Governors.FCRN\">FCRN</a> here, replaceable) gives
the governor its droop, gains, deadband and filters and the linkages their backlash: the gate linkage between the
governor's servo and the gate (the cam reads the gate after the linkage), the blade linkage between the blade servo
and the runner blades. The gate servo and the blade servo are the reference unit's.</p>
<h4>Steady start</h4>
<p>At the gate y_op (a node of the cam's gate axis, inside the gate range: asserted) the blades are on the cam,
the flow Q_op = Q11(y_op, b_op)&middot;D<sup>2</sup>&radic;H_op and the shaft power P_op follow from the chart, the bus takes P_op
at rated frequency, and the governor starts at rest. The head H_op is the reference unit's rated head (20 m) by default (a value, not a binding to
<code>unit.H_r</code>, so that it stays settable in a built FMU); the head pond
holds it and the water passage has no losses, so the unit speed n11 = n_r D/&radic;H_op of the operating point does
not depend on the load (at H_r: n11 = 143.3116). The water passage is rigid (<code>penstock</code>) by default and
elastic (<code>elasticPenstock</code>, 10 volumes) with <code>elastic = true</code>.</p>
<h4>Operating head and the chart's nodes</h4>
<p>The hill chart and the cam are tables, interpolated linearly between nodes: at a node the slope of the
unit-torque ratio kT(n11, b) changes, and a linearisation there is not defined (the numerical one takes the slope of
one side, a sine that crosses the node sees both). At the rated head n11 = 143.3116 lies 8.1e-5 (relative) above the
kT node 143.3, and the head's swing in the FCR-N sines at &plusmn;10 mHz with fast gains carries n11 across it: the
response then depends on the amplitude. The same holds for the blade opening against the chart's blade nodes (at 18 m
and gate 0.7 the blades sit 9e-5 above the node 0.625). A comparison of the linearised unit with the simulated sines
therefore runs where every table input stays inside a cell, checked by the test (tests/test_fcr_prequalification.py):
gate y_op = 0.65 at H_op = 18 m gives n11 = 151.1 (between the kT nodes 143.3 and 180), blades at 0.571 (between 0.5
and 0.625), a gate between the chart's nodes 0.625 and 0.75 and a head between the cam's nodes 16 and 20 m. The
chart's and the cam's data are not changed (docs/fcr.md section 8).</p>
</html>"));
end PartialFCRBench;
