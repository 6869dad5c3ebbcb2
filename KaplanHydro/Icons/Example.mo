within KaplanHydro.Icons;
partial model Example "Icon for a runnable example"

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Ellipse(extent={{-100,100},{100,-100}}, lineColor={0,0,127}, fillColor={235,245,255},
          fillPattern=FillPattern.Solid),
        Polygon(points={{-36,60},{64,0},{-36,-60},{-36,60}}, lineColor={0,0,127},
          fillColor={0,128,255}, fillPattern=FillPattern.Solid)}),
    Documentation(info="<html><p>Icon of a runnable example.</p></html>"));
end Example;
