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
<li><code>GateStepResponse</code>: open-loop plant at the 6 m operating point with a 0.1 rad
step of the gate angle (thesis Figs 4.3&ndash;4.4), for identifying the level dynamics.</li>
<li><code>DamLevelControl</code>: the dam level closed by the limited PI controller acting on
the wicket gate (thesis chapter 4, Figs 4.6&ndash;4.9).</li>
<li><code>IslandLoadStep</code>, <code>LoadRejectionGoverned</code>: the governed reference Kaplan unit on an island
(10 % load step) and on a grid whose breaker opens at near full load (overspeed and water hammer).</li>
</ul>
<p>The parameter studies of thesis section 3.3 (Figs 3.13&ndash;3.20) are parameter variants
of <code>OpenLoopPlant</code>; the Python tooling runs them through FMU start values.</p>
</html>"));
end Examples;
