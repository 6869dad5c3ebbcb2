within KaplanHydro;
package Components "Plant components grouped by job: Waterway, Turbines, Mechanics, Electrical"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>The components of the thesis's object-oriented plant model (section 3.1 and
3.2.2), the boundary conditions needed to close a plant, and the elastic waterway:</p>
<ul>
<li><a href=\"modelica://KaplanHydro.Components.Waterway\">Waterway</a>: WaterSource, Dam,
Penstock, ElasticPenstock, SurgeTank, Valve, Tailwater.</li>
<li><a href=\"modelica://KaplanHydro.Components.Turbines\">Turbines</a>: WicketGate, KaplanTurbine.</li>
<li><a href=\"modelica://KaplanHydro.Components.Mechanics\">Mechanics</a>: TurbineInertia, GeneratorLoad,
GridGenerator, ShaftPower.</li>
<li><a href=\"modelica://KaplanHydro.Components.Electrical\">Electrical</a>: SynchronousGenerator, IslandLoad,
InfiniteBus, Breaker.</li>
</ul>
<p>Default parameters are those of thesis tables 3.1&ndash;3.2 and section 3.2.3.</p>
<h4>Moved classes</h4>
<p>The classes that lived directly in this package (Components.Dam, .Penstock, .WaterSource,
.Tailwater, .WicketGate, .KaplanTurbine, .TurbineInertia, .GeneratorLoad) keep an obsolete alias
at their old path, so models written against it still load; tools mark their use as obsolete.</p>
</html>"));
end Components;
