within KaplanHydro;
package Examples "Test benches of the thesis: open-loop plant, parameter studies, dam-level control"
  extends KaplanHydro.Icons.ExamplesPackage;

  annotation (Documentation(info="<html>
<p>Runnable plant models. Each carries an <code>experiment</code> annotation with the
stop time and tolerance it was checked with.</p>
<ul>
<li><code>OpenLoopPlant</code>: the thesis's object-oriented plant (Fig. 3.10), open loop,
as simulated for Fig. 3.12.</li>
<li><code>OpenLoopPlantIO</code>: the same plant with the gate angle, blade angle and
inflow as top-level inputs, for FMU export and external drivers.</li>
</ul>
</html>"));
end Examples;
