within KaplanHydro.Icons;
partial package ExamplesPackage "Icon for a package of examples"

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={235,245,255},
          fillPattern=FillPattern.Solid, radius=25),
        Polygon(points={{-36,60},{64,0},{-36,-60},{-36,60}}, lineColor={0,0,127},
          fillColor={0,128,255}, fillPattern=FillPattern.Solid)}),
    Documentation(info="<html><p>Icon of a package of runnable examples.</p></html>"));
end ExamplesPackage;
