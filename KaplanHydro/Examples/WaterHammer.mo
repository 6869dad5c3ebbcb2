within KaplanHydro.Examples;
model WaterHammer "Water hammer: reservoir, frictionless elastic pipe and a valve closing faster than 2L/a (Joukowsky)"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Units.Height H0 = 300 "Static head of the reservoir above the valve"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Length L = 600 "Length of the pipe"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Area A_pipe = 1 "Cross-sectional area of the pipe"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Velocity a = 1000 "Wave speed"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Velocity v0 = 2 "Initial water velocity"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Time T_c = 0.3 "Closure time of the valve, 0.25*2L/a"
    annotation (Dialog(group="Valve"));
  parameter KaplanHydro.Units.Time t_close = 0.1 "Time at which the valve starts to close"
    annotation (Dialog(group="Valve"));

  inner KaplanHydro.Environment environment
    annotation (Placement(transformation(extent={{-90,60},{-70,80}})));
  KaplanHydro.Components.Waterway.Dam dam(A=1e9, h_start=H0) "Reservoir so large that its level stays constant"
    annotation (Placement(transformation(extent={{-70,0},{-50,20}})));
  KaplanHydro.Components.Waterway.ElasticPenstock penstock(
    N=20, L=L, A=A_pipe, a=a, Cf=0, H_a_start=H0, Q_start=v0*A_pipe)
    annotation (Placement(transformation(extent={{-30,-10},{-10,10}})));
  KaplanHydro.Components.Waterway.Valve valve(
    Q_nominal=v0*A_pipe, dp_nominal=environment.rho*environment.g*H0,
    law=KaplanHydro.Types.ValveClosure.Linear, t_start=t_close, T_c=T_c)
    annotation (Placement(transformation(extent={{10,-10},{30,10}})));
  KaplanHydro.Components.Waterway.Tailwater tailwater
    annotation (Placement(transformation(extent={{50,-10},{70,10}})));

equation
  connect(dam.port_b, penstock.port_a)
    annotation (Line(points={{-50,4},{-40,4},{-40,0},{-30,0}}, color={0,127,255}));
  connect(penstock.port_b, valve.port_a)
    annotation (Line(points={{-10,0},{10,0}}, color={0,127,255}));
  connect(valve.port_b, tailwater.port)
    annotation (Line(points={{30,0},{50,0}}, color={0,127,255}));

  annotation (
    experiment(StopTime=10, Interval=0.005, Tolerance=1e-06),
    Documentation(info="<html>
<p>The classical water-hammer bench: a reservoir with the static head H0 = 300 m feeds a frictionless
elastic pipe (L = 600 m, a = 1000 m/s) that ends at a valve; the water flows at v0 = 2 m/s. At
t = 0.1 s the valve closes linearly in T_c = 0.3 s = 0.25&middot;2L/a, faster than a wave needs to
travel to the reservoir and back.</p>
<h4>Closed forms</h4>
<ul>
<li>Joukowsky: the pressure at the valve rises by &rho;&middot;a&middot;v0 = 2.0 MPa (204 m of head),
well above the down-surge's vapour limit (300 m &minus; 204 m &gt; 0).</li>
<li>The rise stays for 2L/a = 1.2 s, until the relief wave reflected at the reservoir returns; the pressure
then swings to H0 &minus; &rho;av0/(&rho;g) and back with the period 4L/a = 2.4 s.</li>
</ul>
<p>The dam has no inflow; its area (10<sup>9</sup> m<sup>2</sup>) keeps the level constant over the 10 s run.
tests/test_waterway.py checks these values.</p>
</html>"));
end WaterHammer;
