within;
package KaplanHydro "Object-oriented models of Kaplan-turbine hydropower plants"
  extends KaplanHydro.Icons.Package;

  annotation (
    version="0.1.0",
    versionDate="2026-12-13",
    Documentation(info="<html>
<p><b>KaplanHydro</b> is a Modelica library for dynamic simulation and
control design of run-of-river and dam hydropower plants equipped with Kaplan
turbines (adjustable wicket gate and adjustable runner blades).</p>
<p>The component equations follow the object-oriented plant model of
J. Quilisch, <i>Object oriented modelling of Kaplan turbines</i>, master
thesis, KTH Stockholm, 2008, chapter 3 (equations 3.1&ndash;3.27) and its
parameter set (tables 3.1&ndash;3.2 and section 3.2.3). Where the thesis is
ambiguous or inconsistent the class documentation states the decision that was
taken and why.</p>
<h4>Structure</h4>
<ul>
<li><a href=\"modelica://KaplanHydro.Units\">Units</a>: SI types used for every quantity.</li>
<li><a href=\"modelica://KaplanHydro.Interfaces\">Interfaces</a>: hydraulic flow ports,
rotational flanges (plug-compatible with the Modelica Standard Library) and signal connectors.</li>
<li><a href=\"modelica://KaplanHydro.Environment\">Environment</a>: the <code>inner</code>
record-like model holding g, &rho; and p<sub>atm</sub>.</li>
<li><a href=\"modelica://KaplanHydro.Components\">Components</a>: dam, penstock, wicket gate,
Kaplan turbine, turbine inertia, generator load, water source and tailwater.</li>
<li><a href=\"modelica://KaplanHydro.Control\">Control</a>: controllers for the plant.</li>
<li><a href=\"modelica://KaplanHydro.Examples\">Examples</a>: the thesis's test benches.</li>
</ul>
<h4>Conventions</h4>
<p>Mass flow rates at ports are positive into the component. Volume flow
rates <code>Q</code> of two-port components are positive from <code>port_a</code> to
<code>port_b</code>. Torques at flanges follow the Modelica Standard Library
convention (cut torque, positive into the component).</p>
</html>"));
end KaplanHydro;
