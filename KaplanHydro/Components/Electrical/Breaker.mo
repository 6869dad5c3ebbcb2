within KaplanHydro.Components.Electrical;
model Breaker "Circuit breaker: opens at a time or while its input is high (load rejection)"
  parameter KaplanHydro.Units.Time t_open = 1e9 "Time at which the breaker opens (default: never)"
    annotation (Dialog(group="Opening"));
  parameter Boolean use_open_in = false "Also open while the input open_in exceeds 0.5"
    annotation (Evaluate=true, HideResult=true, Dialog(group="Opening"), choices(checkBox=true));

  KaplanHydro.Interfaces.ElectricalPort port_a "Side of the generator"
    annotation (Placement(transformation(extent={{-110,-10},{-90,10}})));
  KaplanHydro.Interfaces.ElectricalPort port_b "Side of the load or grid"
    annotation (Placement(transformation(extent={{90,-10},{110,10}})));
  KaplanHydro.Interfaces.RealInput open_in if use_open_in "Open command: the breaker is open while open_in > 0.5"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={0,120})));

  Boolean closed "The breaker conducts";
  KaplanHydro.Units.Power P "Power through the breaker from port_a to port_b (port_a.P)";

protected
  KaplanHydro.Interfaces.RealInput open_command "Open command from the input, 0 without it";

equation
  connect(open_in, open_command);
  if not use_open_in then
    open_command = 0;
  end if;
  closed = time < t_open and open_command <= 0.5;
  port_b.f = port_a.f;
  port_a.P = if closed then -port_b.P else 0;
  P = port_a.P;

  annotation (
    defaultComponentName="breaker",
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Line(points={{-90,0},{-40,0}}, color={0,0,255}),
        Line(points={{40,0},{90,0}}, color={0,0,255}),
        Ellipse(extent={{-46,6},{-34,-6}}, lineColor={0,0,255}),
        Ellipse(extent={{34,6},{46,-6}}, lineColor={0,0,255}),
        Line(points={{-34,4},{34,40}}, color={0,0,255}, thickness=0.5),
        Text(extent={{-150,100},{150,60}}, textString="%name", textColor={0,0,255}),
        Text(extent={{-150,-30},{150,-60}}, textString="t=%t_open", textColor={0,0,0})}),
    Documentation(info="<html>
<p>A circuit breaker between a generator (<code>port_a</code>) and its load or grid (<code>port_b</code>). Closed, it
passes the power unchanged; open, it carries none: the generator loses its load (load rejection).</p>
<h4>Equations</h4>
<ul>
<li>closed = (time &lt; t_open) and not (open_in &gt; 0.5), the input only with <code>use_open_in</code> = true;</li>
<li>port_b.f = port_a.f;</li>
<li>port_a.P = &minus;port_b.P while closed, port_a.P = 0 while open; P = port_a.P is the power through it.</li>
</ul>
<h4>Decisions</h4>
<ul>
<li>The equations keep one structure in both states (no structural change at the opening), so that every
tool and the FMU simulate the opening as a plain event.</li>
<li>An open breaker still copies the frequency from port_a to port_b: the dead bus behind it is reported at the
generator's frequency, and whatever is connected there (a load, an infinite bus) keeps &quot;taking&quot; power that
is not delivered by anybody (port_b.P is not balanced while open). Read its power only while closed.</li>
<li>With the input the breaker is open exactly while open_in &gt; 0.5, it recloses when the input falls back;
for a trip, drive it with a signal that stays high. No synchronisation check is made on reclosing.</li>
</ul>
</html>"));
end Breaker;
