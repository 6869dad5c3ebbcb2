within KaplanHydro.Components.Turbines;
block IEEEHydroTurbine "IEEE 1992 per-unit hydro turbine with rigid water column, optionally with the GovHydro4 Kaplan tables and blade servo"
  parameter KaplanHydro.Units.Time Tw = 1.5 "Water starting time at rated flow (ReferenceKaplanUnit: 1.5 s)"
    annotation (Dialog(group="Water column"));
  parameter Real f_p = 0 "Head loss coefficient of the penstock: h_loss = f_p*q*|q| [pu]"
    annotation (Dialog(group="Water column"));
  parameter Real At = 1.1 "Turbine gain: ratio of full-load to no-load gate span (IEEE 1992), [pu]"
    annotation (Dialog(group="Turbine"));
  parameter Real q_nl = 0.08 "No-load flow [pu]" annotation (Dialog(group="Turbine"));
  parameter Real Dt = 0.5 "Speed damping: Pm is reduced by Dt*G*dw [pu]" annotation (Dialog(group="Turbine"));
  parameter Real G_min = 1e-3 "Smallest effective opening used in h = (q/G)^2 (a closed gate keeps the head finite) [pu]"
    annotation (Dialog(tab="Advanced"));
  parameter Boolean use_kaplan = false "= true: GovHydro4 Kaplan option (power-vs-gate table, blade cam, blade servo)"
    annotation (Evaluate=true, Dialog(group="Kaplan option"), choices(checkBox=true));
  parameter Real Gv[:] = {0.1, 0.4, 0.5, 0.7, 0.8, 0.9} "Gate nodes of the Kaplan tables [pu], strictly increasing"
    annotation (Dialog(group="Kaplan option", enable=use_kaplan));
  parameter Real Pgv[size(Gv, 1)] = {0, 0.35, 0.468, 0.796, 0.917, 0.99}
    "Power-vs-gate table at the nodes Gv (GovHydro4 typical values) [pu]" annotation (Dialog(group="Kaplan option", enable=use_kaplan));
  parameter Real Bgv[size(Gv, 1)] = {0, 0, 0.1, 0.667, 0.9, 1}
    "Blade-vs-gate cam table at the nodes Gv (GovHydro4 typical values) [pu]" annotation (Dialog(group="Kaplan option", enable=use_kaplan));
  parameter KaplanHydro.Units.Time Tblade = 100 "Blade servo time constant (GovHydro4 typical value)"
    annotation (Dialog(group="Kaplan option", enable=use_kaplan));
  parameter Real k_offcam = 0.5 "Off-cam power loss: Pm is multiplied by 1 - k_offcam*(Bgv(G) - B)^2 [1]"
    annotation (Dialog(group="Kaplan option", enable=use_kaplan));
  parameter Real G_start = 0.6 "Gate opening of the initial steady state [pu]" annotation (Dialog(tab="Initialization"));
  parameter Real G_eff_start = if use_kaplan then KaplanHydro.Functions.Interpolate1D(G_start, Gv, Pgv) else G_start
    "Effective opening of the initial steady state [pu]" annotation (Dialog(tab="Initialization"));
  parameter Real q_start = G_eff_start/sqrt(1 + f_p*G_eff_start^2)
    "Flow of the initial steady state, q = G_eff*sqrt(h) with h = 1 - f_p*q^2 [pu]" annotation (Dialog(tab="Initialization"));
  parameter Real B_start = if use_kaplan then KaplanHydro.Functions.Interpolate1D(G_start, Gv, Bgv) else 0
    "Blade position of the initial steady state: on the cam [pu]" annotation (Dialog(tab="Initialization"));

  KaplanHydro.Interfaces.RealInput G "Gate opening [pu]"
    annotation (Placement(transformation(extent={{-140,20},{-100,60}})));
  KaplanHydro.Interfaces.RealInput dw "Speed deviation (w - w_r)/w_r [pu]"
    annotation (Placement(transformation(extent={{-140,-60},{-100,-20}})));
  KaplanHydro.Interfaces.RealOutput Pm "Mechanical power [pu]"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));

  Real q(start=q_start, fixed=true) "Flow [pu]";
  Real h "Head at the turbine [pu]";
  Real G_eff "Effective opening: G, or Pgv(G) with the Kaplan option [pu]";
  Real B(start=B_start, fixed=true) "Blade position [pu] (follows the cam with the Kaplan option, else stays 0)";
  Real B_cam "Blade position of the cam Bgv(G) [pu] (0 without the Kaplan option)";
  Real k_blade "Off-cam factor 1 - k_offcam*(B_cam - B)^2 (1 without the Kaplan option)";

equation
  assert(Tw > 0, "IEEEHydroTurbine: water starting time Tw = " + String(Tw) + " s must be positive");
  assert(At > 0, "IEEEHydroTurbine: turbine gain At = " + String(At) + " must be positive");
  assert(f_p >= 0, "IEEEHydroTurbine: head loss coefficient f_p = " + String(f_p) + " must not be negative");
  assert(G_min > 0, "IEEEHydroTurbine: G_min = " + String(G_min) + " must be positive");
  assert(not use_kaplan or Tblade > 0, "IEEEHydroTurbine: blade servo time constant Tblade = " + String(Tblade) + " s must be positive");
  for i in 1:size(Gv, 1) - 1 loop
    assert(not use_kaplan or Gv[i + 1] > Gv[i], "IEEEHydroTurbine: gate nodes Gv are not strictly increasing at node "
      + String(i + 1) + " (Gv = " + String(Gv[i + 1]) + " after " + String(Gv[i]) + ")");
  end for;

  if use_kaplan then
    G_eff = max(KaplanHydro.Functions.Interpolate1D(G, Gv, Pgv), G_min);
    B_cam = KaplanHydro.Functions.Interpolate1D(G, Gv, Bgv);
    Tblade*der(B) = B_cam - B;
    k_blade = 1 - k_offcam*(B_cam - B)^2;
  else
    G_eff = max(G, G_min);
    B_cam = 0;
    der(B) = 0;
    k_blade = 1;
  end if;
  // Turbine flow q = G*sqrt(h), solved for the head.
  h = (q/G_eff)^2;
  // Rigid water column (IEEE 1992): Tw*dq/dt = 1 - h - h_loss.
  Tw*der(q) = 1 - h - f_p*q*abs(q);
  Pm = At*h*(q - q_nl)*k_blade - Dt*G*dw;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255}, fillPattern=FillPattern.Solid),
        Text(extent={{-90,60},{90,10}}, textString="IEEE", textColor={0,0,127}),
        Text(extent={{-90,-10},{90,-60}}, textString="q = G*sqrt(h)", textColor={0,0,0}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>The non-linear hydro turbine with inelastic water column of the IEEE Working Group report
&quot;Hydraulic turbine and turbine control models for system dynamic studies&quot; (IEEE Trans.
Power Systems 7(1), 1992), also in Kundur, Power System Stability and Control, section 9.1, in per
unit of the rated flow, head and power:</p>
<ul>
<li>turbine flow q = G&middot;&radic;h, written h = (q/G)<sup>2</sup>;</li>
<li>water column T<sub>w</sub>&middot;dq/dt = 1 &minus; h &minus; f<sub>p</sub>&middot;q|q| (f<sub>p</sub> = 0: lossless);</li>
<li>mechanical power P<sub>m</sub> = A<sub>t</sub>&middot;h&middot;(q &minus; q<sub>nl</sub>) &minus; D&middot;G&middot;&Delta;&omega;.</li>
</ul>
<p>Around a steady state (h<sub>0</sub> = 1, f<sub>p</sub> = 0, q<sub>0</sub> = G<sub>0</sub>) this gives
&Delta;P<sub>m</sub>/&Delta;G = A<sub>t</sub>(1 &minus; (q<sub>0</sub> &minus; q<sub>nl</sub>)T<sub>w</sub>s)/(1 + &frac12;q<sub>0</sub>T<sub>w</sub>s): the
non-minimum-phase response whose initial jump is &minus;2A<sub>t</sub>(1 &minus; q<sub>nl</sub>/q<sub>0</sub>) times the gate step.</p>
<h4>Kaplan option (GovHydro4)</h4>
<p>With <code>use_kaplan = true</code> the block adds the Kaplan parts of the CGMES/PowerFactory model
GovHydro4: the power-versus-gate table P<sub>gv</sub>(G<sub>v</sub>), the blade cam B<sub>gv</sub>(G<sub>v</sub>) (both with the
model's typical values at G<sub>v</sub> = 0.1, 0.4, 0.5, 0.7, 0.8, 0.9) and the blade servo time
constant T<sub>blade</sub> (typical 100 s). The model's published description lists these
parameters but not one unique way of combining them; this block uses:</p>
<ul>
<li>the effective opening G<sub>eff</sub> = P<sub>gv</sub>(G) in place of G in the flow law, so that the steady
power at rated head follows the table's on-cam shape, A<sub>t</sub>(P<sub>gv</sub>(G) &minus; q<sub>nl</sub>);</li>
<li>the blade position T<sub>blade</sub>&middot;dB/dt = B<sub>gv</sub>(G) &minus; B;</li>
<li>an off-cam loss while the blades lag: P<sub>m</sub> is multiplied by 1 &minus; k_offcam&middot;(B<sub>gv</sub>(G) &minus; B)<sup>2</sup>
(this library's choice; k_offcam = 0 leaves only the table).</li>
</ul>
<p>Both tables are interpolated linearly (P<sub>gv</sub>(0.6) = 0.632, B<sub>gv</sub>(0.6) = 0.3835) and <b>held at their
edge values outside [0.1, 0.9]</b>: below 0.1 gate P<sub>gv</sub> = B<sub>gv</sub> = 0 (the effective opening is then
G_min, no flow), above 0.9 up to full gate 1.0 P<sub>gv</sub> = 0.99 and B<sub>gv</sub> = 1, no further gain. Give a
node at 1.0 to describe the last tenth of the stroke.</p>
<h4>Start</h4>
<p>The block starts in the steady state of the gate G_start: q_start = G<sub>eff</sub>/&radic;(1 + f<sub>p</sub>G<sub>eff</sub><sup>2</sup>)
(h = 1 &minus; f<sub>p</sub>q<sup>2</sup>), and the blades on the cam.</p>
</html>"));
end IEEEHydroTurbine;
