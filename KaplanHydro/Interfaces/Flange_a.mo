within KaplanHydro.Interfaces;
connector Flange_a "Rotational flange, drawn filled"
  KaplanHydro.Units.Angle phi "Absolute rotation angle of the flange";
  flow KaplanHydro.Units.Torque tau "Cut torque in the flange";

  annotation (
    defaultComponentName="flange_a",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={Ellipse(extent={{-100,100},{100,-100}}, lineColor={0,0,0},
        fillColor={95,95,95}, fillPattern=FillPattern.Solid)}),
    Documentation(info="<html>
<p>Rotational flange (thesis section 3.2.1) with the definition of the Modelica
Standard Library's <code>Modelica.Mechanics.Rotational.Interfaces.Flange_a</code>: the
absolute angle <code>phi</code> [rad] and the cut torque <code>tau</code> [N.m].</p>
</html>"));
end Flange_a;
