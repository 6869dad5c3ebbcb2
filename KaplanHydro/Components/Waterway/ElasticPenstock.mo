within KaplanHydro.Components.Waterway;
model ElasticPenstock
  "Elastic penstock: compressible water column in N finite volumes on a staggered grid (water hammer)"
  import KaplanHydro.Types.PipeFriction;
  outer KaplanHydro.Environment environment "Gravity, water density and atmospheric pressure";

  parameter Integer N(min=1) = 20 "Number of finite volumes (structural; default from the grid study)"
    annotation (Evaluate=true, Dialog(group="Discretisation"));
  parameter Real damping(unit="1") = 0
    "Bulk-viscosity damping of grid-scale waves, as a fraction of rho*a*dx (0: none)"
    annotation (Dialog(group="Discretisation"));
  parameter KaplanHydro.Units.Length L = 1000 "Length of the penstock (thesis table 3.2)"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.Area A = 28 "Cross-sectional area of the penstock (thesis table 3.2)"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.Height dz = 0 "Height of port_a above port_b (elevation drop along the pipe)"
    annotation (Dialog(group="Geometry"));
  parameter Boolean wave_speed_from_walls = false
    "Compute the wave speed from K, E, D and e (Korteweg) instead of taking a"
    annotation (Evaluate=true, Dialog(group="Elasticity"), choices(checkBox=true));
  parameter KaplanHydro.Units.Velocity a = 1000 "Pressure wave speed when wave_speed_from_walls = false"
    annotation (Dialog(group="Elasticity", enable=not wave_speed_from_walls));
  parameter KaplanHydro.Units.Pressure K = 2.2e9 "Bulk modulus of water"
    annotation (Dialog(group="Elasticity", enable=wave_speed_from_walls));
  parameter KaplanHydro.Units.Pressure E = 2.1e11 "Young's modulus of the pipe wall (steel)"
    annotation (Dialog(group="Elasticity", enable=wave_speed_from_walls));
  parameter KaplanHydro.Units.Length e = 0.03 "Wall thickness of the pipe"
    annotation (Dialog(group="Elasticity", enable=wave_speed_from_walls));
  parameter PipeFriction friction = PipeFriction.Coefficient "Friction law"
    annotation (Evaluate=true, Dialog(group="Losses"));
  parameter KaplanHydro.Units.HydraulicResistance Cf = 1.0
    "Friction coefficient of the whole pipe: dp_friction = Cf*Q*|Q| (thesis section 3.2.3)"
    annotation (Dialog(group="Losses", enable=friction == PipeFriction.Coefficient));
  parameter Real f_darcy(unit="1") = 0.01 "Darcy friction factor"
    annotation (Dialog(group="Losses", enable=friction == PipeFriction.Darcy));
  parameter KaplanHydro.Units.Pressure p_vapour = 2340 "Vapour pressure of water (20 degC)"
    annotation (Dialog(group="Limits"));
  parameter KaplanHydro.Units.Height H_a_start = 18
    "Pressure head above atmospheric at port_a at the start (a reservoir's level), from which the steady start profile is computed"
    annotation (Dialog(tab="Initialization"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_start = 200 "Initial volume flow rate, the same in every segment"
    annotation (Dialog(tab="Initialization"));

  final parameter KaplanHydro.Units.Length D = sqrt(4*A/3.141592653589793) "Inner diameter of the pipe";
  final parameter KaplanHydro.Units.Velocity a_wave =
    if wave_speed_from_walls then sqrt((K/environment.rho)/(1 + K*D/(E*e))) else a
    "Wave speed used (Korteweg formula or the parameter a)";
  final parameter KaplanHydro.Units.Length dx = L/N "Length of one segment";
  final parameter KaplanHydro.Units.Volume V_cell = A*dx "Volume of one finite volume";
  final parameter Real C_cell(unit="kg/Pa") = V_cell/a_wave^2 "Mass stored per pressure rise in one volume";
  final parameter KaplanHydro.Units.HydraulicResistance Cf_segment =
    if friction == PipeFriction.Coefficient then Cf/N
    else f_darcy*dx/D*environment.rho/(2*A^2)
    "Friction coefficient of one segment";
  final parameter Real mu_bulk(unit="Pa.s") = damping*environment.rho*a_wave*dx
    "Bulk viscosity of the damping term";
  final parameter KaplanHydro.Units.PressureDifference dp_static_segment = environment.rho*environment.g*dz/N
    "Hydrostatic pressure gain along one segment";
  final parameter KaplanHydro.Units.Pressure p_a_start = environment.p_atm + environment.rho*environment.g*H_a_start
    "Pressure at port_a at the start";
  final parameter KaplanHydro.Units.Pressure p_start[N] =
    {p_a_start + i*(dp_static_segment - Cf_segment*Q_start*abs(Q_start)) for i in 1:N}
    "Steady pressure profile at Q_start";

  KaplanHydro.Interfaces.FlowPort_a port_a "Inlet (upstream side), flow end of the grid"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));
  KaplanHydro.Interfaces.FlowPort_b port_b "Outlet (downstream side), pressure end of the grid"
    annotation (Placement(transformation(extent={{90,-10},{110,10}})));

  KaplanHydro.Units.VolumeFlowRate Q_segment[N](each start=Q_start, each fixed=true)
    "Volume flow rate in segment i, from volume i-1 (port_a for i = 1) to volume i";
  KaplanHydro.Units.Pressure p_elastic[N](start=p_start, each fixed=true)
    "Elastic (stored) pressure of volume i";
  KaplanHydro.Units.Pressure p[N] "Pressure in volume i (volume N is at port_b)";
  KaplanHydro.Units.VolumeFlowRate Q "Volume flow rate entering at port_a";
  KaplanHydro.Units.VolumeFlowRate Q_b "Volume flow rate leaving at port_b";
  KaplanHydro.Units.MassFlowRate m_flow "Mass flow rate entering at port_a";
  KaplanHydro.Units.PressureDifference dp "Pressure drop port_a.p - port_b.p";
  KaplanHydro.Units.Velocity v "Mean water velocity at the inlet";
  KaplanHydro.Units.Mass m "Water mass in the pipe (linear acoustic storage)";

protected
  KaplanHydro.Units.VolumeFlowRate Q_next[N] "Flow leaving volume i";
  KaplanHydro.Units.Pressure p_prev[N] "Pressure upstream of segment i";

equation
  assert(N >= 1, "ElasticPenstock " + getInstanceName() + ": number of volumes N = " + String(N) + " must be at least 1");
  assert(L > 0, "ElasticPenstock " + getInstanceName() + ": length L = " + String(L) + " m must be positive");
  assert(A > 0, "ElasticPenstock " + getInstanceName() + ": cross-sectional area A = " + String(A) + " m2 must be positive");
  assert(a_wave > 0, "ElasticPenstock " + getInstanceName() + ": wave speed a = " + String(a_wave) + " m/s must be positive");
  assert(K > 0 and E > 0 and e > 0,
    "ElasticPenstock " + getInstanceName() + ": moduli K, E and wall thickness e must be positive");
  assert(Cf >= 0 and f_darcy >= 0,
    "ElasticPenstock " + getInstanceName() + ": friction coefficients Cf and f_darcy must not be negative");
  assert(damping >= 0, "ElasticPenstock " + getInstanceName() + ": damping = " + String(damping) + " must not be negative");
  for i in 1:N loop
    assert(p[i] > p_vapour, "ElasticPenstock " + getInstanceName() + ": pressure " + String(p[i]) + " Pa in volume "
      + String(i) + " of " + String(N) + " fell below the vapour pressure " + String(p_vapour)
      + " Pa: column separation, which the model does not describe");
  end for;

  for i in 1:N - 1 loop
    Q_next[i] = Q_segment[i + 1];
    p_prev[i + 1] = p[i];
  end for;
  Q_next[N] = Q_b;
  p_prev[1] = port_a.p;
  for i in 1:N loop
    // Mass balance of volume i: water and wall store mass through the wave speed, dm = V/a^2*dp.
    C_cell*der(p_elastic[i]) = environment.rho*(Q_segment[i] - Q_next[i]);
    // Kelvin-Voigt-type bulk viscosity: a pressure proportional to the rate of compression.
    p[i] = p_elastic[i] + mu_bulk*(Q_segment[i] - Q_next[i])/V_cell;
    // Momentum balance of segment i (eq 3.9 for one segment), friction eq 3.7 per segment, gravity.
    environment.rho*dx/A*der(Q_segment[i]) = p_prev[i] - p[i] + dp_static_segment
      - Cf_segment*Q_segment[i]*abs(Q_segment[i]);
  end for;

  port_a.m_flow = environment.rho*Q_segment[1];
  port_b.m_flow = -environment.rho*Q_b;
  port_b.p = p[N];
  Q = Q_segment[1];
  m_flow = port_a.m_flow;
  dp = port_a.p - port_b.p;
  v = Q/A;
  m = sum(environment.rho*V_cell + C_cell*(p_elastic[i] - p_start[i]) for i in 1:N);

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,30},{100,-30}}, lineColor={95,95,95}, fillColor={175,175,175},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{-100,20},{100,-20}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.HorizontalCylinder),
        Line(points={{-60,20},{-60,-20}}, color={255,255,255}),
        Line(points={{-20,20},{-20,-20}}, color={255,255,255}),
        Line(points={{20,20},{20,-20}}, color={255,255,255}),
        Line(points={{60,20},{60,-20}}, color={255,255,255}),
        Line(points={{-90,0},{-80,10},{-70,-10},{-60,10},{-50,-10},{-40,0}}, color={255,255,255}),
        Text(extent={{-150,80},{150,40}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-40},{150,-80}}, textString="L=%L, N=%N", textColor={0,0,0})}),
    Documentation(info="<html>
<p>Penstock with a compressible water column in an elastic pipe, for pressure waves (water hammer).
It has the ports of the rigid <a href=\"modelica://KaplanHydro.Components.Waterway.Penstock\">Penstock</a>,
so the two swap in any plant, but it stores water and so does not extend PartialTwoPort.</p>
<h4>Equations</h4>
<p>The pipe of length L is cut into N segments of length dx = L/N. Segment i carries the flow
Q_segment[i] from volume i&minus;1 (port_a for i = 1) into volume i, whose pressure is p[i];
volume N is at port_b. Per segment and volume:</p>
<ul>
<li>Momentum (eq 3.9 applied to one segment, with gravity):
&rho;&middot;dx/A&middot;dQ<sub>i</sub>/dt = p<sub>i&minus;1</sub> &minus; p<sub>i</sub> + &rho;g&middot;dz/N
&minus; Cf<sub>seg</sub>&middot;Q<sub>i</sub>|Q<sub>i</sub>|.</li>
<li>Mass: A&middot;dx/a<sup>2</sup>&middot;dp<sub>e,i</sub>/dt = &rho;(Q<sub>i</sub> &minus; Q<sub>i+1</sub>), the
linear acoustic storage of water and wall; a is the wave speed.</li>
<li>Damping (optional): p<sub>i</sub> = p<sub>e,i</sub> + &mu;&middot;(Q<sub>i</sub> &minus; Q<sub>i+1</sub>)/(A&middot;dx),
&mu; = damping&middot;&rho;&middot;a&middot;dx.</li>
</ul>
<p>Wave speed: the parameter <code>a</code>, or with <code>wave_speed_from_walls = true</code> the Korteweg
formula a = sqrt((K/&rho;)/(1 + K&middot;D/(E&middot;e))) with D = sqrt(4A/&pi;).
Friction: the thesis's coefficient Cf of the whole pipe (eq 3.7, Cf/N per segment), or Darcy&ndash;Weisbach
with the factor f_darcy (f&middot;dx/D&middot;&rho;/(2A<sup>2</sup>) per segment). In steady flow the total
drop is Cf&middot;Q|Q| &minus; &rho;g&middot;dz, the rigid penstock's when dz = 0.</p>
<h4>Scheme and why</h4>
<p>A staggered grid (pressures in volumes, flows between them: an LC ladder) with N inertances
&rho;dx/A and N capacitances A&middot;dx/a<sup>2</sup>, so the pipe's total inertance &rho;L/A and
water volume A&middot;L are exact for every N and the steady state is the rigid penstock's. It is
non-dissipative, central and second order: a steep front stays steep (it is not smeared over many
cells as by an upwind scheme), and without damping it is followed by bounded dispersive ripples at
the grid's cut-off frequency 2a/dx, which never grow because the scheme conserves the discrete wave
energy. The <code>damping</code> term is a bulk viscosity (as in a visco-elastic wall) that damps a
wave of wavelength &lambda; at a rate growing with 1/&lambda;<sup>2</sup>: it removes the grid-scale
ripples and leaves the long waves nearly untouched; README gives its effect on the Joukowsky peak.
The grid puts the flow end at port_a and the pressure end at port_b: connect port_a to a pressure
(reservoir, surge tank, a rigid pipe's outlet) and port_b to a flow device (valve, wicket gate,
turbine); a valve can then close to zero flow.</p>
<h4>Start and limits</h4>
<p>The pipe starts in steady flow Q_start with the pressure profile computed from
the head <code>H_a_start</code> at port_a (fixed start values, no initial equations): set it to the
level of the reservoir at port_a. The simulation stops with a message naming the pipe and the volume when the
pressure falls below the vapour pressure p_vapour: column separation is outside the model.
<code>m</code> is the water mass in the pipe including its compressible storage, for mass balances.</p>
</html>"));
end ElasticPenstock;
