within KaplanHydro.Control;
block Ramp "Ramp signal source (a step with finite rise time)"
  parameter Real height = 1 "Total change of the output" annotation (Dialog(group="Signal"));
  parameter KaplanHydro.Units.Time duration = 1 "Rise time of the ramp" annotation (Dialog(group="Signal"));
  parameter Real offset = 0 "Output before the ramp" annotation (Dialog(group="Signal"));
  parameter KaplanHydro.Units.Time startTime = 0 "Start time of the ramp" annotation (Dialog(group="Signal"));
  KaplanHydro.Interfaces.RealOutput y "Ramp output"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));
equation
  // Clipping the normalised time keeps y continuous without any event.
  y = offset + height*min(max((time - startTime)/duration, 0), 1);
  assert(duration > 0, "Ramp: duration = " + String(duration) + " s must be positive");
  annotation (
    defaultComponentName="ramp",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-80,68},{-80,-80}}, color={192,192,192}),
        Line(points={{-90,-70},{82,-70}}, color={192,192,192}),
        Line(points={{-80,-70},{-20,-70},{40,50},{80,50}}, color={0,0,127}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-110},{150,-150}}, textString="duration=%duration", textColor={0,0,0})}),
    Documentation(info="<html>
<p>y = offset before startTime, rising linearly by <code>height</code> over
<code>duration</code> and constant afterwards. Unlike
<a href=\"modelica://KaplanHydro.Control.Step\">Step</a> the output is continuous, which
suits simulation back ends without event handling.</p>
</html>"));
end Ramp;
