within KaplanHydro.Examples;
model GateStepResponse "Open-loop step of the wicket-gate angle at the 6 m operating point (thesis Figs 4.3-4.4)"
  extends KaplanHydro.Examples.BaseClasses.PartialOperatingPoint(dam(h_start=h_op));

  parameter KaplanHydro.Units.Angle delta_step = 0.1 "Height of the gate-angle step (thesis Fig. 4.3: 1.247 to 1.347 rad)"
    annotation (Dialog(group="Step"));
  parameter KaplanHydro.Units.Time t_step = 50000 "Time of the gate-angle step (thesis Fig. 4.4)"
    annotation (Dialog(group="Step"));

  KaplanHydro.Control.Step gateAngle(offset=delta_op, height=delta_step, startTime=t_step)
    "Gate-angle command: delta_op, then delta_op + delta_step"
    annotation (Placement(transformation(extent={{-40,40},{-20,60}})));

equation
  connect(gateAngle.y, gate.delta_in)
    annotation (Line(points={{-19,50},{0,50},{0,26}}, color={0,0,127}));

  annotation (
    experiment(StopTime=300000, Interval=100, Tolerance=1e-06),
    Documentation(info="<html>
<p>Step response of the dam level to the wicket-gate angle, the experiment from which
thesis section 4.2.3 identifies the first-order model G<sub>0</sub> = k/(1 + &tau;s) for the
dam-level controller (Figs 4.3&ndash;4.4): at the operating point h = 6 m,
&delta; = 1.247 rad the gate angle steps by 0.1 rad to 1.347 rad.</p>
<h4>Operating point and inflow</h4>
<p>The thesis does not state the inflow of this experiment. Here it is chosen so that the
plant is <i>in steady state</i> at h_op = 6 m and &delta;_op = 1.247 rad: with
dQ/dt = dh/dt = 0 the penstock equation gives</p>
<p>&nbsp;&nbsp;&rho;gh = C(&delta;)&middot;Q<sup>2</sup> + b&middot;Q,
&nbsp; C(&delta;) = Cf<sub>pen</sub> + Cf<sub>gate</sub>(2 &minus; cos(&delta; &minus; &delta;<sub>0</sub>)) + Cf<sub>tur</sub> + k_load/k<sup>3</sup>,
&nbsp; b = Km/k<sup>2</sup>,</p>
<p>with k = &frac12;&middot;r&middot;sin(2&theta;)&middot;A = 12.6 m<sup>2</sup> and the
generator load k_load&middot;w<sup>2</sup> (eq 3.27, k_load = J/2). Its positive root
Q_op = 110.67 m<sup>3</sup>/s is computed from the component parameters in
<code>Q_op</code> and used as inflow, as the dam start level (h_op) and as the
penstock start flow, so the level is settled before the step without a settling run.</p>
<h4>Result against the thesis</h4>
<p>Around this operating point the plant equations give (quasi-static flow, the penstock
time constant being about 34 s) k = &Delta;h/&Delta;&delta; = 0.453 m/rad and
&tau; = 20 600 s; the 0.1 rad step raises the level from 6.000 to 6.047 m. The thesis
reports 6.10 &rarr; 6.25 m, i.e. k = 1.5 m/rad and &tau; = 13 400 s, from its Dymola
model, whose operating point (level 6.10 m, not 6 m, before the step) and parameters are
not fully given. The controller design therefore uses the model identified from this
library's plant, not the thesis's numbers.</p>
<p>The response is slightly nonlinear: the gate loss grows with sin(&delta; &minus; &delta;<sub>0</sub>),
so the 0.1 rad step gives a secant gain about 5 % above the tangent gain at 1.247 rad:
the step response identifies k = 0.4736 m/rad, &tau; = 20 740 s (the thesis's reading rule:
&tau; is the time to 63 % of the final change). For comparisons with the linearisation use a
smaller <code>delta_step</code>; 0.01 rad gives k = 0.455 m/rad and &tau; = 20 620 s, within 0.5 %
of the closed form.</p>
</html>"));
end GateStepResponse;
