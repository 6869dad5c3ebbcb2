within KaplanHydro.Components.Waterway;
model RadialGate "Radial (tainter) spillway gate on a sill: free and submerged orifice flow, weir flow with the lip clear, rate-limited hoist"
  extends KaplanHydro.Interfaces.PartialTwoPort;

  parameter KaplanHydro.Units.Elevation z_sill = 0 "Sill (crest) elevation"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.Length B = 10 "Gate width"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.Length a_max = 10 "Largest lip height above the sill"
    annotation (Dialog(group="Geometry"));
  parameter Real Cc(unit="1") = 0.7 "Contraction coefficient of the jet under the lip, in (0, 1]"
    annotation (Dialog(group="Characteristic"));
  parameter Real Cd_weir(unit="1") = 0.62 "Discharge coefficient of the crest with the lip clear, in (0, 1]"
    annotation (Dialog(group="Characteristic"));
  parameter Real r_transition(unit="1") = 1.25
    "Upstream depth over lip height at which the orifice regime is reached from the weir regime (> 1)"
    annotation (Dialog(group="Characteristic"));
  parameter Real f_drowning(unit="1") = 0.1
    "Width of the free-to-submerged band above the sequent depth, as a fraction of h1 - h_s (> 0)"
    annotation (Dialog(group="Characteristic"));
  parameter KaplanHydro.Units.Velocity v_hoist = 0.005 "Largest hoist speed (lip height rate)"
    annotation (Dialog(group="Hoist"));
  parameter KaplanHydro.Units.Time T_hoist = 10 "Time constant of the hoist for small opening errors"
    annotation (Dialog(group="Hoist"));
  parameter KaplanHydro.Units.Length a_start = 0 "Initial lip height"
    annotation (Dialog(tab="Initialization"));
  parameter KaplanHydro.Units.Elevation z_a = z_sill "Elevation of port_a (must equal that of the port it connects to)"
    annotation (Dialog(group="Ports"));
  parameter KaplanHydro.Units.Elevation z_b = z_sill "Elevation of port_b (must equal that of the port it connects to)"
    annotation (Dialog(group="Ports"));
  parameter KaplanHydro.Units.Length a_small = 1e-4
    "Lip height used in the orifice law below it (a closed gate leaks as this opening)"
    annotation (Dialog(tab="Advanced"));
  parameter KaplanHydro.Units.Height dh_small = 1e-4 "Depth scale of the smooth positive part of the heads"
    annotation (Dialog(tab="Advanced"));
  parameter Real D_small = 1e-6 "Weir regime: scale [m^1.5] of the Villemonte regularisation"
    annotation (Dialog(tab="Advanced"));
  parameter Real q_small = 1e-4 "Submerged orifice: unit discharge [m2/s] below which the flow turns linear in the head difference"
    annotation (Dialog(tab="Advanced"));

  KaplanHydro.Interfaces.RealInput a_ref(unit="m") "Commanded lip height above the sill [m]"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={0,120})));
  KaplanHydro.Interfaces.RealOutput opening(unit="m") "Lip height a [m]"
    annotation (Placement(transformation(extent={{100,50},{120,70}})));

  KaplanHydro.Units.Length a(start=a_start, fixed=true) "Lip height above the sill";
  KaplanHydro.Units.Elevation z_up "Water level at port_a";
  KaplanHydro.Units.Elevation z_down "Water level at port_b";
  KaplanHydro.Units.Height h_a "Depth of port_a's level above the sill";
  KaplanHydro.Units.Height h_b "Depth of port_b's level above the sill";
  Real w(unit="1") "Weight of the orifice regime: 0 lip clear (weir), 1 lip under the surface (orifice)";
  Real q_weir(unit="m2/s") "Unit discharge of the weir regime (signed)";
  Real q_orifice(unit="m2/s") "Unit discharge of the orifice regime (signed)";
  KaplanHydro.Units.Height h_conjugate "Sequent depth of the contracted jet Cc*a (free while the tailwater is below it)";
  Real submerged(unit="1") "Drowning of the orifice jet: 0 free (tailwater below the sequent depth), 1 submerged";
  KaplanHydro.Units.Volume V_passed(start=0, fixed=true) "Water volume that has passed the gate";

protected
  KaplanHydro.Units.Height H_a "Smooth positive part of h_a";
  KaplanHydro.Units.Height H_b "Smooth positive part of h_b";
  KaplanHydro.Units.Height h_high "Higher of H_a, H_b (the upstream side for the flow's direction)";
  KaplanHydro.Units.Height h_low "Lower of H_a, H_b";
  Real D "H_a^1.5 - H_b^1.5 [m^1.5]";
  Real direction(unit="1") "+1 from a to b, -1 from b to a";
  KaplanHydro.Units.Length y_jet "Thickness of the contracted jet Cc*max(a, a_small)";
  Real q_free(unit="m2/s") "Free orifice unit discharge";
  Real q_drowned(unit="m2/s") "Submerged orifice unit discharge (energy-momentum)";
  Real alpha "(1/y_jet^2 - 1/h_high^2)/2 [1/m2]";
  Real bq "h_high*alpha + 1/h_low - 1/y_jet [1/m]";
  Real u "q^2/g of the submerged orifice [m3]";
  KaplanHydro.Units.Length a_cmd "Command limited to [0, a_max]";

equation
  assert(B > 0, "RadialGate " + getInstanceName() + ": width B = " + String(B) + " m must be positive");
  assert(a_max > 0, "RadialGate " + getInstanceName() + ": largest lip height a_max = " + String(a_max) + " m must be positive");
  assert(Cc > 0 and Cc <= 1, "RadialGate " + getInstanceName() + ": contraction coefficient Cc = " + String(Cc)
    + " must lie in (0, 1]");
  assert(Cd_weir > 0 and Cd_weir <= 1, "RadialGate " + getInstanceName() + ": discharge coefficient Cd_weir = "
    + String(Cd_weir) + " must lie in (0, 1]");
  assert(r_transition > 1, "RadialGate " + getInstanceName() + ": r_transition = " + String(r_transition)
    + " must exceed 1");
  assert(f_drowning > 0 and f_drowning < 1, "RadialGate " + getInstanceName() + ": f_drowning = " + String(f_drowning)
    + " must lie in (0, 1)");
  assert(v_hoist > 0 and T_hoist > 0, "RadialGate " + getInstanceName() + ": hoist speed v_hoist = " + String(v_hoist)
    + " m/s and time constant T_hoist = " + String(T_hoist) + " s must be positive");
  assert(a_start >= 0 and a_start <= a_max, "RadialGate " + getInstanceName() + ": initial lip height a_start = "
    + String(a_start) + " m must lie in [0, a_max]");

  // Hoist: a first-order approach with time constant T_hoist whose speed saturates smoothly at v_hoist.
  a_cmd = noEvent(min(max(a_ref, 0), a_max));
  der(a) = v_hoist*(a_cmd - a)/sqrt((a_cmd - a)^2 + (v_hoist*T_hoist)^2);
  opening = a;

  z_up = z_a + (port_a.p - environment.p_atm)/(environment.rho*environment.g);
  z_down = z_b + (port_b.p - environment.p_atm)/(environment.rho*environment.g);
  h_a = z_up - z_sill;
  h_b = z_down - z_sill;
  H_a = 0.5*(h_a + sqrt(h_a^2 + dh_small^2));
  H_b = 0.5*(h_b + sqrt(h_b^2 + dh_small^2));
  D = H_a^1.5 - H_b^1.5;
  h_high = noEvent(max(H_a, H_b));
  h_low = noEvent(min(H_a, H_b));
  direction = noEvent(if H_a >= H_b then 1 else -1);

  // Weir regime (lip clear): the Villemonte-submerged crest of Weir.
  q_weir = Cd_weir*2/3*sqrt(2*environment.g)*noEvent(max(h_high, 1e-12))^0.9225*D*(D^2 + D_small^2)^(-0.3075);

  // Orifice regime (Henderson 1966, sec. 6.5 and 6.6).
  y_jet = Cc*noEvent(max(a, a_small));
  // Energy from the upstream section to the vena contracta: h1 + q^2/(2g h1^2) = y + q^2/(2g y^2).
  q_free = y_jet*h_high*sqrt(2*environment.g/(h_high + y_jet));
  // Momentum from the vena contracta to the tailwater: the sequent depth of the jet.
  h_conjugate = 0.5*y_jet*(sqrt(1 + 8*q_free^2/(environment.g*y_jet^3)) - 1);
  // Submerged: energy upstream -> vena contracta (depth y over the jet) and momentum vena contracta ->
  // tailwater eliminate y: alpha^2 u^2 - 2 bq u + (h1^2 - h2^2) = 0 with u = q^2/g, smaller root.
  // The depths are positive (H >= dh_small^2/(4|h|)); the floor of 1e-12 m (here and in q_weir) keeps the
  // quotients and the slope of h^0.9225 finite at an iterate of zero depth, and changes nothing closer than
  // 2.5 km to the sill.
  alpha = 0.5*(1/y_jet^2 - 1/noEvent(max(h_high, 1e-12))^2);
  bq = h_high*alpha + 1/noEvent(max(h_low, 1e-12)) - 1/y_jet;
  u = noEvent(if h_low > h_conjugate then (h_high^2 - h_low^2)/(bq + sqrt(max(bq^2 - alpha^2*(h_high^2 - h_low^2), 0))) else 0);
  q_drowned = sqrt(environment.g)*u/(u^2 + q_small^4/environment.g^2)^0.25;
  q_orifice = direction*((1 - submerged)*q_free + submerged*q_drowned);

  // Weir while the lip is above the surface, orifice once the surface is r_transition*a above the sill.
  submerged = noEvent(min(max((h_low - h_conjugate)/(f_drowning*max(h_high - h_conjugate, dh_small)), 0), 1));
  w = noEvent(min(max((h_high - a)/((r_transition - 1)*max(a, a_small)), 0), 1));
  Q = B*(w*q_orifice + (1 - w)*q_weir);
  der(V_passed) = Q;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,60},{0,-100}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{0,-60},{100,-100}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{-100,-100},{100,-110}}, lineColor={95,95,95}, fillColor={175,175,175},
          fillPattern=FillPattern.Solid),
        Line(points={{0,-70},{10,-20},{10,30},{0,80}}, color={0,0,0}, thickness=1, smooth=Smooth.Bezier),
        Line(points={{0,-70},{60,10}}, color={0,0,0}),
        Line(points={{0,80},{60,10}}, color={0,0,0}),
        Text(extent={{-150,-115},{150,-145}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Radial (tainter) gate on a spillway sill at <code>z_sill</code>, width B. The opening is the lip height
a above the sill, driven towards the command <code>a_ref</code> (limited to [0, a_max]) by a hoist:
da/dt = v<sub>h</sub>&middot;e/&radic;(e<sup>2</sup> + (v<sub>h</sub>T<sub>h</sub>)<sup>2</sup>), e = a_ref &minus; a, a first-order
response with time constant T<sub>h</sub> for small errors whose speed saturates (smoothly, without events) at the
hoist speed v<sub>h</sub> for large ones. The levels on both sides follow from the port pressures with the
elevation convention of the <a href=\"modelica://KaplanHydro.Components.Waterway\">Waterway</a> package;
h<sub>1</sub> is the depth above the sill on the high side, h<sub>2</sub> on the low side (smooth positive parts, as
in <a href=\"modelica://KaplanHydro.Components.Waterway.Weir\">Weir</a>).</p>
<h4>Regimes (unit discharge q = Q/B)</h4>
<ul>
<li><b>Free orifice</b> (Henderson, <i>Open Channel Flow</i>, 1966, sec. 6.5, eq. 6.21; Chanson,
<i>The Hydraulics of Open Channel Flow</i>, 2004, ch. 3): energy from the upstream section to the vena
contracta of depth y<sub>c</sub> = C<sub>c</sub>a, h<sub>1</sub> + q<sup>2</sup>/(2gh<sub>1</sub><sup>2</sup>) = y<sub>c</sub> + q<sup>2</sup>/(2gy<sub>c</sub><sup>2</sup>),
gives q = y<sub>c</sub>h<sub>1</sub>&radic;(2g/(h<sub>1</sub> + y<sub>c</sub>)), independent of the tailwater while it lies below the
sequent depth of the jet, h<sub>s</sub> = (y<sub>c</sub>/2)(&radic;(1 + 8F<sup>2</sup>) &minus; 1), F<sup>2</sup> = q<sup>2</sup>/(gy<sub>c</sub><sup>3</sup>)
(the hydraulic jump from the vena contracta). C<sub>c</sub> = 0.7 is a mid value for radial gates; Henderson
(fig. 6.16, after Toch) gives 0.6 to 0.8 with the lip angle.</li>
<li><b>Submerged orifice</b> (h<sub>2</sub> &gt; h<sub>s</sub>; Henderson sec. 6.5, the energy&ndash;momentum method):
energy from upstream to the vena contracta, where the jet of thickness y<sub>c</sub> lies under a depth y,
h<sub>1</sub> + q<sup>2</sup>/(2gh<sub>1</sub><sup>2</sup>) = y + q<sup>2</sup>/(2gy<sub>c</sub><sup>2</sup>), and momentum from there to the
tailwater, y<sup>2</sup>/2 + q<sup>2</sup>/(gy<sub>c</sub>) = h<sub>2</sub><sup>2</sup>/2 + q<sup>2</sup>/(gh<sub>2</sub>). Eliminating y leaves
&alpha;<sup>2</sup>u<sup>2</sup> &minus; 2&beta;u + (h<sub>1</sub><sup>2</sup> &minus; h<sub>2</sub><sup>2</sup>) = 0 in u = q<sup>2</sup>/g, with
&alpha; = (1/y<sub>c</sub><sup>2</sup> &minus; 1/h<sub>1</sub><sup>2</sup>)/2 and &beta; = h<sub>1</sub>&alpha; + 1/h<sub>2</sub> &minus; 1/y<sub>c</sub>; its smaller root,
written u = (h<sub>1</sub><sup>2</sup> &minus; h<sub>2</sub><sup>2</sup>)/(&beta; + &radic;(&beta;<sup>2</sup> &minus; &alpha;<sup>2</sup>(h<sub>1</sub><sup>2</sup> &minus; h<sub>2</sub><sup>2</sup>))) to avoid
cancellation, is explicit (no iteration). At h<sub>2</sub> = h<sub>s</sub> it gives y = y<sub>c</sub> and the free
discharge; as h<sub>2</sub> &rarr; h<sub>1</sub> the flow goes to zero.
The square root q = &radic;(gu) has an infinite slope at u = 0; it is written
&radic;g&middot;u/(u<sup>2</sup> + u<sub>s</sub><sup>2</sup>)<sup>1/4</sup>, u<sub>s</sub> = q_small<sup>2</sup>/g, linear in the head difference
near equal levels and within (u<sub>s</sub>/u)<sup>2</sup>/4 of &radic;(gu) elsewhere.</li>
<li><b>Weir</b> (the lip clear of the water surface, how floods pass): the sill acts as a crest with the
discharge coefficient C<sub>d,weir</sub> and the Villemonte submergence of
<a href=\"modelica://KaplanHydro.Components.Waterway.Weir\">Weir</a>.</li>
</ul>
<h4>Transition between the free and the submerged orifice (decision)</h4>
<p>Solving the two equations shows that at h<sub>2</sub> = h<sub>s</sub> they have two solutions: the free one
(y = y<sub>c</sub>, q<sub>free</sub>) and a drowned one with y well above y<sub>c</sub> and a smaller discharge (about
10 % smaller for h<sub>1</sub>/a = 5, C<sub>c</sub> = 0.7); the branch through the free solution continues to
y &lt; y<sub>c</sub> for a higher tailwater, which is not physical, and the drowned branch folds back just below
h<sub>s</sub>. The smaller root used above is the drowned branch. So that the discharge stays continuous, the free
and the drowned discharges are blended linearly over a band above the sequent depth,
q = (1 &minus; s)q<sub>free</sub> + s&middot;q<sub>drowned</sub>, s = clip((h<sub>2</sub> &minus; h<sub>s</sub>)/(f<sub>d</sub>(h<sub>1</sub> &minus; h<sub>s</sub>)), 0, 1)
(f<sub>d</sub> = <code>f_drowning</code> = 0.1): exactly free up to h<sub>s</sub>, exactly the energy&ndash;momentum
discharge from h<sub>s</sub> + f<sub>d</sub>(h<sub>1</sub> &minus; h<sub>s</sub>) on. The output <code>submerged</code> is s.</p>
<h4>Transition between the weir and the orifice regime (decision)</h4>
<p>The two laws do not give the same flow when the lip touches the surface (h<sub>1</sub> = a), because the
free surface then curves down under the lip. The flow is blended linearly,
Q = B(w&middot;q<sub>orifice</sub> + (1 &minus; w)&middot;q<sub>weir</sub>), with
w = clip((h<sub>1</sub> &minus; a)/((r<sub>t</sub> &minus; 1)a), 0, 1): pure weir while the lip is above the upstream
surface (h<sub>1</sub> &le; a), pure orifice from h<sub>1</sub> = r<sub>t</sub>a on (r<sub>t</sub> = 1.25 by default; a band of this
kind between gate and weir flow is common practice in river models, the value is a choice, not a
measurement). The flow is continuous across both transitions.</p>
<h4>Direction and zero head</h4>
<p>Every law is applied with the high side as upstream and the sign of the head difference, so the gate
is antisymmetric, passes no flow at equal levels and a finite reverse flow for a reverse head. A closed gate
(a = 0) leaks as an opening of <code>a_small</code> (1e-4 m by default, about 1e-3 m<sup>3</sup>/s for a 10 m gate
under 10 m of head), which keeps the orifice law finite. <code>V_passed</code> integrates the flow.</p>
</html>"));
end RadialGate;
