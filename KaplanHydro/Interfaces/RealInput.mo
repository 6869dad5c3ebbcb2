within KaplanHydro.Interfaces;
connector RealInput = input Real "'input Real' as connector"
  annotation (
    defaultComponentName="u",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={Polygon(points={{-100,100},{100,0},{-100,-100},{-100,100}}, lineColor={0,0,127},
        fillColor={0,0,127}, fillPattern=FillPattern.Solid)}),
    Documentation(info="<html><p>Signal input with the definition of
<code>Modelica.Blocks.Interfaces.RealInput</code>.</p></html>"));
