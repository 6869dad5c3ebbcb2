within KaplanHydro;
package Data "Data records of a Kaplan unit: the reference unit, its hill chart and its cam"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>Parameter records for the characteristic-based Kaplan unit:</p>
<ul>
<li><a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">ReferenceKaplanUnit</a>: rated data of a
medium-head 30 MW unit (head, flow, speed, runner diameter, inertia, water passage).</li>
<li><a href=\"modelica://KaplanHydro.Data.HillChart\">HillChart</a>: unit discharge, efficiency and unit
torque over unit speed, gate opening and blade opening.</li>
<li><a href=\"modelica://KaplanHydro.Data.CamTable\">CamTable</a>: on-cam blade opening over gate opening
and head.</li>
</ul>
<p>HillChart and CamTable are written by <code>python scripts/kaplan_tables.py</code> from the
construction in <code>kaplantools/turbine/</code>.</p>
</html>"));
end Data;
