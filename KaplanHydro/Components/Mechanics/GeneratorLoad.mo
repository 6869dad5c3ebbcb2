within KaplanHydro.Components.Mechanics;
model GeneratorLoad "Generator load torque on the shaft: thesis law M_gen = 1/2*J*w^2 (eq 3.27) or constant power"
  import KaplanHydro.Types.GeneratorLoadCharacteristic;

  parameter GeneratorLoadCharacteristic characteristic = GeneratorLoadCharacteristic.KineticEnergy
    "Torque law of the load" annotation (Evaluate=true, Dialog(group="Load"));
  parameter KaplanHydro.Units.Inertia J = 12385
    "Inertia of turbine and rotor whose kinetic-energy expression eq 3.27 uses as load law (thesis section 3.2.3)"
    annotation (Dialog(group="Load", enable=characteristic == GeneratorLoadCharacteristic.KineticEnergy));
  // Eq 3.27 takes the torque coefficient from J numerically: the units differ (kg.m2 against
  // N.m.s2/rad2), which is the thesis's slip documented below, not a conversion.
  parameter KaplanHydro.Units.QuadraticTorqueCoefficient k_load = 0.5*J
    "Load torque coefficient: M_gen = k_load*w*|w| (eq 3.27: k_load = J/2)"
    annotation (Dialog(group="Load", enable=characteristic == GeneratorLoadCharacteristic.KineticEnergy));
  parameter KaplanHydro.Units.Power P_nominal = 24e6 "Electrical power of the constant-power load (thesis table 3.2)"
    annotation (Dialog(group="Load", enable=characteristic == GeneratorLoadCharacteristic.ConstantPower));
  parameter KaplanHydro.Units.AngularVelocity w_small = 0.1
    "Speed below which the constant-power load torque is limited to P_nominal/w_small"
    annotation (Dialog(tab="Advanced", enable=characteristic == GeneratorLoadCharacteristic.ConstantPower));

  KaplanHydro.Interfaces.Flange_a flange "Shaft of the generator"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));

  KaplanHydro.Units.AngularVelocity w "Shaft angular velocity";
  KaplanHydro.Units.Torque M_gen "Load torque opposing the rotation (eq 3.27)";
  KaplanHydro.Units.Power P_el "Power taken by the generator, M_gen*w";

equation
  assert(k_load >= 0, "GeneratorLoad: load coefficient k_load = " + String(k_load) + " N.m.s2/rad2 must not be negative");
  assert(P_nominal >= 0, "GeneratorLoad: power P_nominal = " + String(P_nominal) + " W must not be negative");
  assert(w_small > 0, "GeneratorLoad: speed limit w_small = " + String(w_small) + " rad/s must be positive");

  w = der(flange.phi);
  if characteristic == GeneratorLoadCharacteristic.KineticEnergy then
    // Eq 3.27 used as a torque law; w*|w| so that the load still brakes a reversed rotor.
    M_gen = k_load*w*abs(w);
  else
    M_gen = P_nominal/max(w, w_small);
  end if;
  // A load torque opposes the motion: the cut torque into the load is +M_gen.
  flange.tau = M_gen;
  P_el = M_gen*w;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,10},{-60,-10}}, lineColor={0,0,0}, fillColor={95,95,95},
          fillPattern=FillPattern.HorizontalCylinder),
        Ellipse(extent={{-60,60},{60,-60}}, lineColor={0,0,0}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-40,0},{-30,20},{-20,30},{-10,20},{0,0},{10,-20},{20,-30},{30,-20},{40,0}},
          color={0,0,255}, smooth=Smooth.Bezier, thickness=0.5),
        Text(extent={{-150,110},{150,70}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-70},{150,-110}}, textString="%characteristic", textColor={0,0,0})}),
    Documentation(info="<html>
<p>Load torque that the generator puts on the shaft.</p>
<h4>Load laws</h4>
<ul>
<li><code>KineticEnergy</code> (default, thesis eq 3.27): M<sub>gen</sub> = k_load&middot;w&middot;|w| with
k_load = J/2.</li>
<li><code>ConstantPower</code>: M<sub>gen</sub> = P_nominal / max(w, w_small), a grid-connected
generator delivering the constant power P_nominal (24 MW, thesis table 3.2).</li>
</ul>
<h4>Decisions</h4>
<p>The thesis calls M<sub>gen</sub> = &frac12;&middot;J&middot;w<sup>2</sup> a &quot;kinetic rotational
momentum&quot; and uses it as a torque in the momentum balance (eq 3.16), although
&frac12;&middot;J&middot;w<sup>2</sup> is a kinetic energy [J], not a torque [N&middot;m]. What the thesis's model
means, and what its parameter computation in section 3.2.3 relies on
(J = 2&middot;M<sub>gen</sub>/w<sup>2</sup>), is a load torque growing with the square of the speed, like a
fan or a pump. This class implements exactly that: a quadratic speed-dependent
load torque whose coefficient k_load [N&middot;m&middot;s<sup>2</sup>/rad<sup>2</sup>] has the numerical value J/2 of
the thesis. Written as w&middot;|w| it keeps braking a reversed rotor.</p>
<p>With the thesis's values (J = 12 385 kg&middot;m<sup>2</sup>, w = 15.7 rad/s) the load torque is
1.526 MN&middot;m and the power 24.0 MW, the design point of table 3.2.</p>
<p>The constant-power law is singular at standstill; below <code>w_small</code> the torque is
held at P_nominal/w_small.</p>
</html>"));
end GeneratorLoad;
