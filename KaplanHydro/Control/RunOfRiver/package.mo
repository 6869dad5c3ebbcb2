within KaplanHydro.Control;
package RunOfRiver "Plant control of a run-of-river plant: pond level, unit dispatch, spill, outflow ramp"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>The controllers of a run-of-river plant, from the river's inflow to the units' and gates' set-points:</p>
<ul>
<li><code>PondLevelController</code>: PI on the pond level with feedforward of the inflow, a flood rule for the
set-point and a ramp limit on the plant's outflow; it generalises the thesis's dam-level loop (one unit, the gate
holding the level) to a whole plant.</li>
<li><code>Dispatcher</code>: number of units in service and their flow for the best total efficiency at the
current net head, with hysteresis and a minimum time between changes.</li>
<li><code>SpillAllocator</code>: splits the outflow into the residual flow, the units' share and the spill.</li>
<li><code>GateFlowController</code>: moves a spillway gate until it passes its share of the spill.</li>
<li><code>ReleaseFeedforward</code>: the upstream plant's release delayed by the reach's travel time L/c_k, for the
feedforward of a chain of plants.</li>
<li><code>HingePointSetpoint</code>: the flow-dependent set-point line of the hinge-point rule.</li>
</ul>
</html>"));
end RunOfRiver;
