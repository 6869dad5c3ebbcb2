within KaplanHydro.Interfaces;
connector FlowPort_b "Hydraulic port, drawn hollow (outlet side)"
  KaplanHydro.Units.Pressure p "Pressure at the port";
  flow KaplanHydro.Units.MassFlowRate m_flow "Mass flow rate into the component";

  annotation (
    defaultComponentName="port_b",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={Ellipse(extent={{-100,100},{100,-100}}, lineColor={0,127,255},
        fillColor={255,255,255}, fillPattern=FillPattern.Solid)}),
    Documentation(info="<html>
<p>Hydraulic port (thesis section 3.2.1). Pressure <code>p</code> [Pa] is the
potential variable, mass flow rate <code>m_flow</code> [kg/s] the flow variable,
positive when water enters the component through this port.</p>
</html>"));
end FlowPort_b;
