within KaplanHydro.Examples;
model OpenLoopPlantIO "Open-loop plant with gate angle, blade angle and inflow as top-level inputs (for FMU export)"
  extends KaplanHydro.Examples.OpenLoopPlant(
    source(use_Q_in=true),
    gate(use_delta_in=true),
    turbine(use_theta_in=true));

  KaplanHydro.Interfaces.RealInput delta(unit="rad", displayUnit="deg", start=0.4363323129985824)
    "Wicket gate angle [rad]"
    annotation (Placement(transformation(extent={{-10,-10},{10,10}}, rotation=270, origin={0,80})));
  KaplanHydro.Interfaces.RealInput theta(unit="rad", displayUnit="deg", start=0.7853981633974483)
    "Runner blade angle [rad]"
    annotation (Placement(transformation(extent={{-10,-10},{10,10}}, rotation=270, origin={30,80})));
  KaplanHydro.Interfaces.RealInput Q_in(unit="m3/s", start=200) "River inflow [m3/s]"
    annotation (Placement(transformation(extent={{-140,0},{-100,40}})));

equation
  connect(delta, gate.delta_in)
    annotation (Line(points={{0,80},{0,26}}, color={0,0,127}));
  connect(theta, turbine.theta_in)
    annotation (Line(points={{30,80},{30,26}}, color={0,0,127}));
  connect(Q_in, source.Q_in)
    annotation (Line(points={{-120,20},{-102,20}}, color={0,0,127}));

  annotation (
    experiment(StopTime=200000, Interval=100, Tolerance=1e-06),
    Documentation(info="<html>
<p><a href=\"modelica://KaplanHydro.Examples.OpenLoopPlant\">OpenLoopPlant</a> with its three
set-points as top-level inputs, so that an FMU of it has the inputs
<code>delta</code> (wicket gate angle [rad]), <code>theta</code> (blade angle [rad]) and
<code>Q_in</code> (river inflow [m<sup>3</sup>/s]) that another tool or a Python script
drives. The start values of the inputs are the set-points of the open-loop
example; a tool that simulates this model without driving the inputs uses them.</p>
<p>The runner blades follow <code>theta</code> through the turbine's blade servomotor
(time constant <code>turbine.T_servo</code>) and start at <code>turbine.theta_fixed</code>: set that
parameter to the first value of the blade-angle signal for a start at rest.</p>
</html>"));
end OpenLoopPlantIO;
