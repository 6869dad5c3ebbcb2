within KaplanHydro.Control.RunOfRiver;
block HingePointSetpoint
  "Flow-dependent pond set-point of a chain of plants: constant up to a stated flow, then falling linearly with the discharge to a minimum"
  parameter KaplanHydro.Units.Elevation z_normal = 100 "Set-point up to the discharge Q_hinge"
    annotation (Dialog(group="Set-point line"));
  parameter KaplanHydro.Units.Elevation z_min = 98 "Lowest set-point, from the discharge Q_low on"
    annotation (Dialog(group="Set-point line"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_hinge = 600 "Discharge above which the set-point falls"
    annotation (Dialog(group="Set-point line"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_low = 1200 "Discharge at which the set-point reaches z_min"
    annotation (Dialog(group="Set-point line"));

  KaplanHydro.Interfaces.RealInput Q(unit="m3/s") "Discharge the rule reads (the plant's inflow) [m3/s]"
    annotation (Placement(transformation(extent={{-140,-20},{-100,20}})));
  KaplanHydro.Interfaces.RealOutput z_target(unit="m") "Set-point the line gives at Q [m]"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));

  final parameter Real slope(unit="s/m2") = (z_normal - z_min)/max(Q_low - Q_hinge, 1e-6)
    "Fall of the set-point per unit of discharge above Q_hinge [m per m3/s]";

equation
  assert(Q_low > Q_hinge, "HingePointSetpoint " + getInstanceName() + ": Q_low = " + String(Q_low)
    + " m3/s must exceed Q_hinge = " + String(Q_hinge) + " m3/s");
  assert(z_min <= z_normal, "HingePointSetpoint " + getInstanceName() + ": z_min = " + String(z_min)
    + " m must not lie above z_normal = " + String(z_normal) + " m");
  z_target = z_normal - slope*noEvent(min(max(Q - Q_hinge, 0), Q_low - Q_hinge));

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255}, fillPattern=FillPattern.Solid),
        Line(points={{-80,40},{-10,40},{50,-40},{80,-40}}, color={0,0,127}, thickness=0.5),
        Line(points={{-80,-80},{-80,80}}, color={95,95,95}),
        Line(points={{-80,-80},{80,-80}}, color={95,95,95}),
        Text(extent={{-80,90},{80,60}}, textString="z(Q)", textColor={0,0,127}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>The hinge-point rule of chains of run-of-river plants: at low and normal discharge the pond is held
at its normal level at the dam; in a flood the water surface of the pond, which is nearly flat at low
flow, takes a slope, so that holding the dam level would raise the water line upstream (at the upper
plant's tailwater, at the towns along the pond). The set-point at the dam is therefore lowered as the
discharge grows, and the water line turns about a point upstream, the hinge point, whose level stays
within its limits. This block gives the line</p>
<p>z<sub>target</sub>(Q) = z<sub>normal</sub> for Q &le; Q<sub>hinge</sub>,<br>
z<sub>target</sub>(Q) = z<sub>normal</sub> &minus; (z<sub>normal</sub> &minus; z<sub>min</sub>)&middot;(Q &minus; Q<sub>hinge</sub>)/(Q<sub>low</sub> &minus; Q<sub>hinge</sub>) for
Q<sub>hinge</sub> &lt; Q &lt; Q<sub>low</sub>,<br>
z<sub>target</sub>(Q) = z<sub>min</sub> for Q &ge; Q<sub>low</sub>,</p>
<p>continuous and piecewise linear (the operating rules of such chains state it by these break points).
Choose Q_hinge, Q_low and z_min from the backwater curves of the pond so that the level at the hinge point
stays within its limits; the reach's steady profiles
(<a href=\"modelica://KaplanHydro.Functions.OpenChannelSteadyProfile\">OpenChannelSteadyProfile</a>) give them.</p>
<h4>Rate limit</h4>
<p>The line is a target: connect <code>z_target</code> to the input of the same name of
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.PondLevelController\">PondLevelController</a> with
<code>use_z_target_in = true</code>, which moves its set-point towards it at the rate r_setpoint (smooth
saturation) and feeds forward the volume the moving set-point releases, so a fast rise of the discharge does
not ask the plant for a jump of its outflow.</p>
<h4>Checks</h4>
<p>Q_low &le; Q_hinge and z_min above z_normal are rejected with their values.</p>
</html>"));
end HingePointSetpoint;
