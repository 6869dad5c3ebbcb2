within KaplanHydro.Components;
package Waterway "Water conduits and boundaries: source, reservoir, rigid and elastic penstocks, surge tank, valve, tailwater"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>Everything the water flows through before and after the turbine:</p>
<ul>
<li><code>WaterSource</code>: river inflow into the dam.</li>
<li><code>Dam</code>: open reservoir, thesis eqs 3.1&ndash;3.3.</li>
<li><code>Penstock</code>: rigid water column with friction, eqs 3.4&ndash;3.9.</li>
<li><code>ElasticPenstock</code>: compressible water column in an elastic pipe (water hammer),
N finite volumes.</li>
<li><code>SurgeTank</code>: vertical shaft on a junction (mass oscillation).</li>
<li><code>Valve</code>: orifice with closure laws (linear, cosine, two-stage, input).</li>
<li><code>Tailwater</code>: outlet at atmospheric pressure.</li>
</ul>
</html>"));
end Waterway;
