within KaplanHydro.Types;
type ValveClosure = enumeration(
    Linear "Opening moves linearly from tau_start to tau_end in T_c",
    Cosine "Opening follows half a cosine from tau_start to tau_end in T_c (smooth start and end)",
    TwoStage "Fast stage to tau_break in T_break, then slow stage to tau_end at T_c",
    Input "Opening from the input opening_in")
  "Closure law of a valve"
  annotation (Documentation(info="<html>
<p>Choice of the opening law &tau;(t) of
<a href=\"modelica://KaplanHydro.Components.Waterway.Valve\">Valve</a>.</p>
</html>"));
