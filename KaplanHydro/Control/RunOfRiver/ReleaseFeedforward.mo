within KaplanHydro.Control.RunOfRiver;
block ReleaseFeedforward
  "The upstream plant's release delayed by the reach's travel time L/c_k (cascade of equal first-order lags), for the level controller's feedforward"
  parameter Integer n_stages(min=1) = 4 "Number of equal first-order lags (structural; more: closer to a pure delay)"
    annotation (Evaluate=true, Dialog(group="Delay"));
  parameter Boolean use_reach = true
    "= true: travel time L/c_k from the reach's parameters; false: the travel time T_delay as given"
    annotation (Evaluate=true, Dialog(group="Delay"), choices(checkBox=true));
  parameter KaplanHydro.Units.Time T_delay = 3600 "Travel time when use_reach = false"
    annotation (Dialog(group="Delay", enable=not use_reach));
  parameter KaplanHydro.Units.Length L = 15000 "Reach: length" annotation (Dialog(group="Reach", enable=use_reach));
  parameter KaplanHydro.Units.Length B = 80 "Reach: width of the (rectangular) channel"
    annotation (Dialog(group="Reach", enable=use_reach));
  parameter Real S0(unit="1") = 5e-4 "Reach: bed slope (positive)" annotation (Dialog(group="Reach", enable=use_reach));
  parameter KaplanHydro.Units.ManningCoefficient n_manning = 0.035 "Reach: Manning coefficient (positive)"
    annotation (Dialog(group="Reach", enable=use_reach));
  parameter KaplanHydro.Units.VolumeFlowRate Q_ref = 300 "Reach: reference discharge of the celerity (positive)"
    annotation (Dialog(group="Reach", enable=use_reach));
  parameter KaplanHydro.Units.VolumeFlowRate Q_start = Q_ref "Steady release at the start"
    annotation (Dialog(tab="Initialization"));

  final parameter Integer n = max(n_stages, 1) "Array size: n_stages, or 1 so that n_stages < 1 reaches the assert"
    annotation (Evaluate=true);
  // Invalid reach parameters are rejected by the asserts below; these keep the celerity finite until then.
  final parameter KaplanHydro.Units.Height h_ref = KaplanHydro.Functions.ManningNormalDepth(
    if Q_ref > 0 then Q_ref else 1, if B > 0 then B else 1, if n_manning > 0 then n_manning else 0.03,
    if S0 > 0 then S0 else 1e-4) "Normal depth at Q_ref";
  final parameter KaplanHydro.Units.Velocity c_k = (if Q_ref > 0 then Q_ref else 1)/((if B > 0 then B else 1)*h_ref)
    *(5/3 - 4/3*h_ref/((if B > 0 then B else 1) + 2*h_ref))
    "Kinematic celerity dQ/dA of the reach at Q_ref (Manning, rectangular section)";
  final parameter KaplanHydro.Units.Time T_travel = if use_reach then (if L > 0 then L else 1)/c_k else T_delay
    "Delay used: L/c_k or T_delay";

  KaplanHydro.Interfaces.RealInput Q_release(unit="m3/s") "Release of the upstream plant (measured) [m3/s]"
    annotation (Placement(transformation(extent={{-140,-20},{-100,20}})));
  KaplanHydro.Interfaces.RealOutput Q_ff(unit="m3/s") "Release as expected at the downstream pond [m3/s]"
    annotation (Placement(transformation(extent={{100,-10},{120,10}})));

  Real x[n](each unit="m3/s", each start=Q_start, each fixed=true) "Outputs of the lag stages";

equation
  assert(n_stages >= 1, "ReleaseFeedforward " + getInstanceName() + ": number of stages n_stages = "
    + String(n_stages) + " must be at least 1");
  if use_reach then
    assert(L > 0, "ReleaseFeedforward " + getInstanceName() + ": reach length L = " + String(L) + " m must be positive");
    assert(B > 0, "ReleaseFeedforward " + getInstanceName() + ": reach width B = " + String(B) + " m must be positive");
    assert(S0 > 0, "ReleaseFeedforward " + getInstanceName() + ": bed slope S0 = " + String(S0)
      + " must be positive (the kinematic celerity needs a falling bed; give T_delay with use_reach = false)");
    assert(n_manning > 0, "ReleaseFeedforward " + getInstanceName() + ": Manning coefficient n_manning = "
      + String(n_manning) + " s/m(1/3) must be positive");
    assert(Q_ref > 0, "ReleaseFeedforward " + getInstanceName() + ": reference discharge Q_ref = " + String(Q_ref)
      + " m3/s must be positive");
  else
    assert(T_delay > 0, "ReleaseFeedforward " + getInstanceName() + ": travel time T_delay = " + String(T_delay)
      + " s must be positive");
  end if;

  der(x[1]) = (Q_release - x[1])*n/T_travel;
  for i in 2:n loop
    der(x[i]) = (x[i - 1] - x[i])*n/T_travel;
  end for;
  Q_ff = x[n];

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255}, fillPattern=FillPattern.Solid),
        Line(points={{-80,-60},{-30,-60},{-30,40},{80,40}}, color={0,0,127}),
        Line(points={{-80,-60},{0,-60},{10,-50},{20,-20},{30,10},{45,30},{80,38}}, color={0,0,127}, smooth=Smooth.Bezier),
        Text(extent={{-80,90},{80,50}}, textString="L/c", textColor={0,0,127}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>The feedforward of a chain of run-of-river plants: the release of the upstream plant reaches the
downstream pond after the reach's travel time, so the downstream plant's level controller is given the
upstream release delayed by that time as its inflow signal (the <code>Q_in</code> of
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.PondLevelController\">PondLevelController</a>).
The level feedback then corrects only what the reach changes on the way (attenuation, lateral inflow).</p>
<h4>Travel time</h4>
<p>With <code>use_reach = true</code> the delay is T = L/c<sub>k</sub>, c<sub>k</sub> the kinematic celerity dQ/dA of the
reach in uniform flow at the reference discharge Q<sub>ref</sub>: in a rectangular channel of width B, Manning n and
slope S<sub>0</sub>, with the normal depth h<sub>0</sub>
(<a href=\"modelica://KaplanHydro.Functions.ManningNormalDepth\">ManningNormalDepth</a>) and v<sub>0</sub> = Q<sub>ref</sub>/(Bh<sub>0</sub>),
c<sub>k</sub> = v<sub>0</sub>&middot;[5/3 &minus; (4/3)&middot;h<sub>0</sub>/(B + 2h<sub>0</sub>)] (the same celerity as
<a href=\"modelica://KaplanHydro.Components.Waterway.MuskingumCunge\">MuskingumCunge</a>'s, whose
<code>travel_time</code> is this T). With <code>use_reach = false</code>, T = <code>T_delay</code> as given
(a measured travel time, or a reach in backwater, where the wave travels faster than c<sub>k</sub>).
<code>T_travel</code> is the delay used.</p>
<h4>Delay implementation (a decision, documented)</h4>
<p>A cascade of n equal first-order lags, each of time constant T/n:
dx<sub>1</sub>/dt = (Q<sub>release</sub> &minus; x<sub>1</sub>)&middot;n/T, dx<sub>i</sub>/dt = (x<sub>i&minus;1</sub> &minus; x<sub>i</sub>)&middot;n/T,
Q<sub>ff</sub> = x<sub>n</sub>; transfer function 1/(1 + sT/n)<sup>n</sup>. Why not the alternatives:</p>
<ul>
<li>a fixed transport delay (<code>delay()</code>) is refused by the project's FMU route, which every example
must pass, and a stored history is a state the integrators cannot see;</li>
<li>a Pad&eacute; approximant of e<sup>&minus;sT</sup> is non-minimum-phase: the first-order one's step response
starts at &minus;1 times the step, so the downstream plant would first move its outflow the wrong way
and draw the pond down; higher orders ring.</li>
</ul>
<p>The lag cascade has the exact mean delay T for every n (the impulse response, an Erlang density, has
mean T and variance T<sup>2</sup>/n), a monotone step response without undershoot,
y(t) = 1 &minus; e<sup>&minus;&tau;</sup>&middot;&Sigma;<sub>k=0</sub><sup>n&minus;1</sup>&tau;<sup>k</sup>/k!, &tau; = nt/T,
and is itself a hydrological routing (Nash's cascade of linear reservoirs, the continuous-time
Muskingum form with X = 0): the spread T<sup>2</sup>/n stands for the reach's attenuation. Matching it to the
diffusion wave's variance 2DL/c<sub>k</sub><sup>3</sup> with D = q<sub>0</sub>/(2S<sub>0</sub>) gives
n = L&middot;c<sub>k</sub>&middot;S<sub>0</sub>/q<sub>0</sub>; larger n approaches the pure delay. The block starts in steady state at
Q_start.</p>
<h4>Checks</h4>
<p>n_stages &lt; 1 and, when the travel time comes from the reach, a non-positive length, width, slope, Manning
coefficient or reference discharge, else a non-positive T_delay, are rejected with their values.</p>
</html>"));
end ReleaseFeedforward;
