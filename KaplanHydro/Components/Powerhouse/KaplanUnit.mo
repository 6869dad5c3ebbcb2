within KaplanHydro.Components.Powerhouse;
model KaplanUnit "Quasi-static Kaplan unit of a run-of-river plant: intake, on-cam hill-chart turbine at synchronous speed, draft tube, flow loop, limits, start/stop/trip sequence"
  outer KaplanHydro.Environment environment "Gravity, water density and atmospheric pressure";

  parameter KaplanHydro.Data.ReferenceKaplanUnit unit "Rated data of the unit" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.HillChart chart "Hill chart of the runner" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.CamTable cam "On-cam table" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.CriticalSigma sigma_chart "Critical Thoma number" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Units.Elevation z_intake = 90 "Elevation of the intake (port_a, a pond port)"
    annotation (Dialog(group="Setting"));
  parameter KaplanHydro.Units.Elevation z_ref = 77 "Reference level of the runner"
    annotation (Dialog(group="Setting"));
  parameter KaplanHydro.Units.Elevation z_out = 74 "Elevation of the draft-tube outlet (port_b, a tailwater port)"
    annotation (Dialog(group="Setting"));
  parameter Real zeta_intake(unit="1") = 0.3 "Loss coefficient of trash rack and intake" annotation (Dialog(group="Setting"));
  parameter KaplanHydro.Units.Area A_intake = 60 "Flow area of the intake" annotation (Dialog(group="Setting"));
  parameter KaplanHydro.Units.Area A_out = 70 "Outlet area of the draft tube" annotation (Dialog(group="Setting"));
  parameter KaplanHydro.Units.Power P_max = unit.P_r "Generator rating: largest shaft power" annotation (Dialog(group="Limits"));
  parameter Real Q_min_fraction(unit="1") = 0.3 "Smallest flow in service, as a fraction of the rated flow"
    annotation (Dialog(group="Limits"));
  parameter KaplanHydro.Units.Height H_min = cam.head[1] "Smallest net head for operation (cam table's range)"
    annotation (Dialog(group="Limits"));
  parameter KaplanHydro.Units.Height H_max = cam.head[end] "Largest net head for operation (cam table's range)"
    annotation (Dialog(group="Limits"));
  parameter Real y_snl(unit="1") = 0.08 "Gate opening at speed-no-load" annotation (Dialog(group="Sequence"));
  parameter KaplanHydro.Units.Time T_start = 120 "From the start command to the breaker closing (run-up and synchronisation)"
    annotation (Dialog(group="Sequence"));
  parameter KaplanHydro.Units.Time T_flow = 20 "Time constant of the flow loop on the gate" annotation (Dialog(group="Sequence"));
  parameter KaplanHydro.Units.Time T_gate = 5 "Time constant of the gate moving to a fixed opening" annotation (Dialog(group="Sequence"));
  parameter Real r_gate(unit="1/s") = 1/30 "Largest gate speed in normal operation" annotation (Dialog(group="Sequence"));
  parameter Real r_trip(unit="1/s") = 1/8 "Largest gate speed when closing after a trip" annotation (Dialog(group="Sequence"));
  parameter Real y_off(unit="1") = 1e-3 "Gate opening below which the gate counts as closed" annotation (Dialog(group="Sequence"));
  parameter Integer state_start = 0 "Initial state: 0 stopped or 2 generating" annotation (Dialog(tab="Initialization"));
  parameter Real y_start(unit="1") = if state_start == 2 then 0.5 else 0 "Initial gate opening"
    annotation (Dialog(tab="Initialization"));

  KaplanHydro.Interfaces.FlowPort_a port_a "From the pond (intake)" annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));
  KaplanHydro.Interfaces.FlowPort_b port_b "To the tailwater (draft-tube outlet)" annotation (Placement(transformation(extent={{90,-10},{110,10}})));
  KaplanHydro.Interfaces.RealInput Q_set(unit="m3/s") "Flow set-point while generating [m3/s]"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={-60,120})));
  KaplanHydro.Interfaces.RealInput run(unit="1") "Run command: > 0.5 start or keep running, < 0.5 stop"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={0,120})));
  KaplanHydro.Interfaces.RealInput trip(unit="1") "Protection trip: > 0.5 opens the breaker and closes the gate"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={60,120})));
  KaplanHydro.Interfaces.RealOutput P_out(unit="W") "Power delivered to the grid [W]"
    annotation (Placement(transformation(extent={{100,-70},{120,-50}})));
  KaplanHydro.Interfaces.RealOutput state_out(unit="1") "Unit state as a Real (codes as state)"
    annotation (Placement(transformation(extent={{100,50},{120,70}})));

  KaplanHydro.Components.Waterway.Intake intake(zeta=zeta_intake, A=A_intake, z_a=z_intake, z_b=z_ref, v(start=0.1/A_intake))
    annotation (Placement(transformation(extent={{-80,-10},{-60,10}})));
  KaplanHydro.Components.Turbines.HillChartKaplanTurbine turbine(D=unit.D, chart=chart, Q(start=0.1), H_net(start=10), Q11(start=0.01))
    annotation (Placement(transformation(extent={{-20,-10},{0,10}})));
  KaplanHydro.Components.Waterway.DraftTube draftTube(z_ref=z_ref, z_out=z_out, A_out=A_out, D=unit.D,
    sigma_chart=sigma_chart, Q_running=Q_min_fraction*unit.Q_r/2)
    annotation (Placement(transformation(extent={{40,-10},{60,10}})));
  KaplanHydro.Components.Turbines.Combinator combinator(cam=cam)
    annotation (Placement(transformation(extent={{-40,40},{-20,60}})));
  KaplanHydro.Components.Powerhouse.SynchronousShaft shaft(w=unit.w_r)
    annotation (Placement(transformation(extent={{0,-50},{20,-30}})));

  Integer state(start=state_start, fixed=true) "0 stopped, 1 starting, 2 generating, 3 stopping, 4 tripped";
  discrete KaplanHydro.Units.Time t_state(start=0, fixed=true) "Time at which the current state was entered";
  KaplanHydro.Units.Time t_starting(start=0, fixed=true) "Time spent in the current start sequence";
  Real y(unit="1", start=y_start, fixed=true) "Gate opening";
  KaplanHydro.Units.VolumeFlowRate Q "Flow through the unit";
  KaplanHydro.Units.Height H_net "Net head (IEC 60041)";
  KaplanHydro.Units.VolumeFlowRate Q_max "Largest flow at the current head: gate fully open or the generator rating";
  KaplanHydro.Units.VolumeFlowRate Q_min "Smallest flow in service";
  KaplanHydro.Units.VolumeFlowRate Q_target "Set-point within [Q_min, Q_max]";
  Boolean head_ok "The net head lies in [H_min, H_max]";
  Boolean breaker "The generator is connected (generating, or stopping above speed-no-load)";
  Real sigma_margin(unit="1") "Plant sigma minus critical sigma";

protected
  Real demand(unit="1/s") "Gate speed asked for by the flow loop or the sequence";
  Real r_max(unit="1/s") "Gate speed limit of the current state";
  KaplanHydro.Units.Height H_pos "Net head, at least 0.1 m";

equation
  assert(Q_min_fraction > 0 and Q_min_fraction < 1, "KaplanUnit " + getInstanceName() + ": Q_min_fraction = "
    + String(Q_min_fraction) + " must lie in (0, 1)");
  assert(P_max > 0, "KaplanUnit " + getInstanceName() + ": generator rating P_max = " + String(P_max) + " W must be positive");
  assert(T_start > 0 and T_flow > 0 and T_gate > 0 and r_gate > 0 and r_trip > 0, "KaplanUnit " + getInstanceName()
    + ": the sequence's times and gate speeds must be positive");
  assert(state_start == 0 or state_start == 2, "KaplanUnit " + getInstanceName() + ": initial state state_start = "
    + String(state_start) + " must be 0 (stopped) or 2 (generating)");

  connect(port_a, intake.port_a) annotation (Line(points={{-100,0},{-80,0}}, color={0,127,255}));
  connect(intake.port_b, turbine.port_a) annotation (Line(points={{-60,0},{-20,0}}, color={0,127,255}));
  connect(turbine.port_b, draftTube.port_a) annotation (Line(points={{0,0},{40,0}}, color={0,127,255}));
  connect(draftTube.port_b, port_b) annotation (Line(points={{60,0},{100,0}}, color={0,127,255}));
  // Synchronous speed throughout: the rotor's run-up and the grid's frequency are below the plant's time scale.
  connect(turbine.flange, shaft.flange) annotation (Line(points={{-10,-10},{-10,-40},{0,-40}}, color={0,0,0}));
  combinator.gate = y;
  combinator.head = turbine.H_net;
  turbine.y_in = y;
  turbine.b_in = combinator.blade;
  draftTube.H_net = turbine.H_net;
  Q = turbine.Q;
  H_net = turbine.H_net;
  H_pos = max(H_net, 0.1);
  sigma_margin = draftTube.sigma_margin;

  Q_max = min(KaplanHydro.Functions.Interpolate2D(1, KaplanHydro.Functions.Interpolate2D(1, H_pos, cam.gate, cam.head,
    cam.blade), chart.y, chart.b, chart.Q11)*unit.D^2*sqrt(H_pos),
    P_max/(max(turbine.eta, 0.5)*environment.rho*environment.g*H_pos));
  Q_min = Q_min_fraction*unit.Q_r;
  Q_target = min(max(Q_set, Q_min), Q_max);
  head_ok = H_net >= H_min and H_net <= H_max;

  // The sequence.
  when {trip > 0.5 and (pre(state) == 1 or pre(state) == 2 or pre(state) == 3),
        pre(state) == 0 and run > 0.5 and trip < 0.5,
        pre(state) == 1 and t_starting >= T_start,
        (pre(state) == 1 or pre(state) == 2) and run < 0.5,
        pre(state) == 3 and y <= y_off,
        pre(state) == 4 and trip < 0.5 and y <= y_off} then
    state = if trip > 0.5 and (pre(state) == 1 or pre(state) == 2 or pre(state) == 3) then 4
      elseif pre(state) == 0 and run > 0.5 and trip < 0.5 then 1
      elseif (pre(state) == 1 or pre(state) == 2) and run < 0.5 then 3
      elseif pre(state) == 1 and t_starting >= T_start then 2
      elseif (pre(state) == 3 or pre(state) == 4) and y <= y_off then 0
      else pre(state);
    t_state = time;
  end when;
  // A clock of the start sequence (a state, not a time event, so that every back end locates the end of the
  // run-up by its crossing): it runs while starting and is set back when a start begins.
  der(t_starting) = if state == 1 then 1 else 0;
  when state == 1 then
    reinit(t_starting, 0);
  end when;

  demand = if state == 2 then (Q_target - Q)/(unit.Q_r*T_flow)
    elseif state == 1 then (y_snl - y)/T_gate
    else -y/T_gate;
  r_max = if state == 4 then r_trip else r_gate;
  // Gate servo: the demanded speed, saturated smoothly at the state's speed limit.
  der(y) = r_max*demand/sqrt(demand^2 + r_max^2);
  breaker = state == 2 or (state == 3 and y > y_snl);
  P_out = if breaker then turbine.P_shaft else 0;
  state_out = state;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,60},{100,-60}}, lineColor={0,0,0}, fillColor={215,215,215}, fillPattern=FillPattern.Solid),
        Polygon(points={{-80,20},{-30,40},{30,40},{80,20},{80,-20},{30,-40},{-30,-40},{-80,-20},{-80,20}},
          lineColor={0,127,255}, fillColor={0,127,255}, fillPattern=FillPattern.Solid),
        Ellipse(extent={{-25,25},{25,-25}}, lineColor={255,255,255}, lineThickness=0.5),
        Text(extent={{-150,-70},{150,-110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>One Kaplan unit of a run-of-river powerhouse for studies over hours and days: an
<a href=\"modelica://KaplanHydro.Components.Waterway.Intake\">Intake</a> from the pond (port_a at
<code>z_intake</code>), the <a href=\"modelica://KaplanHydro.Components.Turbines.HillChartKaplanTurbine\">hill-chart
turbine</a> with its blades on the cam (<a href=\"modelica://KaplanHydro.Components.Turbines.Combinator\">Combinator</a>)
and a <a href=\"modelica://KaplanHydro.Components.Waterway.DraftTube\">DraftTube</a> to the tailwater (port_b at
<code>z_out</code>), which gives the net head of IEC 60041 and the cavitation margin.</p>
<h4>Quasi-static assumptions (decisions)</h4>
<ul>
<li>The runner turns at the synchronous speed w_r throughout (the run-up takes seconds, the plant's processes
hours); the water column's inertia and the blade servo are neglected, the blades are on cam.</li>
<li>The governor is reduced to a flow loop: while generating, the gate moves at
(Q_target &minus; Q)/(Q_r&middot;T_flow), Q_target the set-point <code>Q_set</code> limited to [Q_min, Q_max].</li>
<li>Gate speeds saturate smoothly at r_gate (r_trip after a trip): da/dt = r&middot;d/&radic;(d<sup>2</sup> + r<sup>2</sup>).</li>
</ul>
<h4>Limits</h4>
<p>Q_min = Q_min_fraction&middot;Q_r (the rough-running zone below); Q_max is the smaller of the flow with the gate
fully open on cam at the current net head (chart Q<sub>11</sub>(1, cam(1, H))&middot;D<sup>2</sup>&radic;H) and the flow
at which the shaft power reaches the generator rating P_max, P_max/(&eta;&rho;gH) with the current efficiency
(exact at the limit, where the unit then runs). <code>head_ok</code> tells whether the net head lies in the cam
table's range [H_min, H_max].</p>
<h4>Sequence</h4>
<table border=\"1\" cellspacing=\"0\" cellpadding=\"2\">
<tr><th>state</th><th>meaning</th><th>gate</th><th>leaves when</th></tr>
<tr><td>0 stopped</td><td>gate closed, breaker open</td><td>to 0</td><td>run &gt; 0.5 (and no trip): starting</td></tr>
<tr><td>1 starting</td><td>run-up at speed-no-load and synchronisation</td><td>to y_snl</td>
<td>T_start after the command: generating; run &lt; 0.5: stopping; trip: tripped</td></tr>
<tr><td>2 generating</td><td>breaker closed, flow loop</td><td>flow loop</td><td>run &lt; 0.5: stopping; trip: tripped</td></tr>
<tr><td>3 stopping</td><td>unload, breaker opens at y_snl, close</td><td>to 0</td><td>gate closed (y &le; y_off): stopped; trip: tripped</td></tr>
<tr><td>4 tripped</td><td>breaker opened by the protection, gate closing at r_trip</td><td>to 0</td>
<td>trip &lt; 0.5 and gate closed: stopped</td></tr>
</table>
<p>The power delivered, <code>P_out</code>, is the shaft power while the breaker is closed (generator losses
neglected), else 0. The state is an Integer with the codes above (an Integer rather than an enumeration, so that
every back end of the library takes it) and the Real output <code>state_out</code>. The sequence reacts to the
<i>rise</i> of a command (Modelica's when semantics): a run command that is on from the start does not start a
stopped unit; a unit that is to run from the start is initialised with <code>state_start = 2</code> (generating) and
a gate opening <code>y_start</code>, from which the flow loop moves to the set-point. Events happen only at the
state changes and at the breaker's opening.</p>
<h4>Start values (decision)</h4>
<p>A stopped unit starts with its gate closed: the turbine passes only its leakage Q<sub>11,min</sub>D<sup>2</sup>&radic;H
(about 0.1 m<sup>3</sup>/s). The turbine's head equation H = Q|Q|/(Q<sub>11</sub>D<sup>2</sup>)<sup>2</sup> is 0/0 at
Q = 0, Q<sub>11</sub> = 0, H = 0, so an initialisation that starts from zero values (the default start values)
meets a NaN and does not converge when several units share the tailwater. The turbine and the intake are therefore given
start values of the leakage point's magnitude (Q = 0.1 m<sup>3</sup>/s, intake velocity 0.1 m<sup>3</sup>/s / A_intake,
Q<sub>11</sub> = 0.01, H_net = 10 m): guesses only (not fixed), from which the initialisation and the FMU route's
solve of the units' flow loop (torn at the intake velocity) converge to the consistent start.</p>
</html>"));
end KaplanUnit;
