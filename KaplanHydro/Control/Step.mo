within KaplanHydro.Control;
block Step "Step signal source"
  parameter Real height = 1 "Height of the step" annotation (Dialog(group="Signal"));
  parameter Real offset = 0 "Output before the step" annotation (Dialog(group="Signal"));
  parameter KaplanHydro.Units.Time startTime = 0 "Time of the step" annotation (Dialog(group="Signal"));
  KaplanHydro.Interfaces.RealOutput y "offset before startTime, offset + height from startTime on"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));
equation
  y = offset + (if time < startTime then 0 else height);
  annotation (
    defaultComponentName="step",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-80,68},{-80,-80}}, color={192,192,192}),
        Line(points={{-90,-70},{82,-70}}, color={192,192,192}),
        Line(points={{-80,-70},{0,-70},{0,50},{80,50}}, color={0,0,127}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-110},{150,-150}}, textString="startTime=%startTime", textColor={0,0,0})}),
    Documentation(info="<html>
<p>y = offset for time &lt; startTime and y = offset + height afterwards, e.g. the
wicket-gate step 1.247 &rarr; 1.347 rad of thesis figs. 4.3&ndash;4.4.</p>
<p>The jump is written as a plain <code>if</code> expression on time, which Modelica tools
(and the FMUs built by the library's tooling) turn into a time event, so the integration
stops exactly at startTime. Where a continuous signal is needed use
<a href=\"modelica://KaplanHydro.Control.Ramp\">Ramp</a> with a short duration.</p>
</html>"));
end Step;
