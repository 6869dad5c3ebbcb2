within KaplanHydro.Components.Electrical;
model InfiniteBus "Infinite bus seen by a classical machine: P = E*V/X*sin(delta) plus damping"
  parameter KaplanHydro.Units.Power P_base = 30e6 "Power base of the per-unit parameters (the generator's rated power)"
    annotation (Dialog(group="Base values"));
  parameter KaplanHydro.Units.Frequency f_n = 50 "Frequency of the bus" annotation (Dialog(group="Base values"));
  parameter KaplanHydro.Units.PerUnit E = 1.1 "Internal voltage of the machine behind its transient reactance"
    annotation (Dialog(group="Network"));
  parameter KaplanHydro.Units.PerUnit V = 1.0 "Voltage of the infinite bus" annotation (Dialog(group="Network"));
  parameter KaplanHydro.Units.PerUnit X = 0.6
    "Total reactance between internal voltage and bus: transient reactance, transformer and line"
    annotation (Dialog(group="Network"));
  parameter KaplanHydro.Units.PerUnit D = 2
    "Damping: power [pu of P_base] per speed deviation [pu] (damper windings and the network)"
    annotation (Dialog(group="Network"));
  parameter KaplanHydro.Units.PerUnit P_start = 0.8
    "Power at the start [pu of P_base]; sets the start angle delta_start = asin(P_start*X/(E*V))"
    annotation (Dialog(tab="Initialization"));
  parameter KaplanHydro.Units.Angle delta_step = 0 "Step of the bus angle (a disturbance in the network)"
    annotation (Dialog(group="Disturbance"));
  parameter KaplanHydro.Units.Time t_step = 1e9 "Time of the bus-angle step (default: never)"
    annotation (Dialog(group="Disturbance"));
  final parameter KaplanHydro.Units.Angle delta_start = asin(min(max(P_start*X_pos/EV_pos, -1), 1))
    "Start angle of the internal voltage against the bus";
  final parameter Real K_s(unit="1") = E*V/X_pos*cos(delta_start)
    "Synchronising power coefficient at the start [pu of P_base per rad]";

  KaplanHydro.Interfaces.ElectricalPort port "Terminals of the machine (power into the bus)"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));

  KaplanHydro.Units.Angle delta(start=delta_start, fixed=true)
    "Angle of the machine's internal voltage against the (unstepped) bus";
  KaplanHydro.Units.Angle delta_bus "Bus angle: 0, delta_step from t_step on";
  KaplanHydro.Units.Power P "Power taken from the machine, port.P";
  KaplanHydro.Units.PerUnit P_pu "P in per unit of P_base";
  KaplanHydro.Units.Frequency f "Frequency of the machine at the port";

protected
  // A positive reactance and voltage product, so that X <= 0, E <= 0 or V <= 0 are reported by their asserts,
  // not by a division by zero.
  parameter KaplanHydro.Units.PerUnit X_pos = max(X, 1e-9) "Reactance used in the equations"
    annotation (Dialog(tab="Advanced"));
  parameter Real EV_pos(unit="1") = max(E*V, 1e-9) "Product of the voltages used in the start angle"
    annotation (Dialog(tab="Advanced"));

equation
  assert(P_base > 0, "InfiniteBus: power base P_base = " + String(P_base) + " W must be positive");
  assert(f_n > 0, "InfiniteBus: frequency f_n = " + String(f_n) + " Hz must be positive");
  assert(X > 0, "InfiniteBus: reactance X = " + String(X) + " pu must be positive");
  assert(E > 0 and V > 0, "InfiniteBus: voltages E = " + String(E) + " and V = " + String(V) + " pu must be positive");
  assert(D >= 0, "InfiniteBus: damping D = " + String(D) + " pu must not be negative");
  assert(abs(P_start*X/(E*V)) < 1, "InfiniteBus: start power P_start = " + String(P_start) + " pu exceeds the steady-state limit E*V/X = "
    + String(E*V/X) + " pu (E = " + String(E) + ", V = " + String(V) + ", X = " + String(X) + "): |P_start*X/(E*V)| = "
    + String(abs(P_start*X/(E*V))) + " must be below 1");

  f = port.f;
  der(delta) = 2*3.141592653589793*(f - f_n);
  delta_bus = if time < t_step then 0 else delta_step;
  // Classical model with the damping term K_D*dw (Kundur section 12.3).
  P_pu = E*V/X_pos*sin(delta - delta_bus) + D*(f - f_n)/f_n;
  P = P_base*P_pu;
  port.P = P;

  annotation (
    defaultComponentName="grid",
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Line(points={{-90,0},{-20,0}}, color={0,0,255}),
        Line(points={{-20,80},{-20,-80}}, color={0,0,255}, thickness=1),
        Line(points={{-20,60},{60,60}}, color={0,0,255}),
        Line(points={{-20,20},{60,20}}, color={0,0,255}),
        Line(points={{-20,-20},{60,-20}}, color={0,0,255}),
        Line(points={{-20,-60},{60,-60}}, color={0,0,255}),
        Text(extent={{-150,130},{150,90}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-84},{150,-114}}, textString="X=%X", textColor={0,0,0})}),
    Documentation(info="<html>
<p>A large grid (infinite bus: constant voltage V and frequency f_n) seen from a generator by the classical
model (Kundur, Power System Stability and Control, section 12.3): the machine is a constant internal voltage E
behind the total reactance X (transient reactance, transformer, line), and the power it delivers is</p>
<p>P = P_base&middot;[E&middot;V/X&middot;sin(&delta; &minus; &delta;<sub>bus</sub>) + D&middot;(f &minus; f_n)/f_n],</p>
<p>d&delta;/dt = 2&pi;&middot;(f &minus; f_n),</p>
<p>where f is the frequency at the port (the generator's, p&middot;&omega;/2&pi;), &delta; the electrical angle of the internal
voltage against the bus and &delta;<sub>bus</sub> a bus-angle step (0 before t_step, delta_step after), a network
disturbance. D is the damping of damper windings and network (Kundur section 12.3, K<sub>D</sub>&Delta;&omega;<sub>r</sub>).
The start angle is the steady one of the start power: &delta;<sub>0</sub> = asin(P_start&middot;X/(E&middot;V)); the start must lie below
the steady-state limit |P_start&middot;X/(E&middot;V)| &lt; 1 (asserted, naming the values).</p>
<h4>Small-signal behaviour</h4>
<p>Linearised about &delta;<sub>0</sub>, with the generator's swing equation 2H&middot;d&Delta;&omega;/dt = &Delta;P<sub>m</sub> &minus;
&Delta;P<sub>e</sub> (pu on P_base) and constant mechanical power:</p>
<p>2H/&omega;<sub>s</sub>&middot;d<sup>2</sup>&Delta;&delta;/dt<sup>2</sup> + D/&omega;<sub>s</sub>&middot;d&Delta;&delta;/dt + K<sub>s</sub>&middot;&Delta;&delta; = 0,
K<sub>s</sub> = E&middot;V/X&middot;cos &delta;<sub>0</sub>, &omega;<sub>s</sub> = 2&pi;f_n,</p>
<p>so the rotor swings at the natural frequency &omega;<sub>n</sub> = &radic;(&omega;<sub>s</sub>K<sub>s</sub>/(2H)) with the damping ratio
&zeta; = D/(2&radic;(2H&middot;K<sub>s</sub>&middot;&omega;<sub>s</sub>)) (Kundur section 12.3, here with the damping as power per pu speed).
For the defaults (E = 1.1, V = 1, X = 0.6, P_start = 0.8, D = 2) and H = 3 s: &delta;<sub>0</sub> = 25.9&deg;,
K<sub>s</sub> = 1.65 pu/rad, &omega;<sub>n</sub> = 9.3 rad/s (1.48 Hz, a local mode) and &zeta; = 0.018.</p>
<h4>Decisions</h4>
<ul>
<li>P_base must be the generator's rated power for E, V, X and D to be per unit of the machine.</li>
<li>The bus holds its frequency whatever it takes: a step in the bus angle, not in its frequency, is the
disturbance offered.</li>
<li>The angle &delta; keeps integrating the port frequency when a breaker between machine and bus is open (the
breaker reports the dead bus at the machine's frequency); what the bus then &quot;takes&quot; has no meaning, the
breaker does not pass it to the machine.</li>
</ul>
</html>"));
end InfiniteBus;
