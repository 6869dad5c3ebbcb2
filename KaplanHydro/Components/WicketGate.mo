within KaplanHydro.Components;
model WicketGate = KaplanHydro.Components.Turbines.WicketGate
  "Obsolete alias of KaplanHydro.Components.Turbines.WicketGate, kept so that models written against the old path still load"
  annotation (
    obsolete="Moved to KaplanHydro.Components.Turbines.WicketGate; use that class",
    Documentation(info="<html>
<p>Obsolete: this class moved to <a href=\"modelica://KaplanHydro.Components.Turbines.WicketGate\">KaplanHydro.Components.Turbines.WicketGate</a> when
<code>KaplanHydro.Components</code> was grouped into the subpackages Waterway, Turbines and
Mechanics. The alias has the same parameters, connectors and icon (a short class definition
inherits them) so that existing models keep loading; new models use the new path.</p>
</html>"));
