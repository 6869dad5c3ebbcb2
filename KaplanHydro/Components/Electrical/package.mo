within KaplanHydro.Components;
package Electrical "Generator, island load, infinite bus and breaker on the frequency-and-power electrical port"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>The electrical side of a unit as electromechanical (frequency) studies of speed governors see it:
the rotor's swing equation, the load or the grid it feeds, and the breaker between them. The
components are joined by the <a href=\"modelica://KaplanHydro.Interfaces.ElectricalPort\">ElectricalPort</a>,
which carries the bus frequency <code>f</code> [Hz] and the active power <code>P</code> [W]; voltages and
reactive power are not modelled (constant voltage behind the transient reactance, Kundur, Power System
Stability and Control, section 12.3).</p>
<ul>
<li><a href=\"modelica://KaplanHydro.Components.Electrical.SynchronousGenerator\">SynchronousGenerator</a>:
rotor inertia with the electrical torque of its port (swing equation, Kundur section 3.9).</li>
<li><a href=\"modelica://KaplanHydro.Components.Electrical.IslandLoad\">IslandLoad</a>: power set-point with a step
and a frequency-dependent part (Kundur section 11.1).</li>
<li><a href=\"modelica://KaplanHydro.Components.Electrical.InfiniteBus\">InfiniteBus</a>: classical machine on an
infinite bus, P = E&middot;V/X&middot;sin &delta; plus damping (Kundur section 12.3).</li>
<li><a href=\"modelica://KaplanHydro.Components.Electrical.Breaker\">Breaker</a>: opens at a time or on an input
(load rejection).</li>
</ul>
<h4>Base values</h4>
<ul>
<li>Power base: the generator's rated power <code>P_r</code> (30 MW for the
<a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">reference unit</a>); loads and grids have their own
<code>P_base</code>, which must be set equal to it for their per-unit parameters (D, E, V, X) to refer to the
machine.</li>
<li>Frequency base: the rated (nominal) frequency <code>f_r</code> = <code>f_n</code> = 50 Hz; the speed base is the
synchronous mechanical speed w_r = 2&pi;f_r/p of a machine with p pole pairs (14.28 rad/s = 136.4 rpm at
p = 22).</li>
<li>Per-unit speed deviation dw = (w &minus; w_r)/w_r = (f &minus; f_r)/f_r.</li>
</ul>
<h4>Sign conventions</h4>
<ul>
<li>The port's power <code>P</code> is positive <b>into</b> the component: a generator delivering power has
port.P &lt; 0 and reports the delivered power as P_el = &minus;port.P &gt; 0; a load or a grid taking power has
port.P &gt; 0.</li>
<li>The frequency is the potential of the port: connected ports share it. The generator imposes it (from its
speed); loads, grids and breakers read it.</li>
<li>Flanges follow the Modelica Standard Library: <code>tau</code> is the cut torque into the component, so the
turbine's driving torque enters the generator's <code>flange_a</code> as flange_a.tau &gt; 0.</li>
</ul>
</html>"));
end Electrical;
