within KaplanHydro.Components.Waterway;
model Dam "Open reservoir with free water surface (thesis eqs 3.1-3.3)"
  outer KaplanHydro.Environment environment "Gravity, water density and atmospheric pressure";

  parameter KaplanHydro.Units.Area A = 190000 "Surface area of the reservoir (thesis table 3.2)"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.Height h_start = 18 "Initial water level above the outlet (thesis table 3.2)"
    annotation (Dialog(tab="Initialization"));

  KaplanHydro.Interfaces.FlowPort_a port_a "Inflow from the river (at the free surface)"
    annotation (Placement(transformation(extent={{-110,30},{-90,50}})));
  KaplanHydro.Interfaces.FlowPort_b port_b "Outlet at the bottom, towards the penstock"
    annotation (Placement(transformation(extent={{90,-70},{110,-50}})));
  KaplanHydro.Interfaces.RealOutput level(unit="m") "Water level h [m]"
    annotation (Placement(transformation(extent={{100,50},{120,70}})));

  KaplanHydro.Units.Height h(start=h_start, fixed=true) "Water level above the outlet";
  KaplanHydro.Units.Volume V "Water volume above the outlet";
  KaplanHydro.Units.Mass m "Water mass above the outlet";
  KaplanHydro.Units.PressureDifference p_static "Static pressure of the water column (eq 3.3)";
  KaplanHydro.Units.VolumeFlowRate Q_in "Volume flow rate entering through port_a";
  KaplanHydro.Units.VolumeFlowRate Q_out "Volume flow rate leaving through port_b";

equation
  assert(A > 0, "Dam: surface area A = " + String(A) + " m2 must be positive");
  assert(h > 0, "Dam: the reservoir has run dry (level h = " + String(h) + " m)");

  V = A*h;
  m = environment.rho*V;
  // Eq 3.2: the mass in the reservoir changes by what flows in minus what flows out.
  der(m) = port_a.m_flow + port_b.m_flow;
  Q_in = port_a.m_flow/environment.rho;
  Q_out = -port_b.m_flow/environment.rho;
  // Eqs 3.1 and 3.3: the inflow enters at the free surface, the outlet sees the water column.
  p_static = environment.rho*environment.g*h;
  port_a.p = environment.p_atm;
  port_b.p = environment.p_atm + p_static;
  level = h;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Polygon(points={{-100,80},{-80,-100},{60,-100},{100,80},{90,80},{55,-90},{-72,-90},{-90,80},{-100,80}},
          lineColor={95,95,95}, fillColor={175,175,175}, fillPattern=FillPattern.Solid),
        Polygon(points={{-86,30},{-72,-90},{55,-90},{78,30},{-86,30}}, lineColor={0,127,255},
          fillColor={0,127,255}, fillPattern=FillPattern.Solid),
        Line(points={{-86,30},{78,30}}, color={0,0,127}, thickness=0.5),
        Text(extent={{-150,140},{150,100}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Open reservoir (thesis section 3.1.1, Fig. 3.1) with a vertical wall, so that
the free surface has the constant area <code>A</code>. The state is the level
<code>h</code> of the water above the outlet.</p>
<h4>Equations</h4>
<ul>
<li>Mass balance (eq 3.2): d(&rho;&middot;A&middot;h)/dt = port_a.m_flow + port_b.m_flow.</li>
<li>Static pressure (eq 3.3): p<sub>1</sub> = &rho;&middot;g&middot;h.</li>
<li>Outlet pressure (eq 3.1): port_b.p = p<sub>atm</sub> + p<sub>1</sub>.</li>
<li>Inlet: the river enters at the free surface, port_a.p = p<sub>atm</sub>
(as in the thesis's Dymola equations, section 3.2.2).</li>
</ul>
<p>The output <code>level</code> carries h for level controllers.</p>
<h4>Assumptions and guards</h4>
<p>Velocity head in the reservoir is neglected. The model stops with an error
when the reservoir runs dry (h &le; 0): the outlet would draw air, which the
model does not describe. A non-positive area is rejected at initialisation.</p>
</html>"));
end Dam;
