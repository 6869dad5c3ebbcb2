within KaplanHydro.Components.Waterway;
model PlantDischarge
  "A whole plant as a prescribed discharge from its pond to its tailwater: turbine share up to the units' capacity, the rest spilled, power at a constant efficiency"
  outer KaplanHydro.Environment environment "Gravity, water density and atmospheric pressure";

  parameter KaplanHydro.Units.Elevation z_port_a = 0 "Elevation of port_a (the pond's port)"
    annotation (Dialog(group="Ports"));
  parameter KaplanHydro.Units.Elevation z_port_b = 0 "Elevation of port_b (the tailwater's or reach's port)"
    annotation (Dialog(group="Ports"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_turbine_max = 500 "Largest discharge the units pass together"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Efficiency eta = 0.9 "Plant efficiency, water to the grid (constant)"
    annotation (Dialog(group="Plant"));

  KaplanHydro.Interfaces.FlowPort_a port_a "From the pond" annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));
  KaplanHydro.Interfaces.FlowPort_b port_b "Into the tailwater" annotation (Placement(transformation(extent={{90,-10},{110,10}})));
  KaplanHydro.Interfaces.RealInput Q_set(unit="m3/s") "Plant discharge command (the level controller's Q_out) [m3/s]"
    annotation (Placement(transformation(origin={0,120}, extent={{-20,-20},{20,20}}, rotation=270)));

  KaplanHydro.Units.VolumeFlowRate Q "Discharge through the plant (units and spillway)";
  KaplanHydro.Units.VolumeFlowRate Q_turbine "Discharge through the units";
  KaplanHydro.Units.VolumeFlowRate Q_spill "Discharge through the spillway";
  KaplanHydro.Units.Elevation z_a "Pond level (from port_a's pressure)";
  KaplanHydro.Units.Elevation z_b "Tailwater level (from port_b's pressure)";
  KaplanHydro.Units.Height H "Gross head z_a - z_b";
  KaplanHydro.Units.Power P "Electrical power";

protected
  final parameter KaplanHydro.Units.Pressure p_surface = environment.p_atm "Pressure at the free surface";
  final parameter KaplanHydro.Units.Density density = environment.rho "Density of water";
  final parameter Real rho_g(unit="N/m3") = environment.rho*environment.g "Specific weight of water";

equation
  assert(Q_turbine_max > 0, "PlantDischarge " + getInstanceName() + ": units' capacity Q_turbine_max = "
    + String(Q_turbine_max) + " m3/s must be positive");
  assert(eta > 0 and eta <= 1, "PlantDischarge " + getInstanceName() + ": efficiency eta = " + String(eta)
    + " must lie in (0, 1]");

  Q = Q_set;
  port_a.m_flow = density*Q;
  port_b.m_flow = -density*Q;
  z_a = z_port_a + (port_a.p - p_surface)/rho_g;
  z_b = z_port_b + (port_b.p - p_surface)/rho_g;
  H = z_a - z_b;
  Q_turbine = noEvent(min(max(Q, 0), Q_turbine_max));
  Q_spill = Q - Q_turbine;
  P = eta*rho_g*Q_turbine*noEvent(max(H, 0));

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,60},{100,-60}}, lineColor={95,95,95}, fillColor={175,175,175},
          fillPattern=FillPattern.Solid),
        Polygon(points={{-60,30},{60,0},{-60,-30},{-60,30}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.Solid),
        Text(extent={{-150,-70},{150,-110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>A run-of-river plant reduced to its discharge, for cascade and long-term studies where the units'
dynamics do not matter: the discharge Q = Q_set (the plant's outflow command, from a
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.PondLevelController\">PondLevelController</a>) leaves the pond at
<code>port_a</code> and enters the tailwater at <code>port_b</code> (a
<a href=\"modelica://KaplanHydro.Components.Waterway.TailwaterRating\">TailwaterRating</a>, or the port_a of an
<a href=\"modelica://KaplanHydro.Components.Waterway.OpenChannel\">OpenChannel</a>, whose level is then the
plant's tailwater). The levels are read back from the port pressures on the datum of the
<a href=\"modelica://KaplanHydro.Components.Waterway\">Waterway</a> package; give the connected parts the same port
elevations.</p>
<ul>
<li>The units pass Q_turbine = min(max(Q, 0), Q_turbine_max), the spillway the rest, Q_spill = Q &minus; Q_turbine
(the allocation of <a href=\"modelica://KaplanHydro.Control.RunOfRiver.SpillAllocator\">SpillAllocator</a> without a
residual flow).</li>
<li>Power P = &eta;&middot;&rho;g&middot;Q_turbine&middot;H with the gross head H = z_a &minus; z_b and a constant plant
efficiency &eta; (a stated simplification: the intake, draft-tube and hill-chart losses of
<a href=\"modelica://KaplanHydro.Components.Powerhouse.KaplanUnit\">KaplanUnit</a> are lumped into &eta;).</li>
</ul>
<p>A non-positive capacity and an efficiency outside (0, 1] are rejected with their values.</p>
</html>"));
end PlantDischarge;
