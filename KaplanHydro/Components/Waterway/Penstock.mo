within KaplanHydro.Components.Waterway;
model Penstock "Rigid penstock with water inertia and turbulent friction (thesis eqs 3.4-3.9)"
  extends KaplanHydro.Interfaces.PartialTwoPort(Q(start=Q_start, fixed=fix_Q_start));

  parameter KaplanHydro.Units.Length L = 1000 "Length of the penstock (thesis table 3.2)"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.Area A = 28 "Cross-sectional area of the penstock (thesis table 3.2)"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.HydraulicResistance Cf = 1.0
    "Turbulent friction coefficient: dp_friction = Cf*Q*|Q| (thesis section 3.2.3)"
    annotation (Dialog(group="Losses"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_start = 200 "Initial volume flow rate (thesis table 3.2)"
    annotation (Dialog(tab="Initialization"));
  parameter Boolean fix_Q_start = true
    "Start at Q_start; set false when another component already fixes this flow (e.g. a second penstock in series)"
    annotation (Evaluate=true, Dialog(tab="Initialization"), choices(checkBox=true));

  KaplanHydro.Units.PressureDifference dp_friction "Pressure drop due to turbulent friction (eq 3.7)";
  KaplanHydro.Units.PressureDifference dp_inertia "Pressure difference accelerating the water column (eq 3.9)";
  KaplanHydro.Units.Velocity v "Mean water velocity";

equation
  assert(L > 0, "Penstock: length L = " + String(L) + " m must be positive");
  assert(A > 0, "Penstock: cross-sectional area A = " + String(A) + " m2 must be positive");
  assert(Cf >= 0, "Penstock: friction coefficient Cf = " + String(Cf) + " Pa.s2/m6 must not be negative");

  v = Q/A;
  // Eq 3.7, written Q*|Q| so that friction always opposes the flow.
  dp_friction = Cf*Q*abs(Q);
  // Eq 3.9: Newton's law for the rigid water column of mass rho*L*A.
  dp_inertia = environment.rho*L/A*der(Q);
  // Eqs 3.4 and 3.6.
  dp = dp_friction + dp_inertia;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,30},{100,-30}}, lineColor={95,95,95}, fillColor={175,175,175},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{-100,20},{100,-20}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.HorizontalCylinder),
        Polygon(points={{40,10},{70,0},{40,-10},{40,10}}, lineColor={255,255,255},
          fillColor={255,255,255}, fillPattern=FillPattern.Solid),
        Line(points={{-60,0},{40,0}}, color={255,255,255}, thickness=0.5),
        Text(extent={{-150,80},{150,40}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-40},{150,-80}}, textString="L=%L", textColor={0,0,0})}),
    Documentation(info="<html>
<p>Penstock (thesis section 3.1.2, Fig. 3.2): a rigid pipe of length
<code>L</code> and area <code>A</code> filled with incompressible water. The state
is the volume flow rate <code>Q</code> (inherited from
<a href=\"modelica://KaplanHydro.Interfaces.PartialTwoPort\">PartialTwoPort</a>).</p>
<h4>Equations</h4>
<ul>
<li>Pressure balance (eqs 3.4, 3.6): p<sub>in</sub> &minus; p<sub>out</sub> =
dp_friction + dp_inertia.</li>
<li>Friction (eq 3.7): dp_friction = Cf&middot;Q&middot;|Q|.</li>
<li>Water inertia (eq 3.9): dp_inertia = &rho;&middot;L/A&middot;dQ/dt.</li>
</ul>
<p>Together: &rho;L/A&middot;dQ/dt = &Delta;p &minus; Cf&middot;Q|Q|.</p>
<h4>Decisions</h4>
<ul>
<li>The thesis writes the friction as Cf&middot;Q<sup>2</sup> (eq 3.7); Q&middot;|Q| is
used so that friction opposes the flow for a reversed flow too.</li>
<li>Cf = 1.0 Pa&middot;s<sup>2</sup>/m<sup>6</sup> is the thesis's rounded value of
36 209 Pa / (200 m<sup>3</sup>/s)<sup>2</sup> = 0.905 (section 3.2.3); the rounded
value is used because the thesis's simulations use it.</li>
<li>Elasticity of water and pipe walls (water hammer waves) is neglected, as in the thesis.</li>
<li>The flow starts at <code>Q_start</code>. Two rigid penstocks in series carry the same flow, so
only one of them may fix it: set <code>fix_Q_start = false</code> on the others.</li>
</ul>
</html>"));
end Penstock;
