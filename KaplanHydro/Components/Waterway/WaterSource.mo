within KaplanHydro.Components.Waterway;
model WaterSource "River inflow into the dam: prescribed volume flow rate"
  outer KaplanHydro.Environment environment "Gravity, water density and atmospheric pressure";

  parameter Boolean use_Q_in = false "Take the inflow from the input Q_in"
    annotation (Evaluate=true, HideResult=true, Dialog(group="Inflow"), choices(checkBox=true));
  parameter KaplanHydro.Units.VolumeFlowRate Q_fixed = 200 "Inflow when use_Q_in = false (thesis Fig. 3.12)"
    annotation (Dialog(group="Inflow", enable=not use_Q_in));

  KaplanHydro.Interfaces.RealInput Q_in(unit="m3/s") if use_Q_in "Prescribed inflow [m3/s]"
    annotation (Placement(transformation(extent={{-140,-20},{-100,20}})));
  KaplanHydro.Interfaces.FlowPort_b port "Outlet into the dam"
    annotation (Placement(transformation(extent={{90,-10},{110,10}})));

  KaplanHydro.Units.VolumeFlowRate Q "Inflow delivered by the source";

protected
  KaplanHydro.Interfaces.RealInput Q_command(unit="m3/s") "Inflow from the input or the parameter";

equation
  assert(Q >= 0, "WaterSource: inflow Q = " + String(Q) + " m3/s must not be negative");

  connect(Q_in, Q_command);
  if not use_Q_in then
    Q_command = Q_fixed;
  end if;
  Q = Q_command;
  // The source pushes water out of its port: mass flow into the source is negative.
  port.m_flow = -environment.rho*Q;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,40},{100,-40}}, lineColor={0,127,255}, fillColor={0,127,255},
          fillPattern=FillPattern.Solid),
        Polygon(points={{-40,25},{40,0},{-40,-25},{-40,25}}, lineColor={255,255,255},
          fillColor={255,255,255}, fillPattern=FillPattern.Solid),
        Text(extent={{-150,90},{150,50}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Water source of the thesis's plant diagram (Fig. 3.10): the river delivers the
volume flow rate Q [m<sup>3</sup>/s] into the dam whatever the pressure at the port.
Q is the parameter <code>Q_fixed</code>, or the signal <code>Q_in</code> when
<code>use_Q_in = true</code>. A negative inflow stops the simulation with an error.</p>
</html>"));
end WaterSource;
