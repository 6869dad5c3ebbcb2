within KaplanHydro.Examples;
model ThreePlantCascadeYear
  "ThreePlantCascade with the river inflow as a top-level input, for yearly inflow scenarios (scripts/cascade_year_study.py)"
  extends KaplanHydro.Examples.ThreePlantCascade(use_Q_in=true);

  annotation (
    experiment(StopTime=864000, Interval=3600, Tolerance=1e-06),
    Documentation(info="<html>
<p><a href=\"modelica://KaplanHydro.Examples.ThreePlantCascade\">ThreePlantCascade</a> with the river inflow into
pond 1 taken from the top-level input <code>Q_in</code> [m<sup>3</sup>/s], so that an FMU of it can be driven by
an inflow time series: <code>scripts/cascade_year_study.py</code> runs it over a year of daily inflow per scenario
(the seeded seasonal hydrographs of the inflow tooling) and reports the energy and the spill of each plant per
scenario, the integrals of <code>plant<i>i</i>.P</code> and <code>plant<i>i</i>.Q_spill</code> (the model's own
<code>E[i]</code> and <code>V_spill[i]</code> are the same integrals, taken by the solver).</p>
<p>The input's start value, 300 m<sup>3</sup>/s, is Q_mean: undriven, the chain stays at rest, which is
ThreePlantCascade at its defaults (its native twin in the FMU checks). The experiment is ten days.</p>
</html>"));
end ThreePlantCascadeYear;
