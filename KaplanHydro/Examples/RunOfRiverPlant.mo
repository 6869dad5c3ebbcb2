within KaplanHydro.Examples;
model RunOfRiverPlant
  "Run-of-river plant: three Kaplan units, a 2 km2 pond, two radial gates, a rated tailwater; a flood over two days with a unit trip"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Units.VolumeFlowRate Q_base = 300 "River flow before and after the flood"
    annotation (Dialog(group="Flood"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_peak = 1000 "Peak of the flood (about twice the units' capacity)"
    annotation (Dialog(group="Flood"));
  parameter KaplanHydro.Units.Time t_peak = 64800 "Time of the peak (18 h)" annotation (Dialog(group="Flood"));
  parameter Real m_shape(unit="1") = 4 "Shape exponent of the hydrograph" annotation (Dialog(group="Flood"));
  parameter KaplanHydro.Units.Time t_trip = 72000 "Time at which unit 2 trips (20 h, during the flood)"
    annotation (Dialog(group="Trip"));
  parameter KaplanHydro.Units.Time T_reset = 7200 "Time until the trip of unit 2 is reset" annotation (Dialog(group="Trip"));
  parameter KaplanHydro.Units.Elevation z_normal = 100 "Normal pond level" annotation (Dialog(group="Control"));
  parameter KaplanHydro.Units.Height dz_band = 0.1 "Half width of the level band about the set-point"
    annotation (Dialog(group="Control"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_residual = 20 "Residual (environmental) flow" annotation (Dialog(group="Control"));
  parameter Real r_ramp(unit="m3/s2") = 0.1 "Largest rate of change of the commanded plant outflow"
    annotation (Dialog(group="Control"));
  parameter KaplanHydro.Units.Time T_min = 1800 "Minimum time between two changes of the number of units"
    annotation (Dialog(group="Control"));

  inner KaplanHydro.Environment environment annotation (Placement(transformation(extent={{-100,80},{-80,100}})));
  parameter KaplanHydro.Data.ReferenceKaplanUnit unit "Rated data of each unit" annotation (Dialog(group="Units"));
  parameter KaplanHydro.Data.OnCamEfficiency efficiency "On-cam efficiency of a unit" annotation (Dialog(group="Units"));

  KaplanHydro.Components.Waterway.Reservoir pond(nPorts=4, z_port={90, 92, 92, 90},
    z_table={94, 96, 98, 99, 100, 101, 102, 104},
    V_table={5.2e6, 8.95e6, 1.28e7, 1.47625e7, 1.675e7, 1.87625e7, 2.08e7, 2.495e7},
    z_start=z_normal, use_Q_in=true) "Pond of 2 km2 at the normal level"
    annotation (Placement(transformation(extent={{-80,-10},{-60,10}})));
  KaplanHydro.Components.Powerhouse.Powerhouse powerhouse(n_units=3, unit=unit, z_intake=90, z_ref=77, z_out=74,
    state_start={2, 2, 0}, y_start={0.55, 0.55, 0},
    units(turbine(Q(start={150, 150, 0.1}), H_net(start={19, 19, 21}), Q11(start={0.8, 0.8, 0.01})),
      intake(v(start={2.5, 2.5, 0.002})))) "Three reference units (start guesses near the initial operating point)"
    annotation (Placement(transformation(extent={{-20,-10},{0,10}})));
  KaplanHydro.Components.Waterway.RadialGate gate1(z_sill=92, B=14, a_max=10, v_hoist=0.005, z_a=92, z_b=80)
    "Spillway gate 1" annotation (Placement(transformation(extent={{-20,-50},{0,-30}})));
  KaplanHydro.Components.Waterway.RadialGate gate2(z_sill=92, B=14, a_max=10, v_hoist=0.005, z_a=92, z_b=80)
    "Spillway gate 2" annotation (Placement(transformation(extent={{-20,-80},{0,-60}})));
  KaplanHydro.Components.Waterway.Valve residual(prescribe_flow=true, law=KaplanHydro.Types.ValveClosure.Input,
    Q_nominal=Q_residual, dp_nominal=2e5) "Residual-flow outlet (an ideal flow controller)"
    annotation (Placement(transformation(extent={{-20,30},{0,50}})));
  KaplanHydro.Components.Waterway.TailwaterRating river(nPorts=4, z_port={74, 80, 80, 74}, z0=78, c=0.11, b=0.5)
    "River below the plant: z = 78 + 0.11*Q^0.5" annotation (Placement(transformation(extent={{40,-10},{60,10}})));
  KaplanHydro.Control.RunOfRiver.PondLevelController level(A_pond=2e6, z_normal=z_normal, Q_flood=600, dz_flood=0.5,
    r_setpoint=0.25/3600, K=500, Ti=1800, r_ramp=r_ramp, Q_max=1300, Q_start=Q_base) "Pond level control"
    annotation (Placement(transformation(extent={{-80,60},{-60,80}})));
  KaplanHydro.Control.RunOfRiver.SpillAllocator allocator(Q_residual=Q_residual, n_gates=2)
    "Residual flow first, the units next, the rest to the gates" annotation (Placement(transformation(extent={{-50,60},{-30,80}})));
  KaplanHydro.Control.RunOfRiver.Dispatcher dispatcher(n_units=3, efficiency=efficiency, D=unit.D,
    Q_min=0.3*unit.Q_r, T_sample=60, T_min=T_min, d_eta=0.005, k_start=2) "Units in service and their split"
    annotation (Placement(transformation(extent={{-20,60},{0,80}})));
  KaplanHydro.Control.RunOfRiver.GateFlowController gateControl1(a_max=10, k_q=80, T_q=120) "Flow loop of gate 1"
    annotation (Placement(transformation(extent={{70,-50},{90,-30}})));
  KaplanHydro.Control.RunOfRiver.GateFlowController gateControl2(a_max=10, k_q=80, T_q=120) "Flow loop of gate 2"
    annotation (Placement(transformation(extent={{70,-100},{90,-80}})));

  KaplanHydro.Units.VolumeFlowRate Q_inflow "River inflow (flood hydrograph)";
  KaplanHydro.Units.VolumeFlowRate Q_turbines "Flow through the units";
  KaplanHydro.Units.VolumeFlowRate Q_spill "Flow through both gates";
  KaplanHydro.Units.VolumeFlowRate Q_outflow "Total outflow: units, gates and residual outlet";
  KaplanHydro.Units.VolumeFlowRate capacity "Largest flow of the units generating now";
  KaplanHydro.Units.Power P_plant "Power of the plant";
  Real n_generating(unit="1") "Units generating";
  Real trip2(unit="1") "Trip signal of unit 2";

equation
  // Synthetic flood hydrograph (gamma shape): Q_base + (Q_peak - Q_base)*((t/t_p)*exp(1 - t/t_p))^m.
  Q_inflow = Q_base + (Q_peak - Q_base)*((time/t_peak)*exp(1 - time/t_peak))^m_shape;
  pond.Q_in = Q_inflow;
  trip2 = if time >= t_trip and time < t_trip + T_reset then 1 else 0;

  connect(pond.ports[1], powerhouse.port_a) annotation (Line(points={{-60,0},{-20,0}}, color={0,127,255}));
  connect(powerhouse.port_b, river.ports[1]) annotation (Line(points={{0,0},{40,0}}, color={0,127,255}));
  connect(pond.ports[2], gate1.port_a) annotation (Line(points={{-60,0},{-40,0},{-40,-40},{-20,-40}}, color={0,127,255}));
  connect(gate1.port_b, river.ports[2]) annotation (Line(points={{0,-40},{20,-40},{20,0},{40,0}}, color={0,127,255}));
  connect(pond.ports[3], gate2.port_a) annotation (Line(points={{-60,0},{-40,0},{-40,-70},{-20,-70}}, color={0,127,255}));
  connect(gate2.port_b, river.ports[3]) annotation (Line(points={{0,-70},{20,-70},{20,0},{40,0}}, color={0,127,255}));
  connect(pond.ports[4], residual.port_a) annotation (Line(points={{-60,0},{-40,0},{-40,40},{-20,40}}, color={0,127,255}));
  connect(residual.port_b, river.ports[4]) annotation (Line(points={{0,40},{20,40},{20,0},{40,0}}, color={0,127,255}));
  residual.opening_in = 1;

  level.z = pond.level;
  level.Q_in = Q_inflow;
  connect(level.Q_out, allocator.Q_out) annotation (Line(points={{-59,70},{-52,70}}, color={0,0,127}));
  capacity = sum(if powerhouse.units[i].state == 2 then powerhouse.units[i].Q_max else 0 for i in 1:3);
  allocator.capacity = capacity;
  connect(allocator.Q_units, dispatcher.Q_units) annotation (Line(points={{-29,74},{-25,74},{-25,76},{-22,76}}, color={0,0,127}));
  dispatcher.H_net = powerhouse.units[1].H_net;
  dispatcher.Q_max = powerhouse.units[1].Q_max;
  // Availability from the protection's trip signal, not from the units' states (see Dispatcher).
  dispatcher.available = {1, 1 - trip2, 1};
  connect(dispatcher.run, powerhouse.run) annotation (Line(points={{1,74},{10,74},{10,20},{-10,20},{-10,12}}, color={0,0,127}));
  connect(dispatcher.Q_set, powerhouse.Q_set) annotation (Line(points={{1,66},{6,66},{6,24},{-16,24},{-16,12}}, color={0,0,127}));
  powerhouse.trip = {0, trip2, 0};
  gateControl1.Q_target = allocator.Q_gate[1];
  gateControl2.Q_target = allocator.Q_gate[2];
  gateControl1.Q_gate = gate1.Q;
  gateControl2.Q_gate = gate2.Q;
  connect(gateControl1.a_ref, gate1.a_ref) annotation (Line(points={{91,-40},{96,-40},{96,-22},{-10,-22},{-10,-30}}, color={0,0,127}));
  connect(gateControl2.a_ref, gate2.a_ref) annotation (Line(points={{91,-90},{98,-90},{98,-57},{-10,-57},{-10,-60}}, color={0,0,127}));
  Q_turbines = powerhouse.Q_total;
  Q_spill = gate1.Q + gate2.Q;
  Q_outflow = Q_turbines + Q_spill + residual.Q;
  P_plant = powerhouse.P_total;
  n_generating = powerhouse.n_generating;

  annotation (
    experiment(StopTime=10, Interval=0.05, Tolerance=1e-06),
    Documentation(info="<html>
<p>A run-of-river plant built from the library's components on one elevation datum (metres above sea level).</p>
<ul>
<li><b>Pond</b> (<code>Reservoir</code>): stage&ndash;storage table constructed for a pond whose surface is 2 km<sup>2</sup>
at the normal level of 100 m and grows by 0.025 km<sup>2</sup> per metre: A(z) = 2&middot;10<sup>6</sup> + 2.5&middot;10<sup>4</sup>(z &minus; 100)
m<sup>2</sup>, V(z) = 1.675&middot;10<sup>7</sup> + 2&middot;10<sup>6</sup>(z &minus; 100) + 1.25&middot;10<sup>4</sup>(z &minus; 100)<sup>2</sup> m<sup>3</sup>
at the table's levels 94&ndash;104 m (the dead storage below 94 m is a round 5&middot;10<sup>6</sup> m<sup>3</sup>; between
94 and 96 m the table's chord).</li>
<li><b>Powerhouse</b> (<code>Powerhouse</code>, three reference units: 30 MW, 20 m, 166 m<sup>3</sup>/s each), intakes at
90 m, runners at 77 m, draft-tube outlets at 74 m; units 1 and 2 generate at the start, unit 3 is stopped.</li>
<li><b>Tailwater</b> (<code>TailwaterRating</code>): z = 78 + 0.11&middot;Q<sup>0.5</sup>: 80.5 m at the units' capacity,
81.5 m at the flood peak, so the gross head falls from 22 m at zero flow to about 18.5 m.</li>
<li><b>Spillway</b>: two radial gates, sill 92 m, 14 m wide, lip up to 10 m. Fully open (lip clear) at the flood's
drawn-down level of 99.5 m they pass 2&middot;0.62&middot;(2/3)&radic;(2g)&middot;14&middot;7.5<sup>1.5</sup> &asymp; 1050 m<sup>3</sup>/s: the
flood peak with all units stopped.</li>
<li><b>Residual flow</b>: 20 m<sup>3</sup>/s through its own outlet, always.</li>
<li><b>Control</b>: <code>PondLevelController</code> (PI with inflow feedforward; flood rule: above 600 m<sup>3</sup>/s of
inflow the set-point is lowered by 0.5 m at 0.25 m/h; ramp limit of the commanded outflow 0.1 m<sup>3</sup>/s per
second), <code>SpillAllocator</code>, <code>Dispatcher</code> (every 60 s, hysteresis 0.5 percentage points, at least
30 min between changes of the count; availability from the trip signal) and one <code>GateFlowController</code> per
gate. The band is &plusmn;0.1 m about the current set-point.</li>
<li><b>Flood</b>: synthetic gamma-shaped hydrograph Q = 300 + 700&middot;((t/t<sub>p</sub>)e<sup>1 &minus; t/t<sub>p</sub></sup>)<sup>4</sup>
m<sup>3</sup>/s, peak 1000 m<sup>3</sup>/s (about twice the units' capacity of about 500 m<sup>3</sup>/s) at
t<sub>p</sub> = 18 h, back to about 345 m<sup>3</sup>/s after two days; unit 2 trips at 20 h (its trip is reset after 2 h).</li>
</ul>
<p><b>Start guesses.</b> The units, the gates and the river share one tailwater, so their flows form one algebraic
system at the start. The powerhouse carries start values (guesses, not fixed) of the units' flows, heads, unit
discharges and intake velocities near the initial operating point (two units at about 150 m<sup>3</sup>/s and 19 m, unit 3
at its leakage); from the units' own leakage guesses the FMU route's Newton iteration met a singular Jacobian.</p>
<p><b>Experiment.</b> The default experiment is the first 10 s of normal operation: the library's generic checks
compare every example's FMU with rumoca's native simulator, and that simulator stops on this plant at 11.7 s
(the gates' switch of the flow direction, under <code>noEvent</code>, on an algebraic loop of their own unknowns,
which it does not localise). The flood passage is <code>StopTime = 172800</code> s (two days) at a 60 s output
interval on the FMU route, which the plant's tests, the report chapter and the benchmark run.</p>
<p>What to look at: pond level and set-point (<code>pond.level</code>, <code>level.z_set</code>), <code>Q_inflow</code>,
<code>Q_turbines</code>, <code>Q_spill</code>, <code>P_plant</code>, <code>n_generating</code>, and the commanded outflow
<code>level.Q_out</code> against the ramp limit.</p>
</html>"));
end RunOfRiverPlant;
