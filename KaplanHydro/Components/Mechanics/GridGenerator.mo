within KaplanHydro.Components.Mechanics;
model GridGenerator "Generator on a stiff grid: load torque rising steeply with the speed above synchronous, optional disconnection"
  parameter KaplanHydro.Units.AngularVelocity w_sync = 14.279966607226333
    "Synchronous angular velocity (ReferenceKaplanUnit: 136.4 rpm)" annotation (Dialog(group="Grid"));
  parameter KaplanHydro.Units.RotationalDampingConstant k_sync = 1.5e7
    "Torque per speed deviation: rated torque 2.1 MN.m at 1.0 % above w_sync" annotation (Dialog(group="Grid"));
  parameter KaplanHydro.Units.Time t_disconnect = 1e9
    "Time at which the breaker opens (load rejection); the torque is zero from then on" annotation (Dialog(group="Grid"));

  KaplanHydro.Interfaces.Flange_a flange "Shaft of the generator"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));

  KaplanHydro.Units.AngularVelocity w "Shaft angular velocity";
  KaplanHydro.Units.Torque M_gen "Load torque opposing the rotation";
  KaplanHydro.Units.Power P_el "Power taken by the generator, M_gen*w";

equation
  assert(w_sync > 0, "GridGenerator: synchronous speed w_sync = " + String(w_sync) + " rad/s must be positive");
  assert(k_sync > 0, "GridGenerator: torque coefficient k_sync = " + String(k_sync) + " N.m.s/rad must be positive");

  w = der(flange.phi);
  M_gen = if time < t_disconnect then k_sync*(w - w_sync) else 0;
  flange.tau = M_gen;
  P_el = M_gen*w;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,10},{-60,-10}}, lineColor={0,0,0}, fillColor={95,95,95},
          fillPattern=FillPattern.HorizontalCylinder),
        Ellipse(extent={{-60,60},{60,-60}}, lineColor={0,0,0}, fillColor={255,255,255}, fillPattern=FillPattern.Solid),
        Text(extent={{-40,30},{40,-30}}, textString="G", textColor={0,0,0}),
        Line(points={{60,0},{100,0}}, color={0,0,0}),
        Line(points={{100,40},{100,-40}}, color={0,0,0}, thickness=1),
        Text(extent={{-150,110},{150,70}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>A generator connected to a stiff grid, reduced to its effect on the shaft: the electrical
torque M<sub>gen</sub> = k_sync&middot;(&omega; &minus; &omega;<sub>sync</sub>) takes whatever the turbine delivers
with a small speed rise, like a synchronous machine's damping and synchronising torques
lumped into one stiff damper (or an induction generator's slip). With the default k_sync the
rated torque of the reference unit (2.1 MN&middot;m) needs 1.0 % overspeed and the speed settles
within J/k_sync = 0.06 s of a torque change: for the turbine the grid holds the speed.</p>
<p>At <code>t_disconnect</code> the breaker opens and the torque vanishes: the rotor is then free
and overspeeds (load rejection) until the turbine's own torque vanishes at runaway.</p>
<p>This is not a model of the electrical machine (no rotor angle, no voltage); use a power-system
library for that.</p>
</html>"));
end GridGenerator;
