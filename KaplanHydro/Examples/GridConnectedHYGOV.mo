within KaplanHydro.Examples;
model GridConnectedHYGOV "Reference unit with the PSS/E HYGOV governor on an infinite bus: step of the speed reference"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Units.Power P_r = 30e6 "Rated power of the unit, the power base" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Units.PerUnit P0 = 0.6 "Initial mechanical power" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Units.PerUnit dnref = 0.01 "Step of the speed reference" annotation (Dialog(group="Step"));
  parameter KaplanHydro.Units.Time t_step = 5 "Time of the speed-reference step" annotation (Dialog(group="Step"));

  KaplanHydro.Control.Step nrefStep(height=dnref, startTime=t_step) "Speed-reference change [pu]"
    annotation (Placement(transformation(extent={{-90,20},{-70,40}})));
  KaplanHydro.Control.Governors.HYGOV hygov(P0=P0, R=0.05, Tw=1.5, use_nref_in=true)
    "PSS/E hydro turbine-governor with the reference unit's water starting time"
    annotation (Placement(transformation(extent={{-50,0},{-30,20}})));
  KaplanHydro.Components.Mechanics.ShaftPower shaftPower(P_base=P_r) "Turbine power onto the shaft"
    annotation (Placement(transformation(extent={{-10,0},{10,20}})));
  KaplanHydro.Components.Electrical.SynchronousGenerator generator(P_r=P_r, H=3) "Generator with the rotor inertia of the reference unit"
    annotation (Placement(transformation(extent={{30,0},{50,20}})));
  KaplanHydro.Components.Electrical.InfiniteBus grid(P_base=P_r, P_start=P0) "Stiff grid"
    annotation (Placement(transformation(extent={{70,0},{90,20}})));

equation
  connect(nrefStep.y, hygov.nref_in) annotation (Line(points={{-69,30},{-60,30},{-60,16},{-52,16}}, color={0,0,127}));
  connect(hygov.PMECH, shaftPower.P_pu) annotation (Line(points={{-29,10},{-12,10}}, color={0,0,127}));
  connect(shaftPower.flange_b, generator.flange_a) annotation (Line(points={{10,10},{30,10}}, color={0,0,0}));
  connect(generator.port, grid.port) annotation (Line(points={{50,10},{70,10}}, color={0,0,255}));
  connect(generator.dw, hygov.SPEED) annotation (Line(points={{40,-1},{40,-20},{-60,-20},{-60,10},{-52,10}},
    color={0,0,127}));

  annotation (
    experiment(StopTime=200, Interval=0.1, Tolerance=1e-06),
    Documentation(info="<html>
<p>The reference Kaplan unit (P_r = 30 MW, H = 3 s, T<sub>w</sub> = 1.5 s) with the
<a href=\"modelica://KaplanHydro.Control.Governors.HYGOV\">HYGOV</a> governor-turbine, its mechanical power driving the
<a href=\"modelica://KaplanHydro.Components.Electrical.SynchronousGenerator\">generator</a> through
<a href=\"modelica://KaplanHydro.Components.Mechanics.ShaftPower\">ShaftPower</a>, connected to an
<a href=\"modelica://KaplanHydro.Components.Electrical.InfiniteBus\">infinite bus</a>. The unit starts in steady state at
P0 = 0.6 pu; at t = 5 s the speed reference is raised by 0.01 pu through HYGOV's conditional input
<code>nref_in</code>.</p>
<p>On the stiff bus the speed returns to synchronous (&Delta;&omega; &rarr; 0, the bus angle settles), so in steady state the
governor's error vanishes with &Delta;g = &Delta;nref/R = 0.2 and the head is back at 1: &Delta;PMECH = A<sub>t</sub>&middot;&Delta;nref/R =
1.2&middot;0.01/0.05 = 0.24 pu (the load-reference function of the speed reference on a grid). Before, the power first dips
(non-minimum-phase water column) and the rotor angle swings; the slow mode of the setpoint has the time constant
r&middot;T<sub>r</sub>/R = 30 s, so 200 s show the settled state.</p>
</html>"));
end GridConnectedHYGOV;
