within KaplanHydro.Examples.BaseClasses;
partial model PartialOperatingPoint
  "Open-loop plant with the gate driven by a signal and the inflow that makes h_op the steady level at delta_op"
  extends KaplanHydro.Examples.OpenLoopPlant(
    source(Q_fixed=Q_op),
    penstock(Q_start=Q_op),
    gate(use_delta_in=true));

  parameter KaplanHydro.Units.Height h_op = 6 "Dam level of the operating point (thesis section 4.2.3)"
    annotation (Dialog(group="Operating point"));
  parameter KaplanHydro.Units.Angle delta_op = 1.247
    "Gate angle at which h_op is the steady level (thesis Fig. 4.3)"
    annotation (Dialog(group="Operating point"));
  final parameter KaplanHydro.Units.Volume k_op = 0.5*turbine.r*sin(2*turbine.theta_fixed)*turbine.A
    "Runner factor Q = k*w at the fixed blade angle (eq 3.24)";
  final parameter Real C_op(unit="Pa.s2/m6") = penstock.Cf + gate.Cf*(2 - cos(delta_op - gate.delta0))
     + turbine.Cf + generator.k_load/k_op^3
    "Coefficient of Q^2 in the steady pressure balance at delta_op";
  final parameter Real b_op(unit="Pa.s/m3") = inertia.Km/k_op^2
    "Coefficient of Q in the steady pressure balance (mechanical friction)";
  final parameter KaplanHydro.Units.VolumeFlowRate Q_op = 2*environment.rho*environment.g*h_op
    /(b_op + sqrt(b_op^2 + 4*C_op*environment.rho*environment.g*h_op))
    "Inflow (and flow) for which h_op is the steady level at delta_op";

  annotation (Documentation(info="<html>
<p>The plant of <a href=\"modelica://KaplanHydro.Examples.OpenLoopPlant\">OpenLoopPlant</a> at
the operating point of thesis chapter 4: the wicket gate takes its angle from the input
<code>gate.delta_in</code>, and the river inflow is the flow for which the level
<code>h_op</code> is steady at the gate angle <code>delta_op</code>. With dQ/dt = dh/dt = 0 the
pressure balance from dam to tailwater gives</p>
<p>&nbsp;&nbsp;&rho;gh = C(&delta;)&middot;Q<sup>2</sup> + b&middot;Q,
&nbsp; C(&delta;) = Cf<sub>pen</sub> + Cf<sub>gate</sub>(2 &minus; cos(&delta; &minus; &delta;<sub>0</sub>)) + Cf<sub>tur</sub> + k_load/k<sup>3</sup>,
&nbsp; b = Km/k<sup>2</sup>,</p>
<p>with k = &frac12;&middot;r&middot;sin(2&theta;)&middot;A (eq 3.24) and the generator load
k_load&middot;w<sup>2</sup> (eq 3.27). Its positive root <code>Q_op</code> (110.67 m<sup>3</sup>/s for
h_op = 6 m, &delta;_op = 1.247 rad) is the inflow and the penstock's start flow. Extending
models connect a signal to <code>gate.delta_in</code> and choose the dam's start level.</p>
</html>"));
end PartialOperatingPoint;
