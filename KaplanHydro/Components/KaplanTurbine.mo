within KaplanHydro.Components;
model KaplanTurbine = KaplanHydro.Components.Turbines.KaplanTurbine
  "Obsolete alias of KaplanHydro.Components.Turbines.KaplanTurbine, kept so that models written against the old path still load"
  annotation (
    obsolete="Moved to KaplanHydro.Components.Turbines.KaplanTurbine; use that class",
    Documentation(info="<html>
<p>Obsolete: this class moved to <a href=\"modelica://KaplanHydro.Components.Turbines.KaplanTurbine\">KaplanHydro.Components.Turbines.KaplanTurbine</a> when
<code>KaplanHydro.Components</code> was grouped into the subpackages Waterway, Turbines and
Mechanics. The alias has the same parameters, connectors and icon (a short class definition
inherits them) so that existing models keep loading; new models use the new path.</p>
</html>"));
