within KaplanHydro.Icons;
partial package Package "Icon for a package of the library"

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={235,245,255},
          fillPattern=FillPattern.Solid, radius=25),
        Polygon(points={{-70,-50},{-40,30},{-10,-10},{20,50},{70,-50}}, lineColor={0,0,127},
          fillColor={0,128,255}, fillPattern=FillPattern.Solid)}),
    Documentation(info="<html><p>Icon of a package: a stylised reservoir.</p></html>"));
end Package;
