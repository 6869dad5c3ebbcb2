within KaplanHydro.Components.Mechanics;
model ShaftPower "Prime mover delivering a prescribed power, given in per unit, to the shaft"
  parameter KaplanHydro.Units.Power P_base = 30e6 "Power base of the input P_pu (the unit's rated power)"
    annotation (Dialog(group="Power"));
  parameter KaplanHydro.Units.AngularVelocity w_min = 0.01
    "Speed below which the torque is computed as power/w_min (finite torque at standstill)"
    annotation (Dialog(group="Power"));

  KaplanHydro.Interfaces.RealInput P_pu "Mechanical power delivered to the shaft [pu of P_base]"
    annotation (Placement(transformation(extent={{-140,-20},{-100,20}})));
  KaplanHydro.Interfaces.Flange_b flange_b "Shaft, towards the generator"
    annotation (Placement(transformation(extent={{90,-10},{110,10}})));

  KaplanHydro.Units.AngularVelocity w "Shaft speed";
  KaplanHydro.Units.Torque tau "Driving torque P_pu*P_base/max(w, w_min)";
  KaplanHydro.Units.Power P "Power delivered to the shaft, tau*w";

equation
  assert(P_base > 0, "ShaftPower: power base P_base = " + String(P_base) + " W must be positive");
  assert(w_min > 0, "ShaftPower: speed floor w_min = " + String(w_min) + " rad/s must be positive");

  w = der(flange_b.phi);
  tau = P_pu*P_base/max(w, w_min);
  // A driving torque: the cut torque into this component is -tau (as the turbines' flange.tau = -M_in).
  flange_b.tau = -tau;
  P = tau*w;

  annotation (
    defaultComponentName="prime",
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,0}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{60,10},{100,-10}}, lineColor={0,0,0}, fillColor={95,95,95},
          fillPattern=FillPattern.HorizontalCylinder),
        Text(extent={{-80,40},{60,-40}}, textString="P", textColor={0,0,0}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-110},{150,-150}}, textString="P_base=%P_base", textColor={0,0,0})}),
    Documentation(info="<html>
<p>A prime mover given by its power rather than by its hydraulics: the standard governor-turbine models of
power-system studies (PSS/E HYGOV, the IEEE 1992 working-group turbine, GovHydro4 of CGMES) compute the
mechanical power PMECH in per unit; this component delivers it to a shaft, e.g. to a
<a href=\"modelica://KaplanHydro.Components.Electrical.SynchronousGenerator\">SynchronousGenerator</a>:</p>
<p>&tau; = P_pu&middot;P_base/max(&omega;, w_min), flange_b.tau = &minus;&tau;, &omega; = d&phi;/dt.</p>
<p>At speeds above w_min it delivers exactly P_pu&middot;P_base; the floor w_min only keeps the torque finite at
standstill. The component has no inertia (put it in the generator's J).</p>
</html>"));
end ShaftPower;
