within KaplanHydro.Interfaces;
partial model PartialTwoPort "Hydraulic component with two ports and no water storage"
  outer KaplanHydro.Environment environment "Gravity, water density and atmospheric pressure";

  KaplanHydro.Interfaces.FlowPort_a port_a "Inlet (upstream side)"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));
  KaplanHydro.Interfaces.FlowPort_b port_b "Outlet (downstream side)"
    annotation (Placement(transformation(extent={{90,-10},{110,10}})));

  KaplanHydro.Units.MassFlowRate m_flow "Mass flow rate from port_a to port_b";
  KaplanHydro.Units.VolumeFlowRate Q "Volume flow rate from port_a to port_b";
  KaplanHydro.Units.PressureDifference dp "Pressure drop port_a.p - port_b.p";

equation
  // Mass balance without storage (thesis eqs 3.5, 3.11, 3.14): water is incompressible.
  port_a.m_flow + port_b.m_flow = 0;
  m_flow = port_a.m_flow;
  Q = m_flow/environment.rho;
  dp = port_a.p - port_b.p;

  annotation (Documentation(info="<html>
<p>Base class of the hydraulic components without storage (penstock, wicket gate,
turbine). It states the mass balance m<sub>in</sub> &minus; m<sub>out</sub> = 0 of the
thesis (eqs 3.5, 3.11, 3.14) once, defines the volume flow rate
Q = m_flow/&rho; positive from <code>port_a</code> to <code>port_b</code>, and the
pressure drop dp = port_a.p &minus; port_b.p. Extending classes add one equation
relating dp and Q (the component's pressure balance).</p>
<p>The thesis's Dymola equations square the flow (Q<sup>2</sup>); the library writes
every quadratic loss as Q&middot;|Q| so that a reversed flow produces a loss of the
opposite sign, which keeps the models valid for flow reversal.</p>
</html>"));
end PartialTwoPort;
