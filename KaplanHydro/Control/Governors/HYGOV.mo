within KaplanHydro.Control.Governors;
block HYGOV "PSS/E HYGOV hydro turbine-governor: droop speed loop, non-windup limited gate setpoint, gate servo, IEEE 1992 turbine"
  parameter KaplanHydro.Units.PerUnit R = 0.04 "Permanent droop (0: isochronous)"
    annotation (Dialog(group="Governor"));
  parameter KaplanHydro.Units.PerUnit r = 0.3 "Temporary droop" annotation (Dialog(group="Governor"));
  parameter KaplanHydro.Units.Time Tr = 5 "Governor time constant (reset time of the temporary droop)"
    annotation (Dialog(group="Governor"));
  parameter KaplanHydro.Units.Time Tf = 0.05 "Filter time constant" annotation (Dialog(group="Governor"));
  parameter Real VELM = 0.2 "Gate velocity limit: largest rate of the gate setpoint [pu/s]"
    annotation (Dialog(group="Gate"));
  parameter KaplanHydro.Units.PerUnit GMAX = 1 "Largest gate setpoint" annotation (Dialog(group="Gate"));
  parameter KaplanHydro.Units.PerUnit GMIN = 0 "Smallest gate setpoint" annotation (Dialog(group="Gate"));
  parameter KaplanHydro.Units.Time Tg = 0.5 "Gate servo time constant" annotation (Dialog(group="Gate"));
  parameter KaplanHydro.Units.Time Tw = 1.5 "Water starting time at rated flow (ReferenceKaplanUnit: 1.5 s)"
    annotation (Dialog(group="Turbine"));
  parameter Real At = 1.2 "Turbine gain [pu]" annotation (Dialog(group="Turbine"));
  parameter Real Dturb = 0.5 "Turbine damping: PMECH is reduced by Dturb*g*SPEED [pu]"
    annotation (Dialog(group="Turbine"));
  parameter KaplanHydro.Units.PerUnit qNL = 0.08 "No-load flow" annotation (Dialog(group="Turbine"));
  parameter Boolean use_nref_in = false "= true: add the input nref_in to the speed reference"
    annotation (Evaluate=true, HideResult=true, Dialog(group="Speed reference"), choices(checkBox=true));
  parameter KaplanHydro.Units.PerUnit P0 = 0.7 "Initial mechanical power" annotation (Dialog(tab="Initialization"));
  parameter KaplanHydro.Units.PerUnit c_band = 1e-3
    "Band next to GMIN and GMAX in which the non-windup limit brings the gate setpoint to rest"
    annotation (Dialog(tab="Advanced"));

  final parameter KaplanHydro.Units.PerUnit q0 = P0/At + qNL "Initial flow q0 = P0/(At*h0) + qNL with h0 = 1";
  final parameter KaplanHydro.Units.PerUnit gate0 = q0 "Initial gate q0/sqrt(h0) with h0 = 1";
  final parameter KaplanHydro.Units.PerUnit nref0 = R*gate0 "Speed reference of the initial steady state, R*gate0";

  KaplanHydro.Interfaces.RealInput SPEED "Speed deviation (w - w_r)/w_r [pu]"
    annotation (Placement(transformation(extent={{-140,-20},{-100,20}})));
  KaplanHydro.Interfaces.RealInput nref_in if use_nref_in "Change of the speed reference, added to nref0 [pu]"
    annotation (Placement(transformation(extent={{-140,40},{-100,80}})));
  KaplanHydro.Interfaces.RealOutput PMECH "Mechanical power [pu]"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));

  KaplanHydro.Components.Turbines.IEEEHydroTurbine turbine(final Tw=Tw_used, final f_p=0, final At=At, final q_nl=qNL,
    final Dt=Dturb, final use_kaplan=false, final G_start=gate0) "Turbine with rigid water column (IEEE 1992)"
    annotation (Placement(transformation(extent={{40,-10},{60,10}})));

  KaplanHydro.Units.PerUnit nref "Speed reference";
  KaplanHydro.Units.PerUnit e "Error nref - SPEED - R*c";
  KaplanHydro.Units.PerUnit x(start=0, fixed=true) "Filtered error e/(1 + s*Tf)";
  Real dc_free(unit="1/s") "Rate of the compensator (1 + s*Tr)/(r*Tr*s) without limits [pu/s]";
  Real dc_velm(unit="1/s") "Rate limited to the gate velocity limit VELM [pu/s]";
  KaplanHydro.Units.PerUnit c(start=gate0, fixed=true) "Gate setpoint, within [GMIN, GMAX]";
  KaplanHydro.Units.PerUnit g(start=gate0, fixed=true) "Gate opening (servo position)";

protected
  KaplanHydro.Interfaces.RealInput nref_change "Change of the speed reference from the input, else 0";
  final parameter KaplanHydro.Units.Time Tw_used = if Tw > 0 then Tw else 1
    "Tw where it is valid (keeps the equations finite until the assert on Tw reports)";
  final parameter Real rTr = if r > 0 and Tr > 0 then r*Tr else 1 "r*Tr where valid";
  final parameter Real rTf = if r > 0 and Tf > 0 then r*Tf else 1 "r*Tf where valid";
  final parameter KaplanHydro.Units.Time Tg_used = if Tg > 0 then Tg else 1 "Tg where valid";
  final parameter KaplanHydro.Units.PerUnit band = if c_band > 0 then c_band else 1e-3 "c_band where valid";

equation
  assert(R >= 0, "HYGOV: permanent droop R = " + String(R) + " must not be negative (0 is isochronous)");
  assert(r > 0, "HYGOV: temporary droop r = " + String(r) + " must be positive");
  assert(Tr > 0, "HYGOV: governor time constant Tr = " + String(Tr) + " s must be positive");
  assert(Tf > 0, "HYGOV: filter time constant Tf = " + String(Tf) + " s must be positive");
  assert(Tg > 0, "HYGOV: gate servo time constant Tg = " + String(Tg) + " s must be positive");
  assert(VELM > 0, "HYGOV: gate velocity limit VELM = " + String(VELM) + " pu/s must be positive");
  assert(GMAX > GMIN, "HYGOV: gate limits GMIN = " + String(GMIN) + " and GMAX = " + String(GMAX)
    + " must satisfy GMIN < GMAX");
  assert(Tw > 0, "HYGOV: water starting time Tw = " + String(Tw) + " s must be positive");
  assert(At > 0, "HYGOV: turbine gain At = " + String(At) + " must be positive");
  assert(c_band > 0 and c_band < 0.1*(GMAX - GMIN), "HYGOV: c_band = " + String(c_band)
    + " must be positive and below a tenth of GMAX - GMIN");
  assert(gate0 >= GMIN and gate0 <= GMAX, "HYGOV: start gate gate0 = " + String(gate0) + " (from P0 = " + String(P0)
    + ", At = " + String(At) + ", qNL = " + String(qNL) + ") lies outside [GMIN, GMAX] = [" + String(GMIN) + ", "
    + String(GMAX) + "]");

  connect(nref_in, nref_change);
  if not use_nref_in then
    nref_change = 0;
  end if;
  nref = nref0 + nref_change;
  // Speed error with the permanent droop fed back from the gate setpoint.
  e = nref - SPEED - R*c;
  Tf*der(x) = e - x;
  // Transient-droop compensator (1 + s*Tr)/(r*Tr*s): dc/dt = (x + Tr*dx/dt)/(r*Tr), dx/dt from the filter.
  dc_free = x/rTr + (e - x)/rTf;
  dc_velm = min(max(dc_free, -VELM), VELM);
  // Non-windup position limit on the integrator state c: the allowed rate shrinks linearly to zero over the
  // last c_band before GMAX (GMIN), so dc/dt = 0 on the limit when driving further, and a rate that pulls back
  // is passed at once. Continuous in c: no events, no state reset.
  der(c) = min(max(dc_velm, -VELM*min(1, (c - GMIN)/band)), VELM*min(1, (GMAX - c)/band));
  Tg_used*der(g) = c - g;
  turbine.G = g;
  turbine.dw = SPEED;
  PMECH = turbine.Pm;

  annotation (
    defaultComponentName="hygov",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Text(extent={{-90,60},{90,10}}, textString="HYGOV", textColor={0,0,127}),
        Text(extent={{-90,-10},{90,-50}}, textString="R=%R", textColor={0,0,0}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>The hydro turbine-governor HYGOV of PSS/E (the CGMES equivalent is GovHydro1), in per unit of the turbine
rating, with the PSS/E names of its input, output and parameters so that studies can address it directly.
Sources: the PSS/E model library description of HYGOV; the IEEE Working Group report &quot;Hydraulic turbine and
turbine control models for system dynamic studies&quot; (IEEE Trans. Power Systems 7(1), 1992); Kundur, Power
System Stability and Control, sections 9.1&ndash;9.2.</p>
<h4>Equations</h4>
<ul>
<li>speed error e = nref &minus; SPEED &minus; R&middot;c (permanent droop fed back from the gate setpoint c);</li>
<li>filter x = e/(1 + s&middot;T<sub>f</sub>);</li>
<li>transient-droop compensator (1 + s&middot;T<sub>r</sub>)/(r&middot;T<sub>r</sub>&middot;s) from x to c, i.e.
dc/dt = (x + T<sub>r</sub>&middot;dx/dt)/(r&middot;T<sub>r</sub>), with the velocity limit |dc/dt| &le; VELM and the
position limit GMIN &le; c &le; GMAX;</li>
<li>gate servo g = c/(1 + s&middot;T<sub>g</sub>);</li>
<li>turbine (inner component <code>turbine</code>, an
<a href=\"modelica://KaplanHydro.Components.Turbines.IEEEHydroTurbine\">IEEEHydroTurbine</a> without losses):
q = g&middot;&radic;h, T<sub>w</sub>&middot;dq/dt = 1 &minus; h,
PMECH = A<sub>t</sub>&middot;h&middot;(q &minus; q<sub>NL</sub>) &minus; D<sub>turb</sub>&middot;g&middot;SPEED.</li>
</ul>
<h4>Limits without wind-up, event-safe</h4>
<p>The compensator's integrator state is the gate setpoint c itself, so its position limit is a limit on a state.
It is written as a non-windup limited integrator,</p>
<p>&nbsp;&nbsp;dc/dt = min(max(v, &minus;VELM&middot;min(1, (c &minus; GMIN)/c_band)), VELM&middot;min(1, (GMAX &minus; c)/c_band)),
&nbsp;&nbsp;v = min(max(dc<sub>free</sub>/dt, &minus;VELM), VELM):</p>
<ul>
<li>away from the limits (more than c_band) this is the velocity limit alone;</li>
<li>in the last c_band (default 10<sup>&minus;3</sup> pu) before GMAX the allowed opening rate falls linearly to zero, so c
comes to rest on GMAX (exponentially, with time constant c_band/VELM = 5 ms for the defaults) and never passes it; the same at
GMIN for closing;</li>
<li>a rate that pulls c back from the limit (the error reversed) is passed at once: nothing has wound up, because the
integrator state itself is held.</li>
</ul>
<p>The expression is continuous in c and in the error, so a solver needs neither events nor a reinitialisation of the state
(the exact switched form &quot;dc/dt = 0 if c &ge; GMAX and v &gt; 0&quot; would need a state event and is fragile for fixed-step and
co-simulation back ends). The only difference from the ideal limiter is the smooth approach within c_band of a limit.</p>
<h4>Start</h4>
<p>The block starts in the steady state of the initial mechanical power P0 at SPEED = 0 (PSS/E initialisation with
h<sub>0</sub> = 1): q<sub>0</sub> = P0/(A<sub>t</sub>&middot;h<sub>0</sub>) + q<sub>NL</sub>, gate0 = q<sub>0</sub>/&radic;h<sub>0</sub>, c = g = gate0, x = 0
and nref0 = R&middot;gate0. An assert refuses a start gate outside [GMIN, GMAX].</p>
<h4>Speed reference input</h4>
<p>With <code>use_nref_in = true</code> the conditional input <code>nref_in</code> is added to nref0 (a reference change, e.g.
from a <a href=\"modelica://KaplanHydro.Control.Step\">Step</a>); it is absent by default. In steady state the gate follows
&Delta;g = (&Delta;nref &minus; &Delta;&omega;)/R, so on a stiff grid (&Delta;&omega; = 0) &Delta;PMECH = A<sub>t</sub>&middot;&Delta;nref/R.</p>
<h4>Typical values</h4>
<p>The defaults are the typical values of GovHydro1 (R = 0.04, r = 0.3, T<sub>r</sub> = 5 s, T<sub>f</sub> = 0.05 s,
T<sub>g</sub> = 0.5 s, VELM = 0.2 pu/s, GMAX = 1, GMIN = 0, A<sub>t</sub> = 1.2, D<sub>turb</sub> = 0.5, q<sub>NL</sub> = 0.08), except the
water starting time, which is that of the library's reference Kaplan unit (1.5 s).</p>
</html>"));
end HYGOV;
