within KaplanHydro.Components.Electrical;
model SynchronousGenerator "Synchronous generator as rotor inertia with the electrical torque of its port (swing equation)"
  parameter KaplanHydro.Units.Power P_r = 30e6 "Rated power, the power base of the per-unit quantities"
    annotation (Dialog(group="Rating"));
  parameter KaplanHydro.Units.Frequency f_r = 50 "Rated frequency, the frequency base"
    annotation (Dialog(group="Rating"));
  parameter Integer p = 22 "Number of pole pairs (22 at 50 Hz: 136.4 rpm, ReferenceKaplanUnit)"
    annotation (Dialog(group="Rating"));
  parameter KaplanHydro.Units.Time H = 3 "Inertia constant J*w_r^2/(2*P_r) of generator and turbine rotor"
    annotation (Dialog(group="Rotor"));
  parameter KaplanHydro.Units.Inertia J = 2*H*P_r/w_r^2
    "Moment of inertia of the rotating masses on the shaft (default from H: 8.83e5 kg.m2)"
    annotation (Dialog(group="Rotor"));
  parameter KaplanHydro.Units.RotationalDampingConstant Km = 0
    "Mechanical friction (bearings, windage): torque Km*w"
    annotation (Dialog(group="Rotor"));
  parameter KaplanHydro.Units.AngularVelocity w_small = 1e-3*w_r
    "Speed below which the electrical torque is computed as P_el/w_small (no division by zero at standstill)"
    annotation (Dialog(tab="Advanced"));
  parameter KaplanHydro.Units.AngularVelocity w_start = w_r "Speed at the start (default: synchronous)"
    annotation (Dialog(tab="Initialization"));
  parameter Boolean fix_w_start = true
    "Start at w_start; set false when another rigidly coupled rotor already fixes the speed"
    annotation (Evaluate=true, Dialog(tab="Initialization"), choices(checkBox=true));
  parameter KaplanHydro.Units.Angle phi_start = 0 "Rotor angle at the start"
    annotation (Dialog(tab="Initialization"));
  parameter Boolean fix_phi_start = true
    "Start at phi_start; set false when another rigidly coupled rotor already fixes the angle"
    annotation (Evaluate=true, Dialog(tab="Initialization"), choices(checkBox=true));
  // max() keeps the bases finite for f_r <= 0 or p < 1, so that their asserts report them, not a division by zero.
  final parameter KaplanHydro.Units.AngularVelocity w_r = 2*3.141592653589793*max(f_r, 1e-6)/max(p, 1)
    "Rated (synchronous) mechanical speed 2*pi*f_r/p, the speed base";

  KaplanHydro.Interfaces.Flange_a flange_a "Shaft, towards the turbine"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));
  KaplanHydro.Interfaces.ElectricalPort port "Terminals: frequency and delivered power (port.P = -P_el)"
    annotation (Placement(transformation(extent={{90,-10},{110,10}})));
  KaplanHydro.Interfaces.RealOutput dw "Speed deviation (w - w_r)/w_r [pu]"
    annotation (Placement(transformation(extent={{-10,-10},{10,10}}, rotation=270, origin={0,-110})));

  KaplanHydro.Units.Angle phi(start=phi_start, fixed=fix_phi_start) "Rotor angle";
  KaplanHydro.Units.AngularVelocity w(start=w_start, fixed=fix_w_start) "Rotor speed";
  KaplanHydro.Units.Frequency f "Electrical frequency p*w/(2*pi)";
  KaplanHydro.Units.Torque tau_el "Electrical (air-gap) torque P_el/max(w, w_small)";
  KaplanHydro.Units.Power P_el "Electrical power delivered at the terminals, -port.P";
  KaplanHydro.Units.Power P_mech "Mechanical power from the turbine, flange_a.tau*w";
  KaplanHydro.Units.Power P_friction "Friction loss Km*w^2";
  Real E_kin(unit="J") "Kinetic energy of the rotor J*w^2/2";

protected
  // A positive inertia in the equations, so that H <= 0 or J <= 0 is reported by its assert, not by a failed solve.
  parameter KaplanHydro.Units.Inertia J_pos = max(J, 1e-6) "Moment of inertia used in the equations"
    annotation (Dialog(tab="Advanced"));

equation
  assert(P_r > 0, "SynchronousGenerator: rated power P_r = " + String(P_r) + " W must be positive");
  assert(f_r > 0, "SynchronousGenerator: rated frequency f_r = " + String(f_r) + " Hz must be positive");
  assert(p >= 1, "SynchronousGenerator: number of pole pairs p = " + String(p) + " must be at least 1");
  assert(H > 0, "SynchronousGenerator: inertia constant H = " + String(H) + " s must be positive");
  assert(J > 0, "SynchronousGenerator: moment of inertia J = " + String(J) + " kg.m2 must be positive");
  assert(Km >= 0, "SynchronousGenerator: friction coefficient Km = " + String(Km) + " N.m.s/rad must not be negative");
  assert(w_small > 0, "SynchronousGenerator: speed floor w_small = " + String(w_small) + " rad/s must be positive");

  phi = flange_a.phi;
  w = der(phi);
  // Swing equation in SI (Kundur section 3.9, before normalisation): turbine torque minus electrical
  // torque minus friction accelerates the rotor.
  J_pos*der(w) = flange_a.tau - tau_el - Km*w;
  tau_el = P_el/max(w, w_small);
  port.P = -P_el;
  f = p*w/(2*3.141592653589793);
  port.f = f;
  dw = (w - w_r)/w_r;
  P_mech = flange_a.tau*w;
  P_friction = Km*w^2;
  E_kin = 0.5*J_pos*w^2;

  annotation (
    defaultComponentName="generator",
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,10},{-60,-10}}, lineColor={0,0,0}, fillColor={95,95,95},
          fillPattern=FillPattern.HorizontalCylinder),
        Ellipse(extent={{-60,60},{60,-60}}, lineColor={0,0,0}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-36,0},{-26,18},{-14,24},{-4,14},{0,0},{4,-14},{14,-24},{26,-18},{36,0}},
          color={0,0,255}, smooth=Smooth.Bezier, thickness=0.5),
        Line(points={{60,0},{90,0}}, color={0,0,255}),
        Text(extent={{-150,110},{150,70}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-64},{150,-94}}, textString="H=%H s", textColor={0,0,0})}),
    Documentation(info="<html>
<p>The synchronous generator of a unit as the speed governor sees it: the rotating masses of runner, shaft and
rotor (moment of inertia J) driven by the turbine's torque on <code>flange_a</code> and braked by the electrical
torque of the power delivered at <code>port</code>. The speed sets the frequency of the port. Voltage and
flux dynamics are left out (constant voltage behind the transient reactance); the power the machine delivers
is determined by what is connected to its port (an
<a href=\"modelica://KaplanHydro.Components.Electrical.IslandLoad\">IslandLoad</a>, an
<a href=\"modelica://KaplanHydro.Components.Electrical.InfiniteBus\">InfiniteBus</a>, nothing behind an open
<a href=\"modelica://KaplanHydro.Components.Electrical.Breaker\">Breaker</a>).</p>
<h4>Equations</h4>
<ul>
<li>Swing equation in SI: J&middot;d&omega;/dt = &tau;<sub>m</sub> &minus; P<sub>el</sub>/&omega; &minus; K<sub>m</sub>&middot;&omega;, with
&tau;<sub>m</sub> = flange_a.tau (Kundur, Power System Stability and Control, section 3.9).</li>
<li>Port: port.P = &minus;P<sub>el</sub>, port.f = f = p&middot;&omega;/(2&pi;).</li>
<li>Speed deviation (output <code>dw</code>): &Delta;&omega; = (&omega; &minus; &omega;<sub>r</sub>)/&omega;<sub>r</sub>,
&omega;<sub>r</sub> = 2&pi;f<sub>r</sub>/p.</li>
<li>Reported: P_mech = &tau;<sub>m</sub>&middot;&omega;, P_friction = K<sub>m</sub>&omega;<sup>2</sup>,
E_kin = J&omega;<sup>2</sup>/2, so that dE_kin/dt = P_mech &minus; P_el &minus; P_friction exactly (for
&omega; &gt; w_small).</li>
</ul>
<h4>Per-unit form</h4>
<p>With H = J&omega;<sub>r</sub><sup>2</sup>/(2P<sub>r</sub>) and the powers in per unit of P<sub>r</sub>, multiplying the
swing equation by &omega;/P<sub>r</sub> gives 2H&middot;(&omega;/&omega;<sub>r</sub>)&middot;d(&Delta;&omega;)/dt =
P<sub>m</sub> &minus; P<sub>e</sub> &minus; P<sub>f</sub>, i.e. near rated speed the classical
2H&middot;d(&Delta;&omega;)/dt = P<sub>m</sub> &minus; P<sub>e</sub> (Kundur section 3.9, without the damping term, which belongs to the
grid: see InfiniteBus). This class keeps the exact SI form; the factor &omega;/&omega;<sub>r</sub> matters only far from
rated speed (load rejection).</p>
<h4>Parameters and decisions</h4>
<ul>
<li>P_r is the power base and f_r the frequency base; p pole pairs give the rated speed 2&pi;f_r/p
(22 pole pairs: 136.4 rpm, the <a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">reference unit</a>).</li>
<li>J defaults to 2HP<sub>r</sub>/&omega;<sub>r</sub><sup>2</sup> from the inertia constant H (hydro units: 2&ndash;4 s,
Kundur table 3.2). J is the inertia of <b>all</b> masses on the shaft: connect the turbine's flange directly
to <code>flange_a</code>, without a separate TurbineInertia.</li>
<li>The electrical torque is P<sub>el</sub>/max(&omega;, w_small): the floor w_small (default 0.1 % of rated
speed) only keeps the model finite at standstill, where the constant-power reading of the port has no
meaning; at and above w_small the energy balance is exact.</li>
<li>The speed starts at w_start (default rated speed) and the angle at phi_start; either can be freed
(fix_w_start, fix_phi_start) when a rigidly coupled rotor fixes it.</li>
</ul>
</html>"));
end SynchronousGenerator;
