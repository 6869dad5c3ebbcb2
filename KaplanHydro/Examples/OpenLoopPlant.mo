within KaplanHydro.Examples;
model OpenLoopPlant "Open-loop Kaplan plant of the thesis (Fig. 3.10), constant gate and blade angles (Fig. 3.12)"
  extends KaplanHydro.Icons.Example;

  inner KaplanHydro.Environment environment
    annotation (Placement(transformation(extent={{-90,60},{-70,80}})));
  KaplanHydro.Components.Waterway.WaterSource source(Q_fixed=200)
    annotation (Placement(transformation(extent={{-100,10},{-80,30}})));
  KaplanHydro.Components.Waterway.Dam dam(A=190000, h_start=18)
    annotation (Placement(transformation(extent={{-70,10},{-50,30}})));
  KaplanHydro.Components.Waterway.Penstock penstock(L=1000, A=28, Cf=1.0, Q_start=200)
    annotation (Placement(transformation(extent={{-40,4},{-20,24}})));
  KaplanHydro.Components.Turbines.WicketGate gate(Cf=0.5, delta_fixed=0.4363323129985824)
    annotation (Placement(transformation(extent={{-10,4},{10,24}})));
  KaplanHydro.Components.Turbines.KaplanTurbine turbine(r=2, A=12.6, Cf=0.05, theta_fixed=0.7853981633974483)
    annotation (Placement(transformation(extent={{20,4},{40,24}})));
  KaplanHydro.Components.Mechanics.TurbineInertia inertia(J=12385, Km=1)
    annotation (Placement(transformation(extent={{20,-40},{40,-20}})));
  KaplanHydro.Components.Mechanics.GeneratorLoad generator(J=12385)
    annotation (Placement(transformation(extent={{60,-40},{80,-20}})));
  KaplanHydro.Components.Waterway.Tailwater tailwater
    annotation (Placement(transformation(extent={{60,4},{80,24}})));

equation
  connect(source.port, dam.port_a)
    annotation (Line(points={{-80,20},{-76,20},{-76,24},{-70,24}}, color={0,127,255}));
  connect(dam.port_b, penstock.port_a)
    annotation (Line(points={{-50,14},{-40,14}}, color={0,127,255}));
  connect(penstock.port_b, gate.port_a)
    annotation (Line(points={{-20,14},{-10,14}}, color={0,127,255}));
  connect(gate.port_b, turbine.port_a)
    annotation (Line(points={{10,14},{20,14}}, color={0,127,255}));
  connect(turbine.port_b, tailwater.port)
    annotation (Line(points={{40,14},{60,14}}, color={0,127,255}));
  connect(turbine.flange, inertia.flange_a)
    annotation (Line(points={{30,4},{30,-10},{10,-10},{10,-30},{20,-30}}, color={0,0,0}));
  connect(inertia.flange_b, generator.flange)
    annotation (Line(points={{40,-30},{60,-30}}, color={0,0,0}));

  annotation (
    experiment(StopTime=200000, Interval=100, Tolerance=1e-06),
    Documentation(info="<html>
<p>The plant of thesis Fig. 3.10 with the parameters of section 3.2.3, open loop:
river inflow Q<sub>in</sub> = 200 m<sup>3</sup>/s, wicket gate at its optimal angle
&delta; = 25&deg;, runner blades at &theta; = 45&deg;. The reservoir starts at
h = 18 m and the penstock at Q = 200 m<sup>3</sup>/s (the design point of thesis
table 3.2). Nothing that these two already determine is fixed at the start: the rotor
speed follows from the flow through eq 3.24. The other start values fix genuine states of
their own: the rotor angle (<code>inertia.phi_start</code>) and the blade angle of the runner's
servomotor (<code>turbine.theta_fixed</code>).</p>
<h4>Steady state</h4>
<p>With dh/dt = dQ/dt = 0 the equations give Q = Q<sub>in</sub>,
w = Q/k with k = &frac12;&middot;r&middot;sin(2&theta;)&middot;A = 12.6 m<sup>2</sup>,
p<sub>m</sub> = (&frac12;J w<sup>2</sup> + Km&middot;w)/k and
&rho;gh = (Cf<sub>pen</sub> + Cf<sub>gate</sub> + Cf<sub>tur</sub>)&middot;Q<sup>2</sup> + p<sub>m</sub>:</p>
<table border=\"1\" cellspacing=\"0\" cellpadding=\"2\">
<tr><th>Quantity</th><th>Model steady state</th><th>Thesis design point (table 3.2, section 3.2.3)</th></tr>
<tr><td>h</td><td>18.96 m</td><td>18 m</td></tr>
<tr><td>Q</td><td>200 m<sup>3</sup>/s</td><td>200 m<sup>3</sup>/s</td></tr>
<tr><td>w</td><td>15.87 rad/s</td><td>15.7 rad/s</td></tr>
<tr><td>M<sub>in</sub></td><td>1.560 MN&middot;m</td><td>1.530 MN&middot;m</td></tr>
<tr><td>p<sub>m</sub></td><td>123.8 kPa</td><td>120.1 kPa</td></tr>
<tr><td>P_shaft</td><td>24.8 MW</td><td>24 MW</td></tr>
</table>
<p>The differences come from the thesis's rounding of its parameters: it derives
J, Cf and the turbine geometry from w = 15.7 rad/s, but eq 3.24 with r = 2 m and
A = 12.6 m<sup>2</sup> gives w = 200/12.6 = 15.87 rad/s; and Cf<sub>pen</sub>,
Cf<sub>gate</sub> are rounded up from 0.905 and 0.455.</p>
<h4>Level trend</h4>
<p>At h = 18 m the plant can pass only about 194.9 m<sup>3</sup>/s in steady flow, less
than the inflow, so the level <i>rises</i> towards 18.96 m with a time constant of
about 10 hours. The thesis reports a falling level for Fig. 3.12; its Dymola model
is not fully specified, the equations here are, and they give a rise.</p>
</html>"));
end OpenLoopPlant;
