within KaplanHydro.Components.Waterway;
model Tailwater "Tailwater at atmospheric pressure below the turbine"
  outer KaplanHydro.Environment environment "Gravity, water density and atmospheric pressure";

  parameter KaplanHydro.Units.Height h_tail = 0
    "Depth of the turbine outlet below the tailwater surface (0 in the thesis: outlet at p_atm)"
    annotation (Dialog(group="Boundary"));

  KaplanHydro.Interfaces.FlowPort_a port "Inflow from the turbine"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));

  KaplanHydro.Units.VolumeFlowRate Q "Volume flow rate discharged into the tailwater";

equation
  assert(h_tail >= 0, "Tailwater: outlet depth h_tail = " + String(h_tail) + " m must not be negative");

  // Thesis section 3.2.3: the pressure at the turbine outlet is atmospheric.
  port.p = environment.p_atm + environment.rho*environment.g*h_tail;
  Q = port.m_flow/environment.rho;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,0},{100,-100}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.Solid),
        Line(points={{-100,0},{-60,10},{-20,0},{20,10},{60,0},{100,10}}, color={0,0,127}, smooth=Smooth.Bezier),
        Text(extent={{-150,60},{150,20}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Outlet boundary: the turbine discharges into the tailwater, where the
pressure is p<sub>atm</sub> (thesis section 3.2.3, &quot;we assume that the pressure at the
outlet of the turbine is the atmospheric pressure&quot;). A submerged outlet can be
described by <code>h_tail</code> &gt; 0, which adds the hydrostatic pressure
&rho;&middot;g&middot;h_tail.</p>
</html>"));
end Tailwater;
