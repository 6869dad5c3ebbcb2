within KaplanHydro.Examples;
model DamLevelControlIO "Dam-level control loop with the river inflow as top-level input (for FMU export and inflow scenarios)"
  extends KaplanHydro.Examples.DamLevelControl(source(use_Q_in=true));

  KaplanHydro.Interfaces.RealInput Q_in(unit="m3/s", start=110.665683) "River inflow [m3/s]"
    annotation (Placement(transformation(extent={{-140,0},{-100,40}})));

equation
  connect(Q_in, source.Q_in)
    annotation (Line(points={{-120,20},{-102,20}}, color={0,0,127}));

  annotation (
    experiment(StopTime=400000, Interval=100, Tolerance=1e-06),
    Documentation(info="<html>
<p><a href=\"modelica://KaplanHydro.Examples.DamLevelControl\">DamLevelControl</a> with the river
inflow taken from the top-level input <code>Q_in</code> [m<sup>3</sup>/s] instead of the constant
operating-point inflow Q_op, so that an FMU of it can be driven by an inflow time series
(a year of daily inflow in <code>scripts/inflow_study.py</code>). Everything else, the
controller, its limits and the start at h_start = 5.5 m, is that of DamLevelControl.</p>
<p>The start value of the input, 110.665683 m<sup>3</sup>/s, is Q_op to nine digits: a tool
that simulates this model without driving the input gets (nearly) the behaviour of
DamLevelControl. Drive it with Q_op exactly (the parameter <code>Q_op</code>) for the same run.</p>
<p>The gate is a weak actuator of the level (see DamLevelControl: at Q_op it can hold steady
levels between 5.81 m and 6.07 m only), so under a varying inflow the controller saturates and
the level follows the inflow: the steady level grows about with the square of the flow.</p>
</html>"));
end DamLevelControlIO;
