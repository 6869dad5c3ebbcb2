within KaplanHydro.Examples;
model SurgeTankOscillation
  "Mass oscillation: reservoir, rigid headrace tunnel, surge tank, elastic penstock to a valve that closes"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Units.Height H0 = 50 "Level of the reservoir above the tunnel"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Length L_tunnel = 2000 "Length of the headrace tunnel"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Area A_tunnel = 20 "Cross-sectional area of the tunnel"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Area A_shaft = 200 "Cross-sectional area of the surge shaft"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.VolumeFlowRate Q0 = 40 "Initial flow (2 m/s in the tunnel)"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Time T_c = 5 "Closure time of the valve"
    annotation (Dialog(group="Valve"));
  parameter KaplanHydro.Units.Time t_close = 10 "Time at which the valve starts to close"
    annotation (Dialog(group="Valve"));

  inner KaplanHydro.Environment environment
    annotation (Placement(transformation(extent={{-90,60},{-70,80}})));
  KaplanHydro.Components.Waterway.Dam dam(A=1e6, h_start=H0) "Reservoir (no inflow)"
    annotation (Placement(transformation(extent={{-90,0},{-70,20}})));
  KaplanHydro.Components.Waterway.Penstock tunnel(L=L_tunnel, A=A_tunnel, Cf=0, Q_start=Q0)
    "Headrace tunnel, rigid and frictionless"
    annotation (Placement(transformation(extent={{-60,-10},{-40,10}})));
  KaplanHydro.Components.Waterway.SurgeTank surgeTank(A_s=A_shaft, h_max=100, h_start=H0)
    annotation (Placement(transformation(extent={{-30,0},{-10,20}})));
  KaplanHydro.Components.Waterway.ElasticPenstock penstock(
    N=10, L=200, A=10, a=1000, Cf=0, H_a_start=H0, Q_start=Q0)
    "Penstock from the surge tank to the valve; 2L/a = 0.4 s, far below T_c"
    annotation (Placement(transformation(extent={{0,-10},{20,10}})));
  KaplanHydro.Components.Waterway.Valve valve(
    Q_nominal=Q0, dp_nominal=environment.rho*environment.g*H0,
    law=KaplanHydro.Types.ValveClosure.Linear, t_start=t_close, T_c=T_c)
    annotation (Placement(transformation(extent={{30,-10},{50,10}})));
  KaplanHydro.Components.Waterway.Tailwater tailwater
    annotation (Placement(transformation(extent={{60,-10},{80,10}})));

equation
  connect(dam.port_b, tunnel.port_a)
    annotation (Line(points={{-70,4},{-66,4},{-66,0},{-60,0}}, color={0,127,255}));
  connect(tunnel.port_b, surgeTank.port_a)
    annotation (Line(points={{-40,0},{-30,0},{-30,2}}, color={0,127,255}));
  connect(surgeTank.port_b, penstock.port_a)
    annotation (Line(points={{-10,2},{-10,0},{0,0}}, color={0,127,255}));
  connect(penstock.port_b, valve.port_a)
    annotation (Line(points={{20,0},{30,0}}, color={0,127,255}));
  connect(valve.port_b, tailwater.port)
    annotation (Line(points={{50,0},{60,0}}, color={0,127,255}));

  annotation (
    experiment(StopTime=600, Interval=0.1, Tolerance=1e-06),
    Documentation(info="<html>
<p>Mass oscillation between a reservoir and a surge tank. A frictionless rigid tunnel (L = 2000 m,
A<sub>t</sub> = 20 m<sup>2</sup>) carries Q0 = 40 m<sup>3</sup>/s (v0 = 2 m/s) from the reservoir
(H0 = 50 m) to a surge shaft (A<sub>s</sub> = 200 m<sup>2</sup>); a short elastic penstock leads on
to a valve, which closes linearly in T_c = 5 s from t = 10 s.</p>
<h4>Closed forms</h4>
<ul>
<li>Period T = 2&pi;&middot;sqrt(L&middot;A<sub>s</sub>/(g&middot;A<sub>t</sub>)) = 283.8 s; the reservoir's finite area
(10<sup>6</sup> m<sup>2</sup>) shortens it by the factor 1/sqrt(1 + A<sub>s</sub>/A<sub>r</sub>), 1 &minus; 1e-4.</li>
<li>Up-surge amplitude v0&middot;sqrt(L&middot;A<sub>t</sub>/(g&middot;A<sub>s</sub>)) = 9.04 m for a sudden stop;
the 5 s closure (T_c/T = 1/57) lowers it by the factor sin(&pi;T_c/T)/(&pi;T_c/T) for a linear flow
ramp, 1 &minus; 5e-4.</li>
</ul>
<p>2L/a of the penstock (0.4 s) is far below T_c, so its water hammer (about
2&rho;L&middot;v/T_c = 0.32 MPa, Michaud) stays small. tests/test_waterway.py checks the period and
amplitude and the mass balance of reservoir, penstock and shaft.</p>
</html>"));
end SurgeTankOscillation;
