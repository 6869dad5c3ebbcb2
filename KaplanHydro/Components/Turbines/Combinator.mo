within KaplanHydro.Components.Turbines;
block Combinator "Kaplan cam: blade opening command from gate opening and net head (2-D table)"
  parameter KaplanHydro.Data.CamTable cam "On-cam table (default: derived from the default hill chart)"
    annotation (Dialog(group="Cam"));

  KaplanHydro.Interfaces.RealInput gate "Gate opening [1]"
    annotation (Placement(transformation(extent={{-140,20},{-100,60}})));
  KaplanHydro.Interfaces.RealInput head(unit="m") "Net head [m]"
    annotation (Placement(transformation(extent={{-140,-60},{-100,-20}})));
  KaplanHydro.Interfaces.RealOutput blade "On-cam blade opening command [1]"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));

equation
  for i in 1:size(cam.gate, 1) - 1 loop
    assert(cam.gate[i + 1] > cam.gate[i], "Combinator: cam axis gate is not strictly increasing at node "
      + String(i + 1) + " (gate = " + String(cam.gate[i + 1]) + " after " + String(cam.gate[i]) + ")");
  end for;
  for i in 1:size(cam.head, 1) - 1 loop
    assert(cam.head[i + 1] > cam.head[i], "Combinator: cam axis head is not strictly increasing at node "
      + String(i + 1) + " (head = " + String(cam.head[i + 1]) + " m after " + String(cam.head[i]) + " m)");
  end for;
  blade = KaplanHydro.Functions.Interpolate2D(gate, head, cam.gate, cam.head, cam.blade);

  annotation (
    defaultComponentName="combinator",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-80,-70},{80,-70}}, color={192,192,192}),
        Line(points={{-80,-70},{-80,70}}, color={192,192,192}),
        Line(points={{-80,-60},{-40,-60},{0,-10},{40,30},{80,50}}, color={0,0,127}, smooth=Smooth.Bezier),
        Line(points={{-80,-60},{-30,-60},{10,0},{50,40},{80,60}}, color={0,0,127}, pattern=LinePattern.Dash,
          smooth=Smooth.Bezier),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>The combinator of a double-regulated Kaplan unit: the blade opening command
b = cam(y, H), bilinear in the table <code>cam</code> (a
<a href=\"modelica://KaplanHydro.Data.CamTable\">CamTable</a>, blade[i, j] at gate[i] and head[j]),
exact at its nodes and held at the edge values outside the table. Connect its output through a
blade <a href=\"modelica://KaplanHydro.Components.Turbines.Servomotor\">Servomotor</a> to the
turbine's blade input; while the blades lag behind the command, the unit runs off-cam.</p>
<p>The head input is the net head (e.g. the turbine's <code>H_net</code>); units with a measured
gross head use that instead, derive the table for it then.</p>
</html>"));
end Combinator;
