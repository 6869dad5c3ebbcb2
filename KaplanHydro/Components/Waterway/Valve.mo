within KaplanHydro.Components.Waterway;
model Valve "Valve with a closure law: Q = tau*Q_nominal*sqrt(dp/dp_nominal), regularised at dp = 0"
  extends KaplanHydro.Interfaces.PartialTwoPort(dp(start=dp_nominal));
  import KaplanHydro.Types.ValveClosure;

  parameter KaplanHydro.Units.VolumeFlowRate Q_nominal = 40 "Flow at full opening and the nominal pressure drop"
    annotation (Dialog(group="Characteristic"));
  parameter KaplanHydro.Units.PressureDifference dp_nominal = 1e6 "Pressure drop at which the open valve passes Q_nominal"
    annotation (Dialog(group="Characteristic"));
  parameter Boolean prescribe_flow = false
    "Impose Q = tau*Q_nominal whatever the pressure (an ideal flow controller, for closed-form checks)"
    annotation (Evaluate=true, Dialog(group="Characteristic"), choices(checkBox=true));
  parameter Real dp_small_fraction(unit="1") = 1e-3
    "Pressure drop, as a fraction of dp_nominal, below which the flow turns linear in dp"
    annotation (Dialog(tab="Advanced"));
  parameter ValveClosure law = ValveClosure.Linear "Opening law tau(t)"
    annotation (Evaluate=true, Dialog(group="Closure"));
  parameter Real tau_start(unit="1") = 1 "Opening before the closure starts"
    annotation (Dialog(group="Closure", enable=law <> ValveClosure.Input));
  parameter Real tau_end(unit="1") = 0 "Opening at the end of the closure"
    annotation (Dialog(group="Closure", enable=law <> ValveClosure.Input));
  parameter KaplanHydro.Units.Time t_start = 0 "Time at which the closure starts"
    annotation (Dialog(group="Closure", enable=law <> ValveClosure.Input));
  parameter KaplanHydro.Units.Time T_c = 1 "Closure time from tau_start to tau_end"
    annotation (Dialog(group="Closure", enable=law <> ValveClosure.Input));
  parameter Real tau_break(unit="1") = 0.2 "Two-stage law: opening at the end of the fast stage"
    annotation (Dialog(group="Closure", enable=law == ValveClosure.TwoStage));
  parameter KaplanHydro.Units.Time T_break = 0.2 "Two-stage law: duration of the fast stage (< T_c)"
    annotation (Dialog(group="Closure", enable=law == ValveClosure.TwoStage));

  KaplanHydro.Interfaces.RealInput opening_in(unit="1") if law == ValveClosure.Input
    "Valve opening tau in [0, 1]"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={0,120})));

  Real tau(unit="1") "Valve opening";
  Real s(unit="1") "Progress of the closure, 0 before t_start, 1 after t_start + T_c";
  KaplanHydro.Units.Volume V_passed(start=0, fixed=true) "Water volume that has passed the valve";

protected
  final parameter KaplanHydro.Units.PressureDifference dp_small = dp_small_fraction*dp_nominal
    "Regularisation pressure drop";
  KaplanHydro.Interfaces.RealInput opening_command(unit="1") "Opening from the input or the law";

equation
  assert(Q_nominal > 0, "Valve: nominal flow Q_nominal = " + String(Q_nominal) + " m3/s must be positive");
  assert(dp_nominal > 0, "Valve: nominal pressure drop dp_nominal = " + String(dp_nominal) + " Pa must be positive");
  assert(dp_small_fraction > 0, "Valve: dp_small_fraction = " + String(dp_small_fraction) + " must be positive");
  assert(T_c > 0, "Valve: closure time T_c = " + String(T_c) + " s must be positive");
  assert(law <> ValveClosure.TwoStage or (T_break > 0 and T_break < T_c),
    "Valve: fast-stage duration T_break = " + String(T_break) + " s must lie in (0, T_c)");
  // The tolerance admits the round-off of the laws at their end points, not a real excursion.
  assert(tau >= -1e-9 and tau <= 1 + 1e-9, "Valve: opening tau = " + String(tau) + " lies outside [0, 1]");

  s = min(1, max(0, (time - t_start)/T_c));
  connect(opening_in, opening_command);
  if law == ValveClosure.Linear then
    opening_command = tau_start + (tau_end - tau_start)*s;
  elseif law == ValveClosure.Cosine then
    opening_command = tau_end + (tau_start - tau_end)*0.5*(1 + cos(3.141592653589793*s));
  elseif law == ValveClosure.TwoStage then
    opening_command = if s*T_c < T_break then tau_start + (tau_break - tau_start)*s*T_c/T_break
      else tau_end + (tau_break - tau_end)*(T_c - s*T_c)/(T_c - T_break);
  end if;
  tau = opening_command;

  if prescribe_flow then
    Q = tau*Q_nominal;
  else
    // sqrt(dp/dp_nominal) with the sign of dp, regularised: dp/sqrt(dp_nominal*sqrt(dp^2 + dp_small^2))
    // equals sign(dp)*sqrt(|dp|/dp_nominal) for |dp| >> dp_small and is linear, smooth and finite at dp = 0.
    Q = tau*Q_nominal*dp/sqrt(dp_nominal*sqrt(dp^2 + dp_small^2));
  end if;
  der(V_passed) = Q;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Polygon(points={{-100,50},{0,0},{-100,-50},{-100,50}}, lineColor={0,0,0},
          fillColor={0,127,255}, fillPattern=FillPattern.Solid),
        Polygon(points={{100,50},{0,0},{100,-50},{100,50}}, lineColor={0,0,0},
          fillColor={0,127,255}, fillPattern=FillPattern.Solid),
        Line(points={{0,0},{0,100}}, color={0,0,0}),
        Rectangle(extent={{-20,80},{20,60}}, lineColor={0,0,0}, fillColor={95,95,95}, fillPattern=FillPattern.Solid),
        Text(extent={{-150,-60},{150,-100}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Valve at the end of a pipe: Q = &tau;&middot;Q<sub>nominal</sub>&middot;sqrt(&Delta;p/&Delta;p<sub>nominal</sub>),
the turbulent orifice law scaled by the opening &tau; &isin; [0, 1].</p>
<h4>Opening &tau;</h4>
<ul>
<li><code>Linear</code>: &tau; moves linearly from tau_start to tau_end between t_start and t_start + T_c.</li>
<li><code>Cosine</code>: &tau; = tau_end + (tau_start &minus; tau_end)&middot;(1 + cos(&pi;s))/2, s = (t &minus; t_start)/T_c:
zero closing speed at both ends.</li>
<li><code>TwoStage</code>: linear to tau_break in T_break, then linear to tau_end at T_c (fast-then-slow closure).</li>
<li><code>Input</code>: &tau; from the conditional input <code>opening_in</code>.</li>
</ul>
<p>With <code>prescribe_flow = true</code> the flow itself is imposed, Q = &tau;&middot;Q<sub>nominal</sub>, whatever
the pressure: an ideal flow controller, used where the closed forms prescribe the flow (Michaud).</p>
<h4>Regularisation</h4>
<p>sqrt(&Delta;p) has an infinite slope at &Delta;p = 0 and no real value for a reverse drop. The valve
uses Q = &tau;&middot;Q<sub>nominal</sub>&middot;&Delta;p/sqrt(&Delta;p<sub>nominal</sub>&middot;sqrt(&Delta;p<sup>2</sup> + &Delta;p<sub>s</sub><sup>2</sup>))
with &Delta;p<sub>s</sub> = dp_small_fraction&middot;&Delta;p<sub>nominal</sub>: odd in &Delta;p (reverse flow for a
reverse drop), infinitely differentiable, linear for |&Delta;p| &lt;&lt; &Delta;p<sub>s</sub> and within
(&Delta;p<sub>s</sub>/&Delta;p)<sup>2</sup>/4 of the square-root law above it (2.5e-7 relative at &Delta;p =
&Delta;p<sub>nominal</sub> with the default 1e-3).</p>
<p><code>V_passed</code> integrates the flow through the valve, for mass balances.</p>
<h4>Start value</h4>
<p>Where the flow law is solved for &Delta;p (a nonlinear equation system, e.g. with a pipe upstream
whose end pressure is not a state), the solver needs a guess for &Delta;p. The start value is
&Delta;p<sub>nominal</sub>: the open valve at its nominal flow, the regime in which the examples start.
The default zero would place the guess on the linear regularisation stretch, far from the operating
point, and tools warn about a nonlinear iteration variable without a start value. Decision: during a
simulation the solvers start from the previous solution, not from this value (the project's FMUs
warm-start their Newton iterations), so the start value matters for the initialisation only.</p>
</html>"));
end Valve;
