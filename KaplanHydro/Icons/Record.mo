within KaplanHydro.Icons;
partial record Record "Icon for a record of parameter data"

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,50},{100,-100}}, lineColor={0,0,127}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Rectangle(extent={{-100,100},{100,50}}, lineColor={0,0,127}, fillColor={0,128,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-100,0},{100,0}}, color={0,0,127}),
        Line(points={{-100,-50},{100,-50}}, color={0,0,127}),
        Line(points={{0,50},{0,-100}}, color={0,0,127}),
        Text(extent={{-150,150},{150,110}}, textString="%name", lineColor={0,0,255})}),
    Documentation(info="<html><p>Icon of a record of parameter data: a table with a header row.</p></html>"));
end Record;
