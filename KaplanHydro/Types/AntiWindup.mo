within KaplanHydro.Types;
type AntiWindup = enumeration(
    None "No anti-windup: the integrator keeps integrating while the output is saturated",
    BackCalculation "Back-calculation: the integrator is driven back by the saturation excess",
    ConditionalIntegration "Conditional integration: the integrator stops while saturation and error push the same way")
  "Anti-windup scheme of a limited PI controller"
  annotation (Documentation(info="<html>
<p>Choice of the anti-windup scheme of
<a href=\"modelica://KaplanHydro.Control.LimitedPI\">Control.LimitedPI</a>.</p>
</html>"));
