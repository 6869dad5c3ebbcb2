within KaplanHydro.Components.Electrical;
model IslandLoad "Island load: power set-point with a step, plus a part proportional to the frequency deviation"
  parameter KaplanHydro.Units.Power P_load = 24e6 "Power taken at nominal frequency before the step"
    annotation (Dialog(group="Load", enable=not use_P_in));
  parameter Boolean use_P_in = false "Take the power set-point from the input P_in instead of P_load"
    annotation (Evaluate=true, HideResult=true, Dialog(group="Load"), choices(checkBox=true));
  parameter KaplanHydro.Units.Power dP_step = 0 "Height of the load step (added to the set-point)"
    annotation (Dialog(group="Load step"));
  parameter KaplanHydro.Units.Time t_step = 1e9 "Time of the load step (default: never)"
    annotation (Dialog(group="Load step"));
  parameter KaplanHydro.Units.Frequency f_n = 50 "Nominal frequency" annotation (Dialog(group="Frequency dependence"));
  parameter KaplanHydro.Units.Power P_base = 30e6 "Power base of D_load (the generator's rated power)"
    annotation (Dialog(group="Frequency dependence"));
  parameter KaplanHydro.Units.PerUnit D_load = 0
    "Load damping: change of power [pu of P_base] per change of frequency [pu of f_n]"
    annotation (Dialog(group="Frequency dependence"));

  KaplanHydro.Interfaces.ElectricalPort port "Bus the load is connected to"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));
  KaplanHydro.Interfaces.RealInput P_in(unit="W") if use_P_in "Power set-point at nominal frequency [W]"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={0,120})));

  KaplanHydro.Units.Power P_set "Set-point including the step: power taken at nominal frequency";
  KaplanHydro.Units.Power P "Power taken, port.P";
  KaplanHydro.Units.Frequency f "Bus frequency";

protected
  KaplanHydro.Interfaces.RealInput P_command(unit="W") "Set-point from the input or the parameter";

equation
  assert(P_base > 0, "IslandLoad: power base P_base = " + String(P_base) + " W must be positive");
  assert(f_n > 0, "IslandLoad: nominal frequency f_n = " + String(f_n) + " Hz must be positive");
  assert(D_load >= 0, "IslandLoad: load damping D_load = " + String(D_load) + " pu must not be negative");

  connect(P_in, P_command);
  if not use_P_in then
    P_command = P_load;
  end if;
  P_set = P_command + (if time < t_step then 0 else dP_step);
  f = port.f;
  // Kundur section 11.1 in SI: the frequency-dependent part is added to the set-point (see Decisions).
  P = P_set + D_load*P_base*(f - f_n)/f_n;
  port.P = P;

  annotation (
    defaultComponentName="load",
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Line(points={{-90,0},{-40,0}}, color={0,0,255}),
        Line(points={{-40,60},{-40,-60}}, color={0,0,255}, thickness=1),
        Line(points={{-40,0},{0,0},{0,-20}}, color={0,0,255}),
        Polygon(points={{-30,-20},{30,-20},{0,-70},{-30,-20}}, lineColor={0,0,255}, fillColor={0,0,255},
          fillPattern=FillPattern.Solid),
        Text(extent={{-150,110},{150,70}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-74},{150,-104}}, textString="D=%D_load", textColor={0,0,0})}),
    Documentation(info="<html>
<p>The aggregated load of an island (isolated) network fed by the unit: it takes the power</p>
<p>P = P<sub>set</sub>(t) + D_load&middot;P_base&middot;(f &minus; f_n)/f_n,</p>
<p>with P<sub>set</sub> = P_load (or the input <code>P_in</code> when <code>use_P_in</code> = true) plus the step
<code>dP_step</code> from <code>t_step</code> on. P is positive into the load (port.P = P).</p>
<h4>Frequency dependence</h4>
<p>D_load is the load damping constant of Kundur, Power System Stability and Control, section 11.1
(&Delta;P<sub>L</sub> = &Delta;P<sub>L,set</sub> + D&middot;&Delta;&omega;, all in per unit): motor loads take 1&ndash;2 %
more power per percent of frequency (D = 1&ndash;2); D = 0 (default) is a load of constant power, the worst
case for the governor.</p>
<h4>Decisions</h4>
<ul>
<li>The frequency-dependent part is <b>additive</b> and per unit of the fixed base P_base, not a factor on the
set-point (P<sub>set</sub>&middot;(1 + D&middot;&Delta;f)). The damping in W/Hz then does not change with the load level
or with a load step, so the island's steady frequency deviation after a step has the linear closed form
&Delta;f/f_n = &minus;&Delta;P/(P_base&middot;(1/R + D_load)) of Kundur section 11.1, with P_base the generator's rating that its
droop R refers to.</li>
<li>The load step is a time event at t_step (default 10<sup>9</sup> s: no step).</li>
<li>The set-point input is a conditional connector; without it the parameter P_load is used.</li>
</ul>
</html>"));
end IslandLoad;
