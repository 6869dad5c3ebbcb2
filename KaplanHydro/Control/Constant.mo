within KaplanHydro.Control;
block Constant "Constant signal source"
  parameter Real k = 1 "Output value" annotation (Dialog(group="Signal"));
  KaplanHydro.Interfaces.RealOutput y "Constant output k"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));
equation
  y = k;
  annotation (
    defaultComponentName="const",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-80,68},{-80,-80}}, color={192,192,192}),
        Line(points={{-90,-70},{82,-70}}, color={192,192,192}),
        Line(points={{-80,0},{80,0}}, color={0,0,127}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-110},{150,-150}}, textString="k=%k", textColor={0,0,0})}),
    Documentation(info="<html><p>Outputs the constant <code>k</code>, e.g. the dam-level
setpoint of the thesis's controller (6 m, section 4.2.3).</p></html>"));
end Constant;
