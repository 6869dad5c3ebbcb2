within KaplanHydro.UsersGuide;
class ReleaseNotes "Release notes"
  extends KaplanHydro.Icons.Information;

  annotation (preferredView="info", Documentation(info="<html>
<h4>Version 0.2.0 (2026-12-18)</h4>
<p><b>Conversion from 0.1.0.</b> The classes that lived directly in <code>KaplanHydro.Components</code> moved
into subpackages. Tools that read the <code>conversion</code> annotation update models declaring
<code>uses(KaplanHydro(version=\"0.1.0\"))</code> with the script
<a href=\"modelica://KaplanHydro/Resources/Scripts/Conversion/ConvertKaplanHydro_from_0.1.0_to_0.2.0.mos\">ConvertKaplanHydro_from_0.1.0_to_0.2.0.mos</a>;
without conversion they still load through obsolete aliases at the old paths (tools flag the use).</p>
<table border=\"1\" cellspacing=\"0\" cellpadding=\"3\">
<tr><th>0.1.0</th><th>0.2.0</th></tr>
<tr><td>Components.WaterSource</td><td><a href=\"modelica://KaplanHydro.Components.Waterway.WaterSource\">Components.Waterway.WaterSource</a></td></tr>
<tr><td>Components.Dam</td><td><a href=\"modelica://KaplanHydro.Components.Waterway.Dam\">Components.Waterway.Dam</a></td></tr>
<tr><td>Components.Penstock</td><td><a href=\"modelica://KaplanHydro.Components.Waterway.Penstock\">Components.Waterway.Penstock</a></td></tr>
<tr><td>Components.Tailwater</td><td><a href=\"modelica://KaplanHydro.Components.Waterway.Tailwater\">Components.Waterway.Tailwater</a></td></tr>
<tr><td>Components.WicketGate</td><td><a href=\"modelica://KaplanHydro.Components.Turbines.WicketGate\">Components.Turbines.WicketGate</a></td></tr>
<tr><td>Components.KaplanTurbine</td><td><a href=\"modelica://KaplanHydro.Components.Turbines.KaplanTurbine\">Components.Turbines.KaplanTurbine</a></td></tr>
<tr><td>Components.TurbineInertia</td><td><a href=\"modelica://KaplanHydro.Components.Mechanics.TurbineInertia\">Components.Mechanics.TurbineInertia</a></td></tr>
<tr><td>Components.GeneratorLoad</td><td><a href=\"modelica://KaplanHydro.Components.Mechanics.GeneratorLoad\">Components.Mechanics.GeneratorLoad</a></td></tr>
</table>
<p><b>New classes.</b></p>
<ul>
<li>Elastic waterway: <a href=\"modelica://KaplanHydro.Components.Waterway.ElasticPenstock\">ElasticPenstock</a>,
<a href=\"modelica://KaplanHydro.Components.Waterway.SurgeTank\">SurgeTank</a>,
<a href=\"modelica://KaplanHydro.Components.Waterway.Valve\">Valve</a>; types
<a href=\"modelica://KaplanHydro.Types.PipeFriction\">PipeFriction</a> and
<a href=\"modelica://KaplanHydro.Types.ValveClosure\">ValveClosure</a>.</li>
<li>Double-regulated unit: <a href=\"modelica://KaplanHydro.Components.Turbines.HillChartKaplanTurbine\">HillChartKaplanTurbine</a>,
<a href=\"modelica://KaplanHydro.Components.Turbines.Combinator\">Combinator</a>,
<a href=\"modelica://KaplanHydro.Components.Turbines.Servomotor\">Servomotor</a>,
<a href=\"modelica://KaplanHydro.Components.Turbines.IEEEHydroTurbine\">IEEEHydroTurbine</a>,
<a href=\"modelica://KaplanHydro.Components.Mechanics.GridGenerator\">GridGenerator</a>;
the <a href=\"modelica://KaplanHydro.Data\">Data</a> records (ReferenceKaplanUnit, HillChart, CamTable) and the
<a href=\"modelica://KaplanHydro.Functions\">Functions</a> for 1-D to 3-D table interpolation.</li>
<li>Electrical side: <a href=\"modelica://KaplanHydro.Interfaces.ElectricalPort\">Interfaces.ElectricalPort</a>,
<a href=\"modelica://KaplanHydro.Components.Electrical.SynchronousGenerator\">SynchronousGenerator</a>,
<a href=\"modelica://KaplanHydro.Components.Electrical.IslandLoad\">IslandLoad</a>,
<a href=\"modelica://KaplanHydro.Components.Electrical.InfiniteBus\">InfiniteBus</a>,
<a href=\"modelica://KaplanHydro.Components.Electrical.Breaker\">Breaker</a>,
<a href=\"modelica://KaplanHydro.Components.Mechanics.ShaftPower\">Mechanics.ShaftPower</a>; unit types Frequency and PerUnit.</li>
<li>Speed governors: <a href=\"modelica://KaplanHydro.Control.Governors.DroopPIDGovernor\">DroopPIDGovernor</a>
(with an optional two-stage closing law), <a href=\"modelica://KaplanHydro.Control.Governors.HYGOV\">HYGOV</a>,
<a href=\"modelica://KaplanHydro.Control.Governors.KaplanGovernor\">KaplanGovernor</a>.</li>
<li>Examples: DamLevelControlIO, WaterHammer, SurgeTankOscillation, GateStepElastic, KaplanEfficiencyCurve,
DoubleRegulationStep, IEEETurbineGateStep, IslandLoadStep, LoadRejectionGoverned, GridConnectedHYGOV.</li>
<li>Run-of-river plants, with every level an elevation above one datum: <a href=\"modelica://KaplanHydro.Components.Waterway.Reservoir\">Reservoir</a>, <a href=\"modelica://KaplanHydro.Components.Waterway.TailwaterRating\">TailwaterRating</a>, <a href=\"modelica://KaplanHydro.Components.Waterway.Weir\">Weir</a>, <a href=\"modelica://KaplanHydro.Components.Waterway.RadialGate\">RadialGate</a>, <a href=\"modelica://KaplanHydro.Components.Waterway.Intake\">Intake</a>, <a href=\"modelica://KaplanHydro.Components.Waterway.DraftTube\">DraftTube</a>; the plant Thoma number against <a href=\"modelica://KaplanHydro.Data.CriticalSigma\">CriticalSigma</a>; <a href=\"modelica://KaplanHydro.Components.Powerhouse\">Powerhouse</a> (KaplanUnit, Powerhouse of n_units) and the plant control <a href=\"modelica://KaplanHydro.Control.RunOfRiver\">RunOfRiver</a> (pond-level controller, dispatcher, spill allocation).</li>
<li>River reaches: <a href=\"modelica://KaplanHydro.Components.Waterway.OpenChannel\">OpenChannel</a> (Saint-Venant) and <a href=\"modelica://KaplanHydro.Components.Waterway.MuskingumCunge\">MuskingumCunge</a>; example <a href=\"modelica://KaplanHydro.Examples.FloodWaveReach\">FloodWaveReach</a>.</li>
<li>Frequency containment reserves: <a href=\"modelica://KaplanHydro.Control.Governors.FrequencyDeadband\">FrequencyDeadband</a>, <a href=\"modelica://KaplanHydro.Control.Governors.Backlash\">Backlash</a>, <a href=\"modelica://KaplanHydro.Control.Governors.FrequencyMeasurement\">FrequencyMeasurement</a>, <a href=\"modelica://KaplanHydro.Control.Governors.PowerMeasurement\">PowerMeasurement</a>, <a href=\"modelica://KaplanHydro.Control.Governors.FCRTestSignal\">FCRTestSignal</a>, <a href=\"modelica://KaplanHydro.Control.Governors.FCRSettings\">FCRSettings</a>, <a href=\"modelica://KaplanHydro.Control.Governors.FCRN\">FCRN</a>, <a href=\"modelica://KaplanHydro.Control.Governors.FCRD\">FCRD</a>, a power-feedback droop option of DroopPIDGovernor, and the test benches <a href=\"modelica://KaplanHydro.Examples.FCR\">FCR</a>.</li>
<li>Cascades of run-of-river plants: <a href=\"modelica://KaplanHydro.Control.RunOfRiver.ReleaseFeedforward\">ReleaseFeedforward</a> (the upstream release delayed by the reach's travel time), <a href=\"modelica://KaplanHydro.Control.RunOfRiver.HingePointSetpoint\">HingePointSetpoint</a>, <a href=\"modelica://KaplanHydro.Components.Waterway.PlantDischarge\">PlantDischarge</a>; examples <a href=\"modelica://KaplanHydro.Examples.CascadeOfTwoPlants\">CascadeOfTwoPlants</a>, <a href=\"modelica://KaplanHydro.Examples.ThreePlantCascade\">ThreePlantCascade</a> and <a href=\"modelica://KaplanHydro.Examples.ThreePlantCascadeYear\">ThreePlantCascadeYear</a>.</li>
<li>The dispatcher's unit commands from <a href=\"modelica://KaplanHydro.Control.RunOfRiver.UnitCommands\">UnitCommands</a>; example <a href=\"modelica://KaplanHydro.Examples.TailwaterEffect\">TailwaterEffect</a> (one unit on a fixed tailwater and on a rating curve).</li>
<li>This Users Guide; the licence (BSD 3-Clause).</li>
</ul>
<p><b>Changes to existing classes.</b></p>
<ul>
<li>The runner factor k = &frac12; r sin 2&theta; A (thesis eqs 3.22, 3.24) is a volume:
<code>KaplanTurbine.k_runner</code> and <code>PartialOperatingPoint.k_op</code> are now
<code>Units.Volume</code> (were declared as an area; omc reported the unit inconsistencies).</li>
<li>Icons, diagram placements and dialog groups on every component for OMEdit; DamLevelControl's set-point and
OpenLoopPlantIO's inputs no longer drawn over other components.</li>
<li>Start values chosen so that omc needs no default guesses (e.g. GateStepElastic's elastic plant fixes its
start speed).</li>
</ul>
<h4>Version 0.1.0 (2026-12-13)</h4>
<p>First version: the thesis components (WaterSource, Dam, Penstock, WicketGate, KaplanTurbine, TurbineInertia,
GeneratorLoad, Tailwater, directly in <code>KaplanHydro.Components</code>), the Environment, units, connectors,
LimitedPI and signal sources, and the examples OpenLoopPlant, OpenLoopPlantIO, GateStepResponse and
DamLevelControl.</p>
</html>"));
end ReleaseNotes;
