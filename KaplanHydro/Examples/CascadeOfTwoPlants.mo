within KaplanHydro.Examples;
model CascadeOfTwoPlants
  "Two run-of-river plants joined by a 15 km reach: a step in the upper plant's release, the lower pond's level with or without feedforward"
  extends KaplanHydro.Icons.Example;

  parameter Boolean use_feedforward = true
    "= true: the lower plant's controller is fed the upper release delayed by L/c_k; false: level feedback only"
    annotation (Dialog(group="Lower plant control"), choices(checkBox=true));
  parameter KaplanHydro.Units.VolumeFlowRate Q_base = 300 "River discharge before the step"
    annotation (Dialog(group="River"));
  parameter KaplanHydro.Units.VolumeFlowRate dQ = 100 "Step of the river inflow into the upper pond"
    annotation (Dialog(group="River"));
  parameter KaplanHydro.Units.Time t_step = 3600 "Time of the step" annotation (Dialog(group="River"));
  parameter KaplanHydro.Units.Time T_rise = 60 "Rise time scale of the (smoothed) step" annotation (Dialog(group="River"));
  parameter Integer N = 8 "Cells of the reach (structural)" annotation (Evaluate=true, Dialog(group="Reach"));
  parameter KaplanHydro.Units.Length L = 15000 "Length of the reach" annotation (Dialog(group="Reach"));
  parameter KaplanHydro.Units.Length B = 80 "Width of the (rectangular) reach" annotation (Dialog(group="Reach"));
  parameter Real S0(unit="1") = 5e-4 "Bed slope of the reach" annotation (Dialog(group="Reach"));
  parameter KaplanHydro.Units.ManningCoefficient n_manning = 0.035 "Manning coefficient of the reach"
    annotation (Dialog(group="Reach"));
  parameter KaplanHydro.Units.Elevation z_bed_a = 100 "Bed of the reach below the upper plant"
    annotation (Dialog(group="Reach"));
  parameter KaplanHydro.Units.Elevation z_upper = 110 "Normal level of the upper pond" annotation (Dialog(group="Ponds"));
  final parameter Real k_feedforward(unit="1") = if use_feedforward then 1 else 0
    "Weight of the feedforward (a parameter binding, so that use_feedforward can be changed without a rebuild)";
  final parameter KaplanHydro.Units.Height h_normal = KaplanHydro.Functions.ManningNormalDepth(Q_base, B, n_manning, S0)
    "Normal depth of the reach at Q_base";
  final parameter KaplanHydro.Units.Elevation z_lower = z_bed_a - S0*L + h_normal
    "Normal level of the lower pond: the reach's normal depth at Q_base over its end, so that it starts in uniform flow";

  inner KaplanHydro.Environment environment
    annotation (Placement(transformation(extent={{-90,70},{-70,90}})));
  KaplanHydro.Components.Waterway.Reservoir upperPond(nPorts=1, z_port={101}, use_Q_in=true,
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=100, A_bottom=3e6, dA_dz=0,
    z_start=z_upper, z_overflow=115, z_empty=101) "Upper pond, 3 km2"
    annotation (Placement(transformation(extent={{-90,-10},{-70,10}})));
  KaplanHydro.Control.RunOfRiver.PondLevelController upperControl(z_normal=z_upper, Q_start=Q_base)
    "Upper plant: level PI with the measured inflow fed forward"
    annotation (Placement(transformation(extent={{-90,30},{-70,50}})));
  KaplanHydro.Components.Waterway.PlantDischarge upperPlant(z_port_a=101, z_port_b=reach.z_port_a,
    Q_turbine_max=500) "Upper plant: its tailwater is the head of the reach"
    annotation (Placement(transformation(extent={{-60,-10},{-40,10}})));
  KaplanHydro.Components.Waterway.OpenChannel reach(N=N, L=L, B=B, m_side=0, z_bed_a=z_bed_a, S0=S0,
    n_manning=n_manning, Q_start=Q_base, z_b_start=z_lower) "15 km of river between the plants"
    annotation (Placement(transformation(extent={{-30,-10},{-10,10}})));
  KaplanHydro.Components.Waterway.Reservoir lowerPond(nPorts=2, z_port={reach.z_port_b, 86},
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=85, A_bottom=2e6, dA_dz=0,
    z_start=z_lower, z_overflow=100, z_empty=86) "Lower pond, 2 km2"
    annotation (Placement(transformation(extent={{0,-10},{20,10}})));
  KaplanHydro.Control.RunOfRiver.ReleaseFeedforward feedforward(n_stages=4, L=L, B=B, S0=S0, n_manning=n_manning,
    Q_ref=Q_base, Q_start=Q_base) "The upper release delayed by the reach's travel time L/c_k"
    annotation (Placement(transformation(extent={{-30,30},{-10,50}})));
  KaplanHydro.Control.RunOfRiver.PondLevelController lowerControl(z_normal=z_lower, Q_start=Q_base)
    "Lower plant: level PI, fed the delayed upper release (or the base flow only)"
    annotation (Placement(transformation(extent={{20,30},{40,50}})));
  KaplanHydro.Components.Waterway.PlantDischarge lowerPlant(z_port_a=86, z_port_b=80, Q_turbine_max=500)
    annotation (Placement(transformation(extent={{40,-10},{60,10}})));
  KaplanHydro.Components.Waterway.TailwaterRating tailwater(nPorts=1, z_port={80}, z0=80, c=0.1, b=0.6)
    "River below the lower plant"
    annotation (Placement(transformation(extent={{70,-10},{90,10}})));

  KaplanHydro.Units.VolumeFlowRate Q_river "River inflow into the upper pond";
  KaplanHydro.Units.Volume V_in(start=0, fixed=true) "Volume the river has brought into the upper pond";
  KaplanHydro.Units.Volume V_out(start=0, fixed=true) "Volume the lower plant has released";
  KaplanHydro.Units.Volume V_stored "Water in the upper pond, the reach and the lower pond";
  KaplanHydro.Units.Height dz_lower "Deviation of the lower pond from its normal level";
  KaplanHydro.Units.Time T_feedforward "Mean delay of the feedforward, L/c_k (feedforward.T_travel, recorded)";

equation
  // A step smoothed over T_rise (tanh), flat at the start so that the cascade starts at rest without events.
  Q_river = Q_base + dQ*0.5*(1 + tanh((time - t_step)/T_rise));
  upperPond.Q_in = Q_river;
  upperControl.Q_in = Q_river;
  feedforward.Q_release = upperPlant.Q;
  lowerControl.Q_in = Q_base + k_feedforward*(feedforward.Q_ff - Q_base);
  der(V_in) = Q_river;
  der(V_out) = lowerPlant.Q;
  V_stored = upperPond.V + reach.V + lowerPond.V;
  dz_lower = lowerPond.z - z_lower;
  T_feedforward = feedforward.T_travel;
  connect(upperPond.level, upperControl.z)
    annotation (Line(points={{-69,6},{-63,6},{-63,24},{-96,24},{-96,44},{-92,44}}, color={0,0,127}));
  connect(upperControl.Q_out, upperPlant.Q_set)
    annotation (Line(points={{-69,40},{-50,40},{-50,12}}, color={0,0,127}));
  connect(upperPond.ports[1], upperPlant.port_a)
    annotation (Line(points={{-70,-4},{-66,-4},{-66,0},{-60,0}}, color={0,127,255}));
  connect(upperPlant.port_b, reach.port_a)
    annotation (Line(points={{-40,0},{-30,0}}, color={0,127,255}));
  connect(reach.port_b, lowerPond.ports[1])
    annotation (Line(points={{-10,0},{-4,0},{-4,-6},{20,-6}}, color={0,127,255}));
  connect(lowerPond.level, lowerControl.z)
    annotation (Line(points={{21,6},{27,6},{27,20},{14,20},{14,44},{18,44}}, color={0,0,127}));
  connect(lowerControl.Q_out, lowerPlant.Q_set)
    annotation (Line(points={{41,40},{50,40},{50,12}}, color={0,0,127}));
  connect(lowerPond.ports[2], lowerPlant.port_a)
    annotation (Line(points={{20,-2},{30,-2},{30,0},{40,0}}, color={0,127,255}));
  connect(lowerPlant.port_b, tailwater.ports[1])
    annotation (Line(points={{60,0},{64,0},{64,-4},{70,-4}}, color={0,127,255}));

  annotation (
    experiment(StopTime=43200, Interval=300, Tolerance=1e-06),
    Documentation(info="<html>
<p>Two run-of-river plants in a chain. The river brings Q_base = 300 m<sup>3</sup>/s into the upper pond
(3 km<sup>2</sup>, held at 110 m); at t_step = 1 h its inflow steps by dQ = 100 m<sup>3</sup>/s (smoothed over
T_rise = 60 s). The upper plant's level controller, which measures its inflow, passes the step on within its
ramp limit (0.1 m<sup>3</sup>/s per second): the step in the upper plant's release. The release runs down a
15 km <a href=\"modelica://KaplanHydro.Components.Waterway.OpenChannel\">OpenChannel</a> (8 cells, 80 m wide,
rectangular, S<sub>0</sub> = 0.5 &permil;, n = 0.035) into the lower pond (2 km<sup>2</sup>), whose plant releases into
a rating-curve tailwater. Each plant is a
<a href=\"modelica://KaplanHydro.Components.Waterway.PlantDischarge\">PlantDischarge</a> whose discharge a
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.PondLevelController\">PondLevelController</a> sets.</p>
<h4>With and without feedforward</h4>
<p>The lower plant does not measure its inflow (the reach's outflow is spread over the pond's length).
With <code>use_feedforward = true</code> its controller is given the upper plant's measured release delayed by
the reach's travel time, through
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.ReleaseFeedforward\">ReleaseFeedforward</a> (four equal lags,
mean delay L/c<sub>k</sub>: c<sub>k</sub> the kinematic celerity at Q_base, about 2.04 m/s, so L/c<sub>k</sub> &asymp; 2.04 h;
four stages match the diffusion wave's spread, n = L&middot;c<sub>k</sub>&middot;S<sub>0</sub>/q<sub>0</sub> &asymp; 4.1);
with <code>false</code> its inflow signal stays at Q_base and only the level feedback acts. One FMU serves both
runs (the Boolean is a parameter).</p>
<h4>Why each plant is a prescribed discharge</h4>
<p>What the chain passes on from plant to plant is discharge: the reach carries the upper plant's release, the lower
pond integrates the difference between what arrives and what its plant lets through, and the controllers act on the
plants' outflows. The time scales of that exchange are those of the reach and the ponds: the travel time
L/c<sub>k</sub> &asymp; 7350 s, the lower pond's level under a flow mismatch (100 m<sup>3</sup>/s on 2 km<sup>2</sup>
move it by 5 cm in 1000 s), and the outflow's ramp limit (the 100 m<sup>3</sup>/s step takes 1000 s at
r_ramp = 0.1 m<sup>3</sup>/s per second). A plant's units follow a discharge command within seconds: the library's
reference unit has a water starting time of 1.5 s (Tw of
<a href=\"modelica://KaplanHydro.Examples.GridConnectedHYGOV\">GridConnectedHYGOV</a>) and a gate servo time
constant of 1 s (T_servo of
<a href=\"modelica://KaplanHydro.Components.Turbines.KaplanTurbine\">KaplanTurbine</a>). Three orders of magnitude
apart, the units' dynamics pass the commanded
discharge on to the reach unchanged on the time scale of the study, and
<a href=\"modelica://KaplanHydro.Components.Waterway.PlantDischarge\">PlantDischarge</a>, whose discharge is the
controller's command, keeps what the reach and the ponds see: the release, its ramp, the capacity limit above which
the plant spills. How the discharge is shared among the units (dispatch, unit starts and stops, the hill chart)
changes the power and the energy (PlantDischarge takes a constant efficiency) but not the water passed on; the
head enters the power only. The abstraction also keeps the model small (no stiff unit states), which the year
study of <a href=\"modelica://KaplanHydro.Examples.ThreePlantCascadeYear\">ThreePlantCascadeYear</a> needs: about
a second of computing per simulated year.</p>
<p>It does not fit where the units' own dynamics reach the river: a unit trip or a load rejection (a discharge
change within seconds, faster than the controller's ramp limit, which sends a surge down the reach), start-up and
shut-down sequences, frequency control with its fast discharge changes, or the energy of a plant whose efficiency
varies much over its range. There a plant made of units belongs in place of the PlantDischarge, connected to the
same pond and tailwater ports.</p>
<h4>Start</h4>
<p>At rest: both ponds at their normal levels, the lower one at the reach's normal depth over its end, so
that the reach starts in uniform flow at Q_base (OpenChannel's steady start below z_lower).</p>
<h4>What to look at</h4>
<p><code>dz_lower</code>, the lower pond's deviation from its normal level, with and without feedforward;
<code>upperPlant.Q</code>, <code>reach.Q[N + 1]</code> (into the lower pond), <code>feedforward.Q_ff</code> and
<code>lowerPlant.Q</code>; <code>T_feedforward</code> is the delay used. Mass balance:
<code>V_stored</code> changes by <code>V_in</code> &minus; <code>V_out</code>.</p>
</html>"));
end CascadeOfTwoPlants;
