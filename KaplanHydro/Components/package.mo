within KaplanHydro;
package Components "Plant components: dam, penstock, wicket gate, Kaplan turbine, rotor inertia, generator load, boundaries"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>The components of the thesis's object-oriented plant model (section 3.1 and
3.2.2), plus the boundary conditions needed to close a plant:</p>
<ul>
<li><code>WaterSource</code>: river inflow Q<sub>in</sub> into the dam.</li>
<li><code>Dam</code>: open reservoir, eqs 3.1&ndash;3.3.</li>
<li><code>Penstock</code>: rigid water column with friction, eqs 3.4&ndash;3.9.</li>
<li><code>WicketGate</code>: guide-vane loss, eq 3.13.</li>
<li><code>KaplanTurbine</code>: runner, eqs 3.14&ndash;3.24.</li>
<li><code>TurbineInertia</code>: turbine and generator rotor, eqs 3.25&ndash;3.26.</li>
<li><code>GeneratorLoad</code>: load torque, eq 3.27 or constant power.</li>
<li><code>Tailwater</code>: outlet at atmospheric pressure.</li>
</ul>
<p>Default parameters are those of thesis tables 3.1&ndash;3.2 and section 3.2.3.</p>
</html>"));
end Components;
