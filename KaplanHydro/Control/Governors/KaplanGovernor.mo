within KaplanHydro.Control.Governors;
block KaplanGovernor "Double-regulated Kaplan turbine-governor (GovHydro4 Kaplan option): droop speed loop, rate-limited gate servo, blade cam with blade servo"
  parameter KaplanHydro.Units.PerUnit R = 0.05 "Permanent droop (0: isochronous)"
    annotation (Dialog(group="Governor"));
  parameter KaplanHydro.Units.PerUnit r = 0.3 "Temporary droop" annotation (Dialog(group="Governor"));
  parameter KaplanHydro.Units.Time Tr = 5 "Governor time constant (reset time of the temporary droop)"
    annotation (Dialog(group="Governor"));
  parameter KaplanHydro.Units.Time Tf = 0.05 "Filter time constant" annotation (Dialog(group="Governor"));
  parameter KaplanHydro.Units.Time Tg = 0.5 "Gate servo time constant" annotation (Dialog(group="Gate"));
  parameter Real Uo = 0.2 "Largest gate opening rate [pu/s], positive" annotation (Dialog(group="Gate"));
  parameter Real Uc = -0.2 "Largest gate closing rate [pu/s], negative (CGMES sign)" annotation (Dialog(group="Gate"));
  parameter KaplanHydro.Units.PerUnit GMAX = 1 "Largest gate opening" annotation (Dialog(group="Gate"));
  parameter KaplanHydro.Units.PerUnit GMIN = 0 "Smallest gate opening" annotation (Dialog(group="Gate"));
  parameter KaplanHydro.Units.Time Tw = 1.5 "Water starting time at rated flow (ReferenceKaplanUnit: 1.5 s)"
    annotation (Dialog(group="Turbine"));
  parameter Real At = 1.2 "Turbine gain [pu]" annotation (Dialog(group="Turbine"));
  parameter Real Dturb = 0.5 "Turbine damping: PMECH is reduced by Dturb*g*SPEED [pu]"
    annotation (Dialog(group="Turbine"));
  parameter KaplanHydro.Units.PerUnit qNL = 0.08 "No-load flow" annotation (Dialog(group="Turbine"));
  parameter Real Gv[:] = {0.1, 0.4, 0.5, 0.7, 0.8, 0.9} "Gate nodes of the Kaplan tables [pu], strictly increasing"
    annotation (Dialog(group="Kaplan tables"));
  parameter Real Pgv[size(Gv, 1)] = {0, 0.35, 0.468, 0.796, 0.917, 0.99}
    "Power-vs-gate table at the nodes Gv (GovHydro4 typical values) [pu], strictly increasing"
    annotation (Dialog(group="Kaplan tables"));
  parameter Real Bgv[size(Gv, 1)] = {0, 0, 0.1, 0.667, 0.9, 1}
    "Blade-vs-gate cam table at the nodes Gv (GovHydro4 typical values) [pu]" annotation (Dialog(group="Kaplan tables"));
  parameter KaplanHydro.Units.Time Tblade = 100 "Blade servo time constant (GovHydro4 typical value)"
    annotation (Dialog(group="Kaplan tables"));
  parameter Real k_offcam = 0.5 "Off-cam power loss: PMECH is multiplied by 1 - k_offcam*(Bgv(g) - B)^2 [1]"
    annotation (Dialog(group="Kaplan tables"));
  parameter Boolean use_nref_in = false "= true: add the input nref_in to the speed reference"
    annotation (Evaluate=true, HideResult=true, Dialog(group="Speed reference"), choices(checkBox=true));
  parameter KaplanHydro.Units.PerUnit P0 = 0.7 "Initial mechanical power" annotation (Dialog(tab="Initialization"));
  parameter KaplanHydro.Units.PerUnit c_band = 1e-3
    "Band next to GMIN and GMAX in which the non-windup limit brings the gate setpoint to rest"
    annotation (Dialog(tab="Advanced"));

  final parameter KaplanHydro.Units.PerUnit q0 = P0/At + qNL "Initial flow q0 = P0/(At*h0) + qNL with h0 = 1";
  final parameter KaplanHydro.Units.PerUnit gate0 = KaplanHydro.Functions.Interpolate1D(q0, Pgv, Gv)
    "Initial gate: the inverse of the power-vs-gate table at q0 (Pgv(gate0) = q0)";
  final parameter KaplanHydro.Units.PerUnit nref0 = R*gate0 "Speed reference of the initial steady state, R*gate0";

  KaplanHydro.Interfaces.RealInput SPEED "Speed deviation (w - w_r)/w_r [pu]"
    annotation (Placement(transformation(extent={{-140,-20},{-100,20}})));
  KaplanHydro.Interfaces.RealInput nref_in if use_nref_in "Change of the speed reference, added to nref0 [pu]"
    annotation (Placement(transformation(extent={{-140,40},{-100,80}})));
  KaplanHydro.Interfaces.RealOutput PMECH "Mechanical power [pu]"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));

  KaplanHydro.Components.Turbines.IEEEHydroTurbine turbine(final Tw=Tw_used, final f_p=0, final At=At, final q_nl=qNL,
    final Dt=Dturb, final use_kaplan=true, final Gv=Gv, final Pgv=Pgv, final Bgv=Bgv, final Tblade=Tblade_used,
    final k_offcam=k_offcam, final G_start=gate0) "Turbine with rigid water column and the GovHydro4 Kaplan tables"
    annotation (Placement(transformation(extent={{40,-10},{60,10}})));

  KaplanHydro.Units.PerUnit nref "Speed reference";
  KaplanHydro.Units.PerUnit e "Error nref - SPEED - R*c";
  KaplanHydro.Units.PerUnit x(start=0, fixed=true) "Filtered error e/(1 + s*Tf)";
  Real dc_free(unit="1/s") "Rate of the compensator (1 + s*Tr)/(r*Tr*s) [pu/s]";
  KaplanHydro.Units.PerUnit c(start=gate0, fixed=true) "Gate setpoint, within [GMIN, GMAX]";
  KaplanHydro.Units.PerUnit g(start=gate0, fixed=true) "Gate opening (servo position)";
  Real vg(unit="1/s") "Gate speed, within [Uc, Uo] [pu/s]";

protected
  KaplanHydro.Interfaces.RealInput nref_change "Change of the speed reference from the input, else 0";
  final parameter KaplanHydro.Units.Time Tw_used = if Tw > 0 then Tw else 1
    "Tw where it is valid (keeps the equations finite until the assert on Tw reports)";
  final parameter KaplanHydro.Units.Time Tblade_used = if Tblade > 0 then Tblade else 1 "Tblade where valid";
  final parameter Real rTr = if r > 0 and Tr > 0 then r*Tr else 1 "r*Tr where valid";
  final parameter Real rTf = if r > 0 and Tf > 0 then r*Tf else 1 "r*Tf where valid";
  final parameter KaplanHydro.Units.Time Tg_used = if Tg > 0 then Tg else 1 "Tg where valid";
  final parameter KaplanHydro.Units.PerUnit band = if c_band > 0 then c_band else 1e-3 "c_band where valid";
  final parameter Real k_wall(unit="1/s") = max(max(Uo, -Uc), 1e-3)/band
    "Gain of the non-windup limit: largest setpoint rate per distance from a limit [1/s]";

equation
  assert(R >= 0, "KaplanGovernor: permanent droop R = " + String(R) + " must not be negative (0 is isochronous)");
  assert(r > 0, "KaplanGovernor: temporary droop r = " + String(r) + " must be positive");
  assert(Tr > 0, "KaplanGovernor: governor time constant Tr = " + String(Tr) + " s must be positive");
  assert(Tf > 0, "KaplanGovernor: filter time constant Tf = " + String(Tf) + " s must be positive");
  assert(Tg > 0, "KaplanGovernor: gate servo time constant Tg = " + String(Tg) + " s must be positive");
  assert(Uo > 0, "KaplanGovernor: opening rate Uo = " + String(Uo) + " pu/s must be positive");
  assert(Uc < 0, "KaplanGovernor: closing rate Uc = " + String(Uc) + " pu/s must be negative");
  assert(GMAX > GMIN, "KaplanGovernor: gate limits GMIN = " + String(GMIN) + " and GMAX = " + String(GMAX)
    + " must satisfy GMIN < GMAX");
  assert(Tw > 0, "KaplanGovernor: water starting time Tw = " + String(Tw) + " s must be positive");
  assert(At > 0, "KaplanGovernor: turbine gain At = " + String(At) + " must be positive");
  assert(Tblade > 0, "KaplanGovernor: blade servo time constant Tblade = " + String(Tblade) + " s must be positive");
  assert(c_band > 0 and c_band < 0.1*(GMAX - GMIN), "KaplanGovernor: c_band = " + String(c_band)
    + " must be positive and below a tenth of GMAX - GMIN");
  for i in 1:size(Gv, 1) - 1 loop
    assert(Pgv[i + 1] > Pgv[i], "KaplanGovernor: power-vs-gate table Pgv is not strictly increasing at node "
      + String(i + 1) + " (Pgv = " + String(Pgv[i + 1]) + " after " + String(Pgv[i]) + "), so it cannot be inverted");
  end for;
  assert(q0 >= Pgv[1] and q0 <= Pgv[size(Gv, 1)], "KaplanGovernor: start flow q0 = " + String(q0) + " (from P0 = "
    + String(P0) + ") lies outside the power-vs-gate table [" + String(Pgv[1]) + ", " + String(Pgv[size(Gv, 1)]) + "]");
  assert(gate0 >= GMIN and gate0 <= GMAX, "KaplanGovernor: start gate gate0 = " + String(gate0) + " (from P0 = "
    + String(P0) + ") lies outside [GMIN, GMAX] = [" + String(GMIN) + ", " + String(GMAX) + "]");

  connect(nref_in, nref_change);
  if not use_nref_in then
    nref_change = 0;
  end if;
  nref = nref0 + nref_change;
  e = nref - SPEED - R*c;
  Tf*der(x) = e - x;
  dc_free = x/rTr + (e - x)/rTf;
  // Non-windup position limit on the setpoint (without a velocity limit of its own: the gate servo carries the
  // rate limits): the allowed rate towards a limit is k_wall times the distance from it, so it reaches zero on the
  // limit; k_wall = max(Uo, -Uc)/c_band makes this bite only within about c_band of the limit.
  der(c) = min(max(dc_free, k_wall*(GMIN - c)), k_wall*(GMAX - c));
  // Gate servo with the opening and closing rate limits; it follows a setpoint within [GMIN, GMAX] and so stays there.
  vg = min(max((c - g)/Tg_used, Uc), Uo);
  der(g) = vg;
  turbine.G = g;
  turbine.dw = SPEED;
  PMECH = turbine.Pm;

  annotation (
    defaultComponentName="kaplanGovernor",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Text(extent={{-90,60},{90,10}}, textString="Kaplan", textColor={0,0,127}),
        Text(extent={{-90,-10},{90,-50}}, textString="G, B(G)", textColor={0,0,0}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Turbine-governor of a double-regulated Kaplan unit in the style of the Kaplan option of GovHydro4 (CGMES /
PowerFactory): the wicket gate is moved by a droop speed governor, the runner blades follow the gate through the cam
with the slow blade servo, and the power follows the Kaplan power-versus-gate table. Inputs and outputs are those of
<a href=\"modelica://KaplanHydro.Control.Governors.HYGOV\">HYGOV</a> (SPEED, PMECH, optional nref_in).</p>
<h4>Equations</h4>
<ul>
<li>speed loop as in HYGOV: e = nref &minus; SPEED &minus; R&middot;c, filter x = e/(1 + s&middot;T<sub>f</sub>), transient-droop
compensator (1 + s&middot;T<sub>r</sub>)/(r&middot;T<sub>r</sub>&middot;s) to the gate setpoint c, limited to [GMIN, GMAX] without wind-up
by the event-free non-windup limited integrator
dc/dt = min(max(dc<sub>free</sub>/dt, k(GMIN &minus; c)), k(GMAX &minus; c)) with k = max(U<sub>o</sub>, &minus;U<sub>c</sub>)/c_band: the allowed rate towards a
limit falls to zero on it (c comes to rest there exponentially, time constant 1/k = 5 ms for the defaults, and never passes it),
a rate pulling back is passed at once, and far from a limit the bound is so large that it does not act;</li>
<li>gate servo dg/dt = min(max((c &minus; g)/T<sub>g</sub>, U<sub>c</sub>), U<sub>o</sub>) with the GovHydro4 rate limits U<sub>o</sub> &gt; 0
(opening) and U<sub>c</sub> &lt; 0 (closing); the gate follows a setpoint within [GMIN, GMAX] and so stays there;</li>
<li>turbine (inner component <code>turbine</code>, an
<a href=\"modelica://KaplanHydro.Components.Turbines.IEEEHydroTurbine\">IEEEHydroTurbine</a> with <code>use_kaplan = true</code>
and no losses): effective opening P<sub>gv</sub>(g), q = P<sub>gv</sub>(g)&middot;&radic;h, T<sub>w</sub>&middot;dq/dt = 1 &minus; h, blade
T<sub>blade</sub>&middot;dB/dt = B<sub>gv</sub>(g) &minus; B, PMECH = A<sub>t</sub>&middot;h&middot;(q &minus; q<sub>NL</sub>)&middot;(1 &minus; k_offcam(B<sub>gv</sub>(g) &minus; B)<sup>2</sup>)
&minus; D<sub>turb</sub>&middot;g&middot;SPEED.</li>
</ul>
<p>The published description of GovHydro4 lists its parameters (among them T<sub>g</sub>, U<sub>o</sub>, U<sub>c</sub>, G<sub>max</sub>,
G<sub>min</sub>, R<sub>perm</sub>, R<sub>temp</sub>, T<sub>r</sub>, T<sub>w</sub>, A<sub>t</sub>, D<sub>turb</sub>, q<sub>nl</sub>, T<sub>blade</sub> and the tables
G<sub>v</sub>, P<sub>gv</sub>, B<sub>gv</sub>) but leaves details of the block structure to the implementation. This block takes the speed loop
of HYGOV so that the two governors differ only in the servo and the turbine; the rate limits act on the gate servo
instead of HYGOV's velocity limit on the setpoint.</p>
<h4>Start</h4>
<p>Steady state of P0 at SPEED = 0 with h<sub>0</sub> = 1: q<sub>0</sub> = P0/A<sub>t</sub> + q<sub>NL</sub>; the start gate is the inverse of the
power table, gate0 = P<sub>gv</sub><sup>&minus;1</sup>(q<sub>0</sub>) (linear inverse interpolation, which needs a strictly increasing P<sub>gv</sub>: asserted),
c = g = gate0, blades on the cam B = B<sub>gv</sub>(gate0), nref0 = R&middot;gate0. Asserts refuse a q<sub>0</sub> outside the table and a start
gate outside [GMIN, GMAX].</p>
<h4>Steady droop</h4>
<p>In steady state e = 0, so &Delta;g = (&Delta;nref &minus; &Delta;&omega;)/R, and with the blades back on the cam and h = 1,
&Delta;PMECH = A<sub>t</sub>&middot;(P<sub>gv</sub>(g<sub>1</sub>) &minus; P<sub>gv</sub>(g<sub>0</sub>)) &minus; D<sub>turb</sub>&middot;g&middot;&Delta;&omega;, i.e. A<sub>t</sub>&middot;(dP<sub>gv</sub>/dG)&middot;&Delta;g
within one segment of the table.</p>
<h4>Typical values</h4>
<p>Defaults: the GovHydro4 typical values (R = 0.05, r = 0.3, T<sub>r</sub> = 5 s, T<sub>g</sub> = 0.5 s, U<sub>o</sub> = 0.2 pu/s,
U<sub>c</sub> = &minus;0.2 pu/s, A<sub>t</sub> = 1.2, D<sub>turb</sub> = 0.5, q<sub>NL</sub> = 0.08, T<sub>blade</sub> = 100 s and the Kaplan tables), the filter
T<sub>f</sub> = 0.05 s of HYGOV, and the water starting time of the library's reference Kaplan unit (1.5 s).</p>
</html>"));
end KaplanGovernor;
