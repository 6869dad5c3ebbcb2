within KaplanHydro.Components.Turbines;
model WicketGate "Wicket gate (guide vanes) whose loss depends on the vane angle (thesis eq 3.13)"
  extends KaplanHydro.Interfaces.PartialTwoPort;

  parameter KaplanHydro.Units.HydraulicResistance Cf = 0.5
    "Friction coefficient at the optimal angle (thesis section 3.2.3)"
    annotation (Dialog(group="Losses"));
  parameter KaplanHydro.Units.Angle delta0 = 0.4363323129985824
    "Optimal vane angle with the lowest loss, 25 deg (thesis section 3.1.3)"
    annotation (Dialog(group="Losses"));
  parameter KaplanHydro.Units.Angle delta_max = 1.3962634015954636
    "Largest vane angle (end stop), 80 deg (thesis section 3.1.3)"
    annotation (Dialog(group="Limits"));
  parameter Boolean use_delta_in = false "Take the vane angle from the input delta_in"
    annotation (Evaluate=true, HideResult=true, Dialog(group="Vane angle"), choices(checkBox=true));
  parameter KaplanHydro.Units.Angle delta_fixed = 0.4363323129985824
    "Vane angle when use_delta_in = false, 25 deg (thesis Fig. 3.12)"
    annotation (Dialog(group="Vane angle", enable=not use_delta_in));

  KaplanHydro.Interfaces.RealInput delta_in(unit="rad") if use_delta_in
    "Commanded vane angle [rad], clipped to [0, delta_max]"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={0,120})));

  KaplanHydro.Units.Angle delta "Effective vane angle (delta in thesis Fig. 3.3)";
  Real loss_factor(unit="1") "Angle-dependent loss factor 2 - cos(delta - delta0)";

protected
  KaplanHydro.Interfaces.RealInput delta_command(unit="rad") "Commanded angle from the input or the parameter";

equation
  assert(Cf >= 0, "WicketGate: friction coefficient Cf = " + String(Cf) + " Pa.s2/m6 must not be negative");
  assert(delta_max > 0 and delta_max <= 1.5707963267948966,
    "WicketGate: end stop delta_max = " + String(delta_max) + " rad must lie in (0, pi/2]");
  assert(use_delta_in or (delta_fixed >= 0 and delta_fixed <= delta_max),
    "WicketGate: vane angle delta_fixed = " + String(delta_fixed) + " rad lies outside [0, "
     + String(delta_max) + "] rad (0 to 80 deg)");

  connect(delta_in, delta_command);
  if not use_delta_in then
    delta_command = delta_fixed;
  end if;
  // The vanes cannot move past their end stops: a command beyond them is clipped, as a servo would.
  delta = min(max(delta_command, 0), delta_max);
  loss_factor = 2 - cos(delta - delta0);
  // Eq 3.13, written Q*|Q| so that the loss opposes the flow for a reversed flow too.
  dp = Cf*loss_factor*Q*abs(Q);

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,30},{100,-30}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.HorizontalCylinder),
        Ellipse(extent={{-70,70},{70,-70}}, lineColor={95,95,95}, fillColor={230,230,230},
          fillPattern=FillPattern.Solid),
        Polygon(points={{-8,62},{8,62},{22,20},{6,20},{-8,62}}, lineColor={0,0,0},
          fillColor={95,95,95}, fillPattern=FillPattern.Solid),
        Polygon(points={{62,8},{62,-8},{20,-22},{20,-6},{62,8}}, lineColor={0,0,0},
          fillColor={95,95,95}, fillPattern=FillPattern.Solid),
        Polygon(points={{8,-62},{-8,-62},{-22,-20},{-6,-20},{8,-62}}, lineColor={0,0,0},
          fillColor={95,95,95}, fillPattern=FillPattern.Solid),
        Polygon(points={{-62,-8},{-62,8},{-20,22},{-20,6},{-62,-8}}, lineColor={0,0,0},
          fillColor={95,95,95}, fillPattern=FillPattern.Solid),
        Text(extent={{-150,-80},{150,-120}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Wicket gate (thesis section 3.1.3, Fig. 3.3) between the penstock and the
turbine. The guide vanes are set to the angle &delta; relative to the stay vanes;
the loss is lowest at the optimal angle &delta;<sub>0</sub> = 25&deg; and grows on
either side.</p>
<h4>Equations</h4>
<ul>
<li>Mass balance (eq 3.11): from <a href=\"modelica://KaplanHydro.Interfaces.PartialTwoPort\">PartialTwoPort</a>.</li>
<li>Pressure balance (eq 3.13): p<sub>in</sub> &minus; p<sub>out</sub> =
Cf&middot;(2 &minus; cos(&delta; &minus; &delta;<sub>0</sub>))&middot;Q&middot;|Q|.</li>
</ul>
<h4>Vane angle</h4>
<p>With <code>use_delta_in = false</code> the angle is the parameter
<code>delta_fixed</code>, which must lie within [0, 80&deg;] (checked at
initialisation). With <code>use_delta_in = true</code> the angle comes from the
signal input <code>delta_in</code>; the thesis limits &delta; to zero to eighty degrees
(section 3.1.3), so the command is clipped to the end stops [0, <code>delta_max</code>]
rather than stopping the simulation: a controller that asks for 1.4 rad (thesis
section 4.2.3, slightly above 80&deg; = 1.396 rad) drives the vanes to the end stop.</p>
<h4>Decisions</h4>
<ul>
<li>Q<sup>2</sup> of eq 3.13 is written Q&middot;|Q| (flow reversal).</li>
<li>Cf = 0.5 Pa&middot;s<sup>2</sup>/m<sup>6</sup> is the thesis's rounded value of
18 208 Pa / (200 m<sup>3</sup>/s)<sup>2</sup> = 0.455 (section 3.2.3).</li>
</ul>
</html>"));
end WicketGate;
