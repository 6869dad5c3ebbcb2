within KaplanHydro.Components;
package Waterway "Water conduits and boundaries: source, reservoirs, penstocks, surge tank, valve, tailwater, spillway structures, intake, draft tube"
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
<p>Components for plants of several structures on one datum (run-of-river plants):</p>
<ul>
<li><code>Reservoir</code>: pond with the stored volume as its state and a stage&ndash;storage relation.</li>
<li><code>TailwaterRating</code>: river level from the total discharge (rating table or power law).</li>
<li><code>Weir</code>: overflow crest with Villemonte submergence.</li>
<li><code>RadialGate</code>: spillway gate, free and submerged orifice and weir regimes, hoist.</li>
<li><code>Intake</code>: trash rack and intake loss.</li>
<li><code>DraftTube</code>: exit loss, runner setting, plant Thoma number and cavitation margin.</li>
<li><code>OpenChannel</code>: river reach by the Saint-Venant equations in N finite volumes.</li>
<li><code>MuskingumCunge</code>: hydrological routing of a reach (discharge only).</li>
<li><code>PlantDischarge</code>: a whole plant as a prescribed discharge from pond to tailwater, with spill and power (cascade studies).</li>
</ul>
<h4>Levels as elevations</h4>
<p>The thesis classes (<code>Dam</code>, <code>Tailwater</code>, the penstocks) measure levels relative to their
own outlet: Dam's level is a depth above its outlet, Tailwater's a depth of the outlet below the surface. They
are kept so. The components listed above share one datum instead: every water level is an elevation
z [m above the datum, metres above sea level in the examples], every port of them has an elevation
(<code>z_port</code>, <code>z_a</code>, <code>z_b</code>, ...), and the pressure at a port below a free surface at
z<sub>surface</sub> is hydrostatic,</p>
<p>p = p<sub>atm</sub> + &rho;&middot;g&middot;(z<sub>surface</sub> &minus; z<sub>port</sub>).</p>
<p>A structure between two free surfaces reads the levels back from its port pressures,
z = z<sub>port</sub> + (p &minus; p<sub>atm</sub>)/(&rho;g). Connected ports must be given the same elevation on both
sides (the connector carries p and m_flow only, as in the thesis). Velocity heads in ponds and rivers are
neglected; the turbine's net head is that of IEC 60041 (see <code>DraftTube</code>).</p>
</html>"));
end Waterway;
