within KaplanHydro;
package Interfaces "Connectors and partial base classes"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>Connectors of the library (thesis section 3.2.1):</p>
<ul>
<li><code>FlowPort_a</code>, <code>FlowPort_b</code>: hydraulic ports with pressure
<code>p</code> [Pa] and the flow variable mass flow rate <code>m_flow</code> [kg/s],
positive into the component. The two are identical but for their icon, which shows the
intended direction of flow (filled: inlet, hollow: outlet).</li>
<li><code>Flange_a</code>, <code>Flange_b</code>: rotational flanges with absolute angle
<code>phi</code> [rad] and the flow variable cut torque <code>tau</code> [N.m]. They have
the variables, types and prefixes of <code>Modelica.Mechanics.Rotational.Interfaces.Flange_a/b</code>,
so rotational components of the Modelica Standard Library can be connected directly.</li>
<li><code>RealInput</code>, <code>RealOutput</code>: signal connectors with the definition of
<code>Modelica.Blocks.Interfaces.RealInput/RealOutput</code>.</li>
</ul>
<p>The partial class <code>PartialTwoPort</code> holds the mass balance of every
hydraulic component without storage, so no component repeats it.</p>
</html>"));
end Interfaces;
