within KaplanHydro.Components.Mechanics;
model TurbineInertia "Rotating mass of turbine and generator rotor with mechanical friction (thesis eqs 3.25-3.26)"
  parameter KaplanHydro.Units.Inertia J = 12385 "Moment of inertia of turbine and generator rotor (thesis section 3.2.3)"
    annotation (Dialog(group="Mechanics"));
  parameter KaplanHydro.Units.RotationalDampingConstant Km = 1
    "Mechanical friction coefficient: M_f = Km*w (thesis table 3.2)"
    annotation (Dialog(group="Mechanics"));
  parameter KaplanHydro.Units.Angle phi_start = 0 "Initial rotor angle"
    annotation (Dialog(tab="Initialization"));
  parameter Boolean fix_phi_start = true
    "Start at phi_start; set false when another rigidly coupled inertia already fixes the angle"
    annotation (Evaluate=true, Dialog(tab="Initialization"), choices(checkBox=true));
  parameter KaplanHydro.Units.AngularVelocity w_start = 0
    "Start value (guess) of the speed; with a turbine on the shaft eq 3.24 determines the speed"
    annotation (Dialog(tab="Initialization"));
  parameter Boolean fix_w_start = false
    "Start at w_start; set true when no turbine ties the speed to the flow (e.g. a hill-chart turbine)"
    annotation (Evaluate=true, Dialog(tab="Initialization"), choices(checkBox=true));

  KaplanHydro.Interfaces.Flange_a flange_a "Flange towards the turbine"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));
  KaplanHydro.Interfaces.Flange_b flange_b "Flange towards the generator"
    annotation (Placement(transformation(extent={{90,-10},{110,10}})));

  KaplanHydro.Units.Angle phi(start=phi_start, fixed=fix_phi_start) "Rotor angle";
  KaplanHydro.Units.AngularVelocity w(start=w_start, fixed=fix_w_start) "Rotor angular velocity";
  KaplanHydro.Units.AngularAcceleration a "Rotor angular acceleration";
  KaplanHydro.Units.Torque M_j "Inertia torque J*dw/dt (eq 3.26)";
  KaplanHydro.Units.Torque M_f "Mechanical friction torque (eq 3.25)";

equation
  assert(J > 0, "TurbineInertia: moment of inertia J = " + String(J) + " kg.m2 must be positive");
  assert(Km >= 0, "TurbineInertia: friction coefficient Km = " + String(Km) + " N.m.s/rad must not be negative");

  phi = flange_a.phi;
  phi = flange_b.phi;
  w = der(phi);
  a = der(w);
  M_f = Km*w;
  M_j = J*a;
  // Eq 3.16 with eqs 3.25, 3.26: the torques through both flanges accelerate the rotor, friction brakes it.
  M_j = flange_a.tau + flange_b.tau - M_f;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,10},{-50,-10}}, lineColor={0,0,0}, fillColor={95,95,95},
          fillPattern=FillPattern.HorizontalCylinder),
        Rectangle(extent={{50,10},{100,-10}}, lineColor={0,0,0}, fillColor={95,95,95},
          fillPattern=FillPattern.HorizontalCylinder),
        Rectangle(extent={{-50,70},{50,-70}}, lineColor={0,0,0}, fillColor={192,192,192},
          fillPattern=FillPattern.HorizontalCylinder, radius=10),
        Line(points={{-30,40},{30,40}}, color={0,0,0}),
        Line(points={{-30,-40},{30,-40}}, color={0,0,0}),
        Text(extent={{-150,120},{150,80}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-80},{150,-120}}, textString="J=%J", textColor={0,0,0})}),
    Documentation(info="<html>
<p>Rotating mass of the Kaplan runner and the generator rotor, which are on
one shaft (thesis section 3.1.4 and the turbine inertia component of section 3.2.2).</p>
<h4>Equations</h4>
<ul>
<li>Mechanical friction (eq 3.25): M<sub>f</sub> = Km&middot;w.</li>
<li>Inertia torque (eq 3.26): M<sub>j</sub> = J&middot;dw/dt.</li>
<li>Momentum balance (eq 3.16): J&middot;dw/dt = flange_a.tau + flange_b.tau &minus; Km&middot;w,
i.e. J&middot;dw/dt = M<sub>in</sub> &minus; M<sub>gen</sub> &minus; M<sub>f</sub> with the turbine on
<code>flange_a</code> and the generator load on <code>flange_b</code>.</li>
</ul>
<h4>Decisions</h4>
<ul>
<li>J = 12 385 kg&middot;m<sup>2</sup> is the thesis's value (section 3.2.3), obtained there from
J = 2&middot;M<sub>gen</sub>/w<sup>2</sup> with M<sub>gen</sub> = 1 527 900 N&middot;m and w = 15.7 rad/s.</li>
<li>The thesis's Dymola equations (section 3.2.2) write J&middot;a = M<sub>in</sub> + M<sub>gen</sub> &minus; M<sub>f</sub>;
with the cut-torque sign convention of the flanges this is the balance above, the load
torque opposing the motion.</li>
<li>The rotor angle <code>phi</code> is fixed at start (<code>phi_start</code>; set
<code>fix_phi_start = false</code> on all but one of several rigidly coupled inertias); the speed
<code>w</code> is not, because with a turbine on the shaft eq 3.24 already
determines it from the penstock flow. Fixing it too would over-determine the start;
<code>w_start</code> is only a start value for the solver. With a turbine whose speed is free
(<a href=\"modelica://KaplanHydro.Components.Turbines.HillChartKaplanTurbine\">HillChartKaplanTurbine</a>)
the speed is a state of the rotor: set <code>fix_w_start = true</code> to start at <code>w_start</code>.</li>
<li>The thesis's J = 12 385 kg&middot;m<sup>2</sup> is used as printed; recomputing
2&middot;M<sub>gen</sub>/w<sup>2</sup> from its rounded M<sub>gen</sub> and w gives 12 397 kg&middot;m<sup>2</sup>.</li>
</ul>
</html>"));
end TurbineInertia;
