within KaplanHydro.Control.RunOfRiver;
block PondLevelController "Pond level PI with inflow feedforward, flood-rule set-point and a ramp limit on the plant outflow"
  parameter KaplanHydro.Units.Elevation z_normal = 100 "Normal pond level (set-point at normal inflow)"
    annotation (Dialog(group="Set-point"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_flood = 1e6 "Inflow above which the flood rule lowers the set-point"
    annotation (Dialog(group="Set-point"));
  parameter KaplanHydro.Units.Height dz_flood = 0 "Drawdown of the set-point during a flood" annotation (Dialog(group="Set-point"));
  parameter KaplanHydro.Units.Velocity r_setpoint = 0.5/3600 "Rate at which the set-point moves [m/s]"
    annotation (Dialog(group="Set-point"));
  parameter KaplanHydro.Units.Area A_pond = 0 "Pond surface area for the feedforward of the set-point's movement (0: none)"
    annotation (Dialog(group="Set-point"));
  parameter Boolean use_z_target_in = false
    "= true: the set-point target from the input z_target_in (e.g. HingePointSetpoint) instead of the flood rule"
    annotation (Evaluate=true, Dialog(group="Set-point"), choices(checkBox=true));
  parameter Real K(unit="m2/s") = 500 "Proportional gain: outflow per metre of level error [m3/s per m]"
    annotation (Dialog(group="PI"));
  parameter KaplanHydro.Units.Time Ti = 1800 "Integral time" annotation (Dialog(group="PI"));
  parameter KaplanHydro.Units.Time Tt = 600 "Tracking time of the anti-windup (back-calculation)" annotation (Dialog(group="PI"));
  parameter Real r_ramp(unit="m3/s2") = 0.1 "Largest rate of change of the plant outflow [m3/s per s]"
    annotation (Dialog(group="Outflow"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_max = 20000 "Largest plant outflow" annotation (Dialog(group="Outflow"));
  parameter KaplanHydro.Units.Time T_ramp = 60 "Time constant of the outflow for small changes" annotation (Dialog(group="Outflow"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_start = 0 "Initial outflow command" annotation (Dialog(tab="Initialization"));

  KaplanHydro.Interfaces.RealInput z(unit="m") "Pond level [m]"
    annotation (Placement(transformation(extent={{-140,20},{-100,60}})));
  KaplanHydro.Interfaces.RealInput Q_in(unit="m3/s") "Measured inflow [m3/s]"
    annotation (Placement(transformation(extent={{-140,-60},{-100,-20}})));
  KaplanHydro.Interfaces.RealOutput Q_out(unit="m3/s", start=Q_start, fixed=true) "Plant outflow command [m3/s]"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));
  KaplanHydro.Interfaces.RealOutput z_set(unit="m", start=z_normal, fixed=true) "Current level set-point [m]"
    annotation (Placement(transformation(extent={{100,50},{120,70}})));
  KaplanHydro.Interfaces.RealInput z_target_in(unit="m") if use_z_target_in
    "Set-point target [m], used with use_z_target_in = true"
    annotation (Placement(transformation(origin={0,-120}, extent={{-20,-20},{20,20}}, rotation=90)));

  Real I(unit="m3/s", start=0, fixed=true) "Integral part";
  KaplanHydro.Units.Elevation z_target "Set-point the flood rule asks for";
  KaplanHydro.Units.VolumeFlowRate Q_cmd "Feedforward + PI before the limits";
  KaplanHydro.Units.VolumeFlowRate Q_limited "Q_cmd limited to [0, Q_max]";

protected
  KaplanHydro.Interfaces.RealInput z_target_internal(unit="m") "Set-point target from the input or the flood rule";

equation
  assert(K > 0 and Ti > 0 and Tt > 0, "PondLevelController " + getInstanceName() + ": K = " + String(K)
    + ", Ti = " + String(Ti) + " s and Tt = " + String(Tt) + " s must be positive");
  assert(r_ramp > 0 and T_ramp > 0 and r_setpoint > 0, "PondLevelController " + getInstanceName()
    + ": r_ramp = " + String(r_ramp) + " m3/s2, T_ramp and r_setpoint must be positive");
  assert(A_pond >= 0, "PondLevelController " + getInstanceName() + ": A_pond = " + String(A_pond)
    + " m2 must not be negative");
  assert(dz_flood >= 0, "PondLevelController " + getInstanceName() + ": drawdown dz_flood = " + String(dz_flood)
    + " m must not be negative");

  connect(z_target_in, z_target_internal);
  if not use_z_target_in then
    z_target_internal = if Q_in > Q_flood then z_normal - dz_flood else z_normal;
  end if;
  z_target = z_target_internal;
  der(z_set) = r_setpoint*(z_target - z_set)/sqrt((z_target - z_set)^2 + (r_setpoint*T_ramp)^2);
  // Feedforward of the inflow and of the volume the moving set-point releases (A_pond*dz_set/dt).
  Q_cmd = Q_in - A_pond*der(z_set) + K*(z - z_set) + I;
  Q_limited = noEvent(min(max(Q_cmd, 0), Q_max));
  // Back-calculation: while the ramp or the limits hold the outflow, the integral tracks what is delivered.
  der(I) = K/Ti*(z - z_set) + (Q_out - Q_cmd)/Tt;
  der(Q_out) = r_ramp*(Q_limited - Q_out)/sqrt((Q_limited - Q_out)^2 + (r_ramp*T_ramp)^2);

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255}, fillPattern=FillPattern.Solid),
        Text(extent={{-80,60},{80,0}}, textString="z PI", textColor={0,0,127}),
        Line(points={{-80,-60},{-20,-60},{20,-20},{80,-20}}, color={0,0,127}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>The plant's outflow command from the pond level z and the measured inflow Q<sub>in</sub>:</p>
<p>Q<sub>cmd</sub> = Q<sub>in</sub> &minus; A<sub>pond</sub>&middot;dz<sub>set</sub>/dt + K&middot;(z &minus; z<sub>set</sub>) + I, &nbsp; dI/dt = (K/T<sub>i</sub>)(z &minus; z<sub>set</sub>) +
(Q<sub>out</sub> &minus; Q<sub>cmd</sub>)/T<sub>t</sub>.</p>
<p>With the feedforward of the inflow and, when the set-point moves, of the volume its movement releases
(A_pond: the pond's surface area near the normal level), the pond is in balance at zero error whatever the inflow; the PI corrects what the
measurement and the units miss. This is the thesis's dam-level loop (one unit whose gate holds the level)
generalised: the output is a plant discharge, which <code>SpillAllocator</code> and <code>Dispatcher</code> share
among the residual outlet, the units and the spillway.</p>
<ul>
<li><b>Flood rule</b>: above the inflow Q_flood the set-point target is z_normal &minus; dz_flood, else z_normal; the
set-point moves towards it at r_setpoint (smooth saturation, time constant T_ramp for small moves). The &plusmn; band
of the plant is about this current set-point. With <code>use_z_target_in = true</code> the target comes from the
input <code>z_target_in</code> instead (for instance the flow-dependent line of
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.HingePointSetpoint\">HingePointSetpoint</a>) and is rate-limited
in the same way.</li>
<li><b>Ramp limit</b>: the outflow command Q<sub>out</sub> follows Q<sub>cmd</sub> limited to [0, Q_max] with its rate
saturated smoothly at r_ramp (downstream ramping rule): dQ<sub>out</sub>/dt = r&middot;e/&radic;(e<sup>2</sup> +
(rT)<sup>2</sup>), |dQ<sub>out</sub>/dt| &lt; r_ramp always.</li>
<li><b>Anti-windup</b>: back-calculation with the tracking time T<sub>t</sub>, so that the integral does not wind up
while the ramp limit holds the outflow back during a flood.</li>
</ul>
</html>"));
end PondLevelController;
