within KaplanHydro;
package Control "Controllers and signal sources for the plant"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>Signal blocks for closing loops around the plant components:</p>
<ul>
<li><a href=\"modelica://KaplanHydro.Control.LimitedPI\">LimitedPI</a>: the PI controller
F = K(1 + 1/(s&middot;Ti)) of thesis eq. 4.2 with output limits and a selectable
anti-windup scheme (<a href=\"modelica://KaplanHydro.Types.AntiWindup\">Types.AntiWindup</a>).</li>
<li><a href=\"modelica://KaplanHydro.Control.Constant\">Constant</a>,
<a href=\"modelica://KaplanHydro.Control.Step\">Step</a> and
<a href=\"modelica://KaplanHydro.Control.Ramp\">Ramp</a>: setpoint and test-signal sources.</li>
<li><a href=\"modelica://KaplanHydro.Control.Governors\">Governors</a>: speed governors of hydro units in per unit.</li>
</ul>
<p>All blocks are written without <code>when</code> clauses, <code>reinit</code> or
initial equations, with plain <code>if</code>/<code>min</code>/<code>max</code> expressions only, so
that simple simulation back ends run them too. The saturation and the anti-windup of
<code>LimitedPI</code> are formulated so that its output is continuous in time; the test signal
<code>Step</code> jumps by design.</p>
</html>"));
end Control;
