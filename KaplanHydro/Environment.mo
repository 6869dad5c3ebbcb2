within KaplanHydro;
model Environment "Physical constants of the plant: gravity, water density, atmospheric pressure"
  parameter KaplanHydro.Units.Acceleration g = 9.8 "Gravitational acceleration (thesis table 3.1)"
    annotation (Dialog(group="Constants"));
  parameter KaplanHydro.Units.Density rho = 1000 "Density of water (thesis table 3.1)"
    annotation (Dialog(group="Constants"));
  parameter KaplanHydro.Units.Pressure p_atm = 100000 "Atmospheric pressure (thesis table 3.1)"
    annotation (Dialog(group="Constants"));

equation
  assert(g > 0, "Environment: gravitational acceleration g = " + String(g) + " m/s2 must be positive");
  assert(rho > 0, "Environment: water density rho = " + String(rho) + " kg/m3 must be positive");
  assert(p_atm > 0, "Environment: atmospheric pressure p_atm = " + String(p_atm) + " Pa must be positive");

  annotation (
    defaultComponentName="environment",
    defaultComponentPrefixes="inner",
    missingInnerMessage="No \"environment\" component is defined. A default one (g = 9.8 m/s2, rho = 1000 kg/m3, p_atm = 1 bar) is used.",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,100},{100,-100}}, lineColor={0,0,0}, fillColor={255,255,255},
          fillPattern=FillPattern.Solid),
        Line(points={{0,70},{0,-40}}, color={0,0,0}, thickness=1),
        Polygon(points={{-15,-40},{15,-40},{0,-70},{-15,-40}}, lineColor={0,0,0},
          fillColor={0,0,0}, fillPattern=FillPattern.Solid),
        Text(extent={{-100,-100},{100,-140}}, textString="%name", textColor={0,0,255}),
        Text(extent={{20,60},{100,0}}, textString="g", textColor={0,0,0})}),
    Documentation(info="<html>
<p>Holds the constants of thesis table 3.1 once for a whole plant. Drag one
instance named <code>environment</code> into a plant model; every component reaches it
through an <code>outer KaplanHydro.Environment environment</code> declaration, so the
literals are not repeated in the components.</p>
<table border=\"1\" cellspacing=\"0\" cellpadding=\"2\">
<tr><th>Parameter</th><th>Default</th><th>Thesis</th></tr>
<tr><td>g</td><td>9.8 m/s<sup>2</sup></td><td>table 3.1</td></tr>
<tr><td>rho</td><td>1000 kg/m<sup>3</sup></td><td>table 3.1</td></tr>
<tr><td>p_atm</td><td>100 000 Pa</td><td>table 3.1</td></tr>
</table>
</html>"));
end Environment;
