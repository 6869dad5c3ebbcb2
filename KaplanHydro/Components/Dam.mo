within KaplanHydro.Components;
model Dam = KaplanHydro.Components.Waterway.Dam
  "Obsolete alias of KaplanHydro.Components.Waterway.Dam, kept so that models written against the old path still load"
  annotation (
    obsolete="Moved to KaplanHydro.Components.Waterway.Dam; use that class",
    Documentation(info="<html>
<p>Obsolete: this class moved to <a href=\"modelica://KaplanHydro.Components.Waterway.Dam\">KaplanHydro.Components.Waterway.Dam</a> when
<code>KaplanHydro.Components</code> was grouped into the subpackages Waterway, Turbines and
Mechanics. The alias has the same parameters, connectors and icon (a short class definition
inherits them) so that existing models keep loading; new models use the new path.</p>
</html>"));
