within KaplanHydro.Examples;
model ThreePlantCascade
  "Three run-of-river plants in a chain joined by Muskingum-Cunge reaches, tailwaters from rating curves: energy and spill per plant"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Units.VolumeFlowRate Q_mean = 300 "Mean river discharge (the start's steady flow)"
    annotation (Dialog(group="River"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_capacity = 400 "Units' capacity of each plant"
    annotation (Dialog(group="Plants"));
  parameter KaplanHydro.Units.Efficiency eta = 0.88 "Plant efficiency, water to the grid" annotation (Dialog(group="Plants"));
  parameter Boolean use_Q_in = false "= true: the river inflow from the input Q_in (inflow scenarios)"
    annotation (Evaluate=true, Dialog(group="River"), choices(checkBox=true));
  parameter KaplanHydro.Units.VolumeFlowRate dQ_flood = 0
    "Without the input: rise of the river to the peak of a flood (0: a steady river at Q_mean)"
    annotation (Dialog(group="River", enable=not use_Q_in));
  parameter KaplanHydro.Units.Time t_peak = 86400 "Without the input: time of the flood's peak"
    annotation (Dialog(group="River", enable=not use_Q_in));

  inner KaplanHydro.Environment environment
    annotation (Placement(transformation(extent={{-90,70},{-70,90}})));
  KaplanHydro.Interfaces.RealInput Q_in(unit="m3/s", start=300) if use_Q_in "River inflow into the first pond [m3/s]"
    annotation (Placement(transformation(extent={{-140,-60},{-100,-20}})));

  KaplanHydro.Components.Waterway.Reservoir pond1(nPorts=1, z_port={101}, use_Q_in=true,
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=100, A_bottom=3e6, z_start=110,
    z_overflow=116, z_empty=101) "Pond of plant 1, 3 km2, normal level 110 m"
    annotation (Placement(transformation(extent={{-98,-8},{-82,8}})));
  KaplanHydro.Control.RunOfRiver.PondLevelController control1(z_normal=110, Q_start=Q_mean)
    annotation (Placement(transformation(extent={{-98,30},{-82,46}})));
  KaplanHydro.Components.Waterway.PlantDischarge plant1(z_port_a=101, z_port_b=97, Q_turbine_max=Q_capacity, eta=eta)
    annotation (Placement(transformation(extent={{-74,-8},{-58,8}})));
  KaplanHydro.Components.Waterway.TailwaterRating tail1(nPorts=1, z_port={97}, z0=98, c=0.1, b=0.6)
    "River below plant 1 (rating curve)" annotation (Placement(transformation(extent={{-74,-40},{-58,-24}})));
  KaplanHydro.Components.Waterway.MuskingumCunge reach1(N=5, L=20000, B=80, S0=5e-4, n_manning=0.035,
    Q_ref=Q_mean, Q_start=Q_mean) "20 km from plant 1 to pond 2"
    annotation (Placement(transformation(extent={{-50,-8},{-34,8}})));

  KaplanHydro.Components.Waterway.Reservoir pond2(nPorts=1, z_port={89}, use_Q_in=true,
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=88, A_bottom=2e6, z_start=98,
    z_overflow=104, z_empty=89) "Pond of plant 2, 2 km2, normal level 98 m"
    annotation (Placement(transformation(extent={{-26,-8},{-10,8}})));
  KaplanHydro.Control.RunOfRiver.PondLevelController control2(z_normal=98, Q_start=Q_mean)
    annotation (Placement(transformation(extent={{-26,30},{-10,46}})));
  KaplanHydro.Components.Waterway.PlantDischarge plant2(z_port_a=89, z_port_b=85, Q_turbine_max=Q_capacity, eta=eta)
    annotation (Placement(transformation(extent={{-2,-8},{14,8}})));
  KaplanHydro.Components.Waterway.TailwaterRating tail2(nPorts=1, z_port={85}, z0=86, c=0.1, b=0.6)
    "River below plant 2 (rating curve)" annotation (Placement(transformation(extent={{-2,-40},{14,-24}})));
  KaplanHydro.Components.Waterway.MuskingumCunge reach2(N=5, L=30000, B=80, S0=5e-4, n_manning=0.035,
    Q_ref=Q_mean, Q_start=Q_mean) "30 km from plant 2 to pond 3"
    annotation (Placement(transformation(extent={{22,-8},{38,8}})));

  KaplanHydro.Components.Waterway.Reservoir pond3(nPorts=1, z_port={77}, use_Q_in=true,
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=76, A_bottom=2.5e6, z_start=86,
    z_overflow=92, z_empty=77) "Pond of plant 3, 2.5 km2, normal level 86 m"
    annotation (Placement(transformation(extent={{46,-8},{62,8}})));
  KaplanHydro.Control.RunOfRiver.PondLevelController control3(z_normal=86, Q_start=Q_mean)
    annotation (Placement(transformation(extent={{46,30},{62,46}})));
  KaplanHydro.Components.Waterway.PlantDischarge plant3(z_port_a=77, z_port_b=73, Q_turbine_max=Q_capacity, eta=eta)
    annotation (Placement(transformation(extent={{70,-8},{86,8}})));
  KaplanHydro.Components.Waterway.TailwaterRating tail3(nPorts=1, z_port={73}, z0=74, c=0.1, b=0.6)
    "River below plant 3 (rating curve)" annotation (Placement(transformation(extent={{70,-40},{86,-24}})));

  KaplanHydro.Units.VolumeFlowRate Q_river "River inflow into pond 1";
  KaplanHydro.Units.Power P_total "Power of the three plants";
  Real E[3](each unit="J", each start=0, each fixed=true) "Energy of each plant since the start";
  KaplanHydro.Units.Volume V_spill[3](each start=0, each fixed=true) "Volume each plant has spilled";
  KaplanHydro.Units.Volume V_in(start=0, fixed=true) "Volume the river has brought into pond 1";
  KaplanHydro.Units.Volume V_out(start=0, fixed=true) "Volume plant 3 has released";
  KaplanHydro.Units.Volume V_stored "Water in the ponds and the reaches";

protected
  KaplanHydro.Interfaces.RealInput Q_river_internal(unit="m3/s") "River inflow from the input or the hydrograph"
    annotation (Placement(transformation(extent={{-136,-100},{-104,-68}})));

equation
  connect(Q_in, Q_river_internal)
    annotation (Line(points={{-120,-40},{-120,-84}}, color={0,0,127}));
  if not use_Q_in then
    // The gamma-shaped hydrograph of FloodWaveReach: flat at t = 0, so that the chain starts at rest.
    Q_river_internal = Q_mean + dQ_flood*(time/t_peak*exp(1 - time/t_peak))^4;
  end if;
  Q_river = Q_river_internal;
  pond1.Q_in = Q_river;
  control1.Q_in = Q_river;
  reach1.Q_in = plant1.Q;
  pond2.Q_in = reach1.Q_out;
  control2.Q_in = reach1.Q_out;
  reach2.Q_in = plant2.Q;
  pond3.Q_in = reach2.Q_out;
  control3.Q_in = reach2.Q_out;
  P_total = plant1.P + plant2.P + plant3.P;
  der(E[1]) = plant1.P;
  der(E[2]) = plant2.P;
  der(E[3]) = plant3.P;
  der(V_spill[1]) = plant1.Q_spill;
  der(V_spill[2]) = plant2.Q_spill;
  der(V_spill[3]) = plant3.Q_spill;
  der(V_in) = Q_river;
  der(V_out) = plant3.Q;
  V_stored = pond1.V + pond2.V + pond3.V + reach1.V + reach2.V;
  connect(pond1.level, control1.z)
    annotation (Line(points={{-81.2,4.8},{-77,4.8},{-77,20},{-104,20},{-104,41.2},{-99.6,41.2}}, color={0,0,127}));
  connect(control1.Q_out, plant1.Q_set)
    annotation (Line(points={{-81.2,38},{-66,38},{-66,9.6}}, color={0,0,127}));
  connect(pond1.ports[1], plant1.port_a)
    annotation (Line(points={{-82,-3.2},{-78,-3.2},{-78,0},{-74,0}}, color={0,127,255}));
  connect(plant1.port_b, tail1.ports[1])
    annotation (Line(points={{-58,0},{-53,0},{-53,-16},{-79,-16},{-79,-35.2},{-74,-35.2}}, color={0,127,255}));
  connect(pond2.level, control2.z)
    annotation (Line(points={{-9.2,4.8},{-5,4.8},{-5,20},{-32,20},{-32,41.2},{-27.6,41.2}}, color={0,0,127}));
  connect(control2.Q_out, plant2.Q_set)
    annotation (Line(points={{-9.2,38},{6,38},{6,9.6}}, color={0,0,127}));
  connect(pond2.ports[1], plant2.port_a)
    annotation (Line(points={{-10,-3.2},{-6,-3.2},{-6,0},{-2,0}}, color={0,127,255}));
  connect(plant2.port_b, tail2.ports[1])
    annotation (Line(points={{14,0},{19,0},{19,-16},{-7,-16},{-7,-35.2},{-2,-35.2}}, color={0,127,255}));
  connect(pond3.level, control3.z)
    annotation (Line(points={{62.8,4.8},{67,4.8},{67,20},{40,20},{40,41.2},{44.4,41.2}}, color={0,0,127}));
  connect(control3.Q_out, plant3.Q_set)
    annotation (Line(points={{62.8,38},{78,38},{78,9.6}}, color={0,0,127}));
  connect(pond3.ports[1], plant3.port_a)
    annotation (Line(points={{62,-3.2},{66,-3.2},{66,0},{70,0}}, color={0,127,255}));
  connect(plant3.port_b, tail3.ports[1])
    annotation (Line(points={{86,0},{91,0},{91,-16},{65,-16},{65,-35.2},{70,-35.2}}, color={0,127,255}));

  annotation (
    experiment(StopTime=864000, Interval=3600, Tolerance=1e-06),
    Documentation(info="<html>
<p>A chain of three run-of-river plants: the river inflow enters pond 1 (with <code>use_Q_in = true</code> from the
input <code>Q_in</code>, as in <a href=\"modelica://KaplanHydro.Examples.ThreePlantCascadeYear\">ThreePlantCascadeYear</a>;
otherwise Q_mean plus, when dQ_flood &gt; 0, the gamma-shaped flood of
<a href=\"modelica://KaplanHydro.Examples.FloodWaveReach\">FloodWaveReach</a> peaking at t_peak); each plant
is a <a href=\"modelica://KaplanHydro.Components.Waterway.PlantDischarge\">PlantDischarge</a> whose discharge its
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.PondLevelController\">PondLevelController</a> sets (measured
inflow fed forward), into a tailwater given by a rating curve
(<a href=\"modelica://KaplanHydro.Components.Waterway.TailwaterRating\">TailwaterRating</a>,
z = z<sub>0</sub> + 0.1&middot;Q<sup>0.6</sup>, 1 m above the next pond's bottom at zero flow). The release of plants 1 and 2 is
routed to the next pond by <a href=\"modelica://KaplanHydro.Components.Waterway.MuskingumCunge\">MuskingumCunge</a>
reaches of 20 and 30 km (80 m wide, S<sub>0</sub> = 0.5 &permil;, n = 0.035, five sub-reaches each), which give no
level: that is why the tailwaters come from rating curves.</p>
<p>Ponds of 3, 2 and 2.5 km<sup>2</sup> at 110, 98 and 86 m; gross heads of about 9 m at the mean flow of
300 m<sup>3</sup>/s; each plant's units pass up to Q_capacity = 400 m<sup>3</sup>/s at the efficiency eta = 0.88,
the rest is spilled (PlantDischarge's <code>Q_spill</code>).</p>
<h4>Outputs</h4>
<p><code>plant<i>i</i>.P</code> and <code>plant<i>i</i>.Q_spill</code>, and their integrals since the start, <code>E[i]</code>
[J] and <code>V_spill[i]</code> [m<sup>3</sup>]; <code>V_stored</code> changes by <code>V_in</code> &minus; <code>V_out</code>.</p>
<h4>Start</h4>
<p>At rest at Q_mean = 300 m<sup>3</sup>/s (the input's start value): every pond at its normal level, the reaches in
steady flow. At the defaults (dQ_flood = 0) nothing moves: the model is the native twin of ThreePlantCascadeYear
left undriven (the FMU checks compare the two). Set dQ_flood = 400 m<sup>3</sup>/s for a flood above the units'
capacity: the plants spill in turn, each later and a little less than the one above it.</p>
</html>"));
end ThreePlantCascade;
