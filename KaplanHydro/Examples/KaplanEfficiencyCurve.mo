within KaplanHydro.Examples;
model KaplanEfficiencyCurve "Steady efficiency against flow at rated head and speed: on-cam Kaplan, fixed-blade propeller, fixed gate"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Data.ReferenceKaplanUnit unit "Rated data of the unit" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.HillChart chart "Hill chart of the runner" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Data.CamTable cam "Cam of the unit" annotation (Dialog(group="Unit"));
  parameter KaplanHydro.Units.Time T_sweep = 100 "Duration of each of the three sweeps" annotation (Dialog(group="Sweeps"));
  parameter Real y_low = 0.15 "Gate opening at the start of the gate sweeps" annotation (Dialog(group="Sweeps"));
  parameter Real b_propeller = 0.8378
    "Fixed blade opening of the propeller: the on-cam setting at rated flow (kaplantools.turbine.performance)"
    annotation (Dialog(group="Sweeps"));
  parameter Real y_fixed = 0.7 "Gate opening of the blade sweep" annotation (Dialog(group="Sweeps"));

  inner KaplanHydro.Environment environment annotation (Placement(transformation(extent={{-100,80},{-80,100}})));
  KaplanHydro.Components.Waterway.WaterSource source(Q_fixed=unit.Q_r) "River inflow"
    annotation (Placement(transformation(extent={{-100,0},{-80,20}})));
  KaplanHydro.Components.Waterway.Dam dam(A=1e9, h_start=unit.H_r) "Head pond large enough to hold the head at H_r"
    annotation (Placement(transformation(extent={{-70,0},{-50,20}})));
  KaplanHydro.Components.Turbines.HillChartKaplanTurbine turbine(D=unit.D, chart=chart, Q(start=30))
    "Runner; the start value of the flow (near the first sweep's 30 m3/s) starts the solver for Q from the head"
    annotation (Placement(transformation(extent={{-20,-10},{0,10}})));
  KaplanHydro.Components.Waterway.Tailwater tailwater annotation (Placement(transformation(extent={{20,-10},{40,10}})));
  KaplanHydro.Components.Mechanics.TurbineInertia inertia(J=unit.J, Km=0, fix_w_start=true, w_start=unit.w_r)
    annotation (Placement(transformation(extent={{-20,-50},{0,-30}})));
  KaplanHydro.Components.Mechanics.GridGenerator generator(w_sync=unit.w_r, k_sync=1.5e8)
    "Very stiff grid: 0.1 % speed rise at rated torque" annotation (Placement(transformation(extent={{20,-50},{40,-30}})));
  KaplanHydro.Components.Turbines.Combinator combinator(cam=cam) annotation (Placement(transformation(extent={{-60,40},{-40,60}})));
  Real sweep "1: on-cam Kaplan, 2: propeller, 3: fixed gate with the blades swept (a Real: the FMU route takes continuous models)";
  Real s "Position within the current sweep, 0 to 1";
  Real Q_relative(unit="1") "Flow relative to the rated flow";

equation
  connect(source.port, dam.port_a) annotation (Line(points={{-80,10},{-76,10},{-76,14},{-70,14}}, color={0,127,255}));
  connect(dam.port_b, turbine.port_a) annotation (Line(points={{-50,4},{-36,4},{-36,0},{-20,0}}, color={0,127,255}));
  connect(turbine.port_b, tailwater.port) annotation (Line(points={{0,0},{20,0}}, color={0,127,255}));
  connect(turbine.flange, inertia.flange_a) annotation (Line(points={{-10,-10},{-10,-20},{-26,-20},{-26,-40},{-20,-40}}));
  connect(inertia.flange_b, generator.flange) annotation (Line(points={{0,-40},{20,-40}}));
  sweep = if time < T_sweep then 1 elseif time < 2*T_sweep then 2 else 3;
  s = min(max((time - (sweep - 1)*T_sweep)/T_sweep, 0), 1);
  combinator.gate = turbine.y_in;
  combinator.head = turbine.H_net;
  turbine.y_in = if sweep < 2.5 then y_low + (1 - y_low)*s else y_fixed;
  turbine.b_in = if sweep < 1.5 then combinator.blade elseif sweep < 2.5 then b_propeller else s;
  Q_relative = turbine.Q/unit.Q_r;

  annotation (
    experiment(StopTime=300, Interval=0.5, Tolerance=1e-06),
    Documentation(info="<html>
<p>The flat efficiency curve of a double-regulated Kaplan unit against the peaked curve of a
fixed-blade propeller (thesis Fig. 1.2 shows the same comparison against a Francis unit), for the
<a href=\"modelica://KaplanHydro.Data.ReferenceKaplanUnit\">reference unit</a> with the default
<a href=\"modelica://KaplanHydro.Data.HillChart\">hill chart</a> at rated head (20 m) and grid speed.
Three quasi-static sweeps of T_sweep = 100 s each (the rotor settles in milliseconds on the stiff
grid, and there is no water column, so every instant is a steady state):</p>
<ol>
<li>0&ndash;100 s, on-cam Kaplan: the gate opens from 0.15 to 1 and the blades follow the
<a href=\"modelica://KaplanHydro.Components.Turbines.Combinator\">cam</a>;</li>
<li>100&ndash;200 s, propeller: the same gate sweep with the blades fixed at b = 0.8378, the on-cam
setting at rated flow;</li>
<li>200&ndash;300 s, fixed gate 0.7 with the blades swept from 0 to 1.</li>
</ol>
<p>Plot <code>turbine.eta</code> against <code>Q_relative</code> for each value of <code>sweep</code>. From the
chart (<code>kaplantools.turbine.performance</code>): on-cam 0.902, 0.916, 0.926, 0.918 and propeller
0.503, 0.709, 0.846, 0.918 at 30, 50, 70, 100 % of the rated flow; on-cam peak 0.926.</p>
</html>"));
end KaplanEfficiencyCurve;
