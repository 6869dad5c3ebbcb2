within KaplanHydro.Components.Waterway;
model SurgeTank "Vertical surge shaft on a junction: level state, optional throttle loss, overflow and emptying guards"
  outer KaplanHydro.Environment environment "Gravity, water density and atmospheric pressure";

  parameter KaplanHydro.Units.Area A_s = 200 "Cross-sectional area of the shaft"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.Height h_max = 100 "Height of the shaft top above the junction (overflow level)"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.HydraulicResistance Cf_throttle = 0
    "Throttle loss at the shaft inlet: dp = Cf_throttle*Q_tank*|Q_tank| (0: unthrottled)"
    annotation (Dialog(group="Losses"));
  parameter KaplanHydro.Units.Height h_start = 50 "Initial level above the junction"
    annotation (Dialog(tab="Initialization"));

  KaplanHydro.Interfaces.FlowPort_a port_a "Junction, upstream side (headrace tunnel)"
    annotation (Placement(transformation(extent={{-110,-90},{-90,-70}})));
  KaplanHydro.Interfaces.FlowPort_b port_b "Junction, downstream side (penstock)"
    annotation (Placement(transformation(extent={{90,-90},{110,-70}})));

  KaplanHydro.Units.Height h(start=h_start, fixed=true) "Water level in the shaft above the junction";
  KaplanHydro.Units.VolumeFlowRate Q_tank "Volume flow rate into the shaft";
  KaplanHydro.Units.Volume V "Water volume in the shaft above the junction";
  KaplanHydro.Units.Pressure p "Pressure at the junction";
  KaplanHydro.Units.PressureDifference dp_throttle "Throttle loss at the shaft inlet";

equation
  assert(A_s > 0, "SurgeTank: shaft area A_s = " + String(A_s) + " m2 must be positive");
  assert(h_max > 0, "SurgeTank: shaft height h_max = " + String(h_max) + " m must be positive");
  assert(Cf_throttle >= 0, "SurgeTank: throttle coefficient Cf_throttle = " + String(Cf_throttle) + " Pa.s2/m6 must not be negative");
  assert(h < h_max, "SurgeTank: the shaft overflows (level h = " + String(h) + " m reaches the top h_max = "
    + String(h_max) + " m)");
  assert(h > 0, "SurgeTank: the shaft has emptied (level h = " + String(h) + " m): air would enter the waterway");

  // Mass balance of the shaft: whatever the ports bring in and do not pass on rises in the shaft.
  environment.rho*Q_tank = port_a.m_flow + port_b.m_flow;
  V = A_s*h;
  der(V) = Q_tank;
  dp_throttle = Cf_throttle*Q_tank*abs(Q_tank);
  p = environment.p_atm + environment.rho*environment.g*h + dp_throttle;
  port_a.p = p;
  port_b.p = p;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-70},{100,-90}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{-30,100},{30,-70}}, lineColor={95,95,95}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{-30,20},{30,-70}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.Solid),
        Text(extent={{-150,140},{150,100}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Simple surge tank: a vertical shaft of constant area A<sub>s</sub> open to the atmosphere at its top,
standing on the junction of the headrace tunnel (<code>port_a</code>) and the penstock
(<code>port_b</code>). The state is the level h above the junction.</p>
<h4>Equations</h4>
<ul>
<li>Mass: A<sub>s</sub>&middot;dh/dt = Q<sub>tank</sub> = (port_a.m_flow + port_b.m_flow)/&rho;.</li>
<li>Pressure at the junction: p = p<sub>atm</sub> + &rho;g&middot;h + Cf_throttle&middot;Q<sub>tank</sub>|Q<sub>tank</sub>|
(a throttle at the shaft inlet; 0 for an unthrottled shaft). The water in the shaft moves slowly, so its
inertia is neglected.</li>
</ul>
<p>Without friction a rigid tunnel of length L and area A<sub>t</sub> and this shaft oscillate with the period
2&pi;&middot;sqrt(L&middot;A<sub>s</sub>/(g&middot;A<sub>t</sub>)) (mass oscillation); a sudden stop of the tunnel
velocity v<sub>0</sub> gives the amplitude v<sub>0</sub>&middot;sqrt(L&middot;A<sub>t</sub>/(g&middot;A<sub>s</sub>)).</p>
<h4>Guards</h4>
<p>The simulation stops with an error when the level reaches the top of the shaft (h &ge; h_max: the
tank overflows, which the model does not describe) or the junction (h &le; 0: the tank empties and air
would enter the penstock).</p>
</html>"));
end SurgeTank;
