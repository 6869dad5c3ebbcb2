within KaplanHydro.Examples;
model TailwaterEffect
  "One Kaplan unit swept across its flow range, with a fixed tailwater and with a tailwater rating curve side by side: net head, power, efficiency, cavitation margin"
  extends KaplanHydro.Icons.Example;

  parameter KaplanHydro.Units.Elevation z_pond = 100 "Pond level (held: a very large pond)"
    annotation (Dialog(group="Plant"));
  parameter KaplanHydro.Units.Elevation z0 = 78 "Rating curve: river level at zero discharge"
    annotation (Dialog(group="Tailwater"));
  parameter Real c = 0.25 "Rating curve: coefficient of z0 + c*Q^b [m/(m3/s)^b]" annotation (Dialog(group="Tailwater"));
  parameter Real b(unit="1") = 0.5 "Rating curve: exponent" annotation (Dialog(group="Tailwater"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_ref = 166.37
    "Discharge at which the fixed tailwater equals the rating curve (the unit's rated flow)"
    annotation (Dialog(group="Tailwater"));
  final parameter KaplanHydro.Units.Elevation z_fixed = z0 + c*Q_ref^b "Level of the fixed tailwater";
  parameter KaplanHydro.Units.VolumeFlowRate Q_start = 55 "Flow set-point at the start of the sweep"
    annotation (Dialog(group="Sweep"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_end = 200
    "Flow set-point at the end of the sweep (above the unit's limit: the unit then runs at its limit)"
    annotation (Dialog(group="Sweep"));
  parameter KaplanHydro.Units.Time t_sweep = 300 "Start of the sweep" annotation (Dialog(group="Sweep"));
  parameter KaplanHydro.Units.Time T_sweep = 3000 "Duration of the sweep" annotation (Dialog(group="Sweep"));

  inner KaplanHydro.Environment environment
    annotation (Placement(transformation(extent={{-90,70},{-70,90}})));
  KaplanHydro.Components.Waterway.Reservoir pond(nPorts=2, z_port={90, 90},
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=80, A_bottom=1e12, z_start=z_pond,
    z_overflow=z_pond + 20) "Pond shared by both units"
    annotation (Placement(transformation(extent={{-80,-10},{-60,10}})));
  KaplanHydro.Components.Powerhouse.KaplanUnit unitFixed(z_intake=90, z_ref=77, z_out=74, state_start=2)
    "The unit discharging into the fixed tailwater"
    annotation (Placement(transformation(extent={{-10,20},{10,40}})));
  KaplanHydro.Components.Powerhouse.KaplanUnit unitRated(z_intake=90, z_ref=77, z_out=74, state_start=2)
    "The unit discharging into the rated river"
    annotation (Placement(transformation(extent={{-10,-40},{10,-20}})));
  KaplanHydro.Components.Waterway.TailwaterRating riverFixed(z0=z_fixed, c=0, z_port={74})
    "Tailwater at a fixed level" annotation (Placement(transformation(extent={{60,20},{80,40}})));
  KaplanHydro.Components.Waterway.TailwaterRating riverRated(z0=z0, c=c, b=b, z_port={74})
    "Tailwater on the rating curve" annotation (Placement(transformation(extent={{60,-40},{80,-20}})));
  KaplanHydro.Control.Ramp sweep(height=Q_end - Q_start, duration=T_sweep, offset=Q_start, startTime=t_sweep)
    "Flow set-point of both units" annotation (Placement(transformation(extent={{-60,60},{-40,80}})));

  KaplanHydro.Units.Height H_fixed "Net head with the fixed tailwater";
  KaplanHydro.Units.Height H_rated "Net head with the rating curve";
  KaplanHydro.Units.Power P_fixed "Power with the fixed tailwater";
  KaplanHydro.Units.Power P_rated "Power with the rating curve";
  Real eta_fixed(unit="1") "Efficiency with the fixed tailwater";
  Real eta_rated(unit="1") "Efficiency with the rating curve";
  Real sigma_fixed(unit="1") "Cavitation margin (plant sigma minus critical sigma) with the fixed tailwater";
  Real sigma_rated(unit="1") "Cavitation margin with the rating curve";
  KaplanHydro.Units.VolumeFlowRate Q_fixed "Flow of the unit on the fixed tailwater";
  KaplanHydro.Units.VolumeFlowRate Q_rated "Flow of the unit on the rating curve";

equation
  connect(pond.ports[1], unitFixed.port_a) annotation (Line(points={{-60,-4},{-40,-4},{-40,30},{-10,30}}, color={0,127,255}));
  connect(pond.ports[2], unitRated.port_a) annotation (Line(points={{-60,-4},{-40,-4},{-40,-30},{-10,-30}}, color={0,127,255}));
  connect(unitFixed.port_b, riverFixed.ports[1]) annotation (Line(points={{10,30},{40,30},{40,28},{60,28}}, color={0,127,255}));
  connect(unitRated.port_b, riverRated.ports[1]) annotation (Line(points={{10,-30},{40,-30},{40,-32},{60,-32}}, color={0,127,255}));
  connect(sweep.y, unitFixed.Q_set) annotation (Line(points={{-39,70},{-6,70},{-6,42}}, color={0,0,127}));
  connect(sweep.y, unitRated.Q_set) annotation (Line(points={{-39,70},{-20,70},{-20,-10},{-6,-10},{-6,-18}}, color={0,0,127}));
  unitFixed.run = 1;
  unitRated.run = 1;
  unitFixed.trip = 0;
  unitRated.trip = 0;
  H_fixed = unitFixed.H_net;
  H_rated = unitRated.H_net;
  P_fixed = unitFixed.P_out;
  P_rated = unitRated.P_out;
  eta_fixed = unitFixed.turbine.eta;
  eta_rated = unitRated.turbine.eta;
  sigma_fixed = unitFixed.sigma_margin;
  sigma_rated = unitRated.sigma_margin;
  Q_fixed = unitFixed.Q;
  Q_rated = unitRated.Q;

  annotation (
    experiment(StopTime=3600, Interval=30, Tolerance=1e-06),
    Documentation(info="<html>
<p>How much the river below a run-of-river plant takes from its head. Two identical reference Kaplan units
(<a href=\"modelica://KaplanHydro.Components.Powerhouse.KaplanUnit\">KaplanUnit</a>, generating from the start) draw
from one very large pond held at z_pond = 100 m and follow the same flow set-point, a ramp from 55 m<sup>3</sup>/s
(just above the unit's minimum flow of 0.3&middot;Q<sub>r</sub>) to 200 m<sup>3</sup>/s (above its limit, where it runs at
the smaller of the gate-open flow and the generator rating) over 3000 s. One discharges into a tailwater at a fixed
level, the other into a river whose level follows the rating curve z = z0 + c&middot;Q<sup>b</sup>
(<a href=\"modelica://KaplanHydro.Components.Waterway.TailwaterRating\">TailwaterRating</a>, 78 m + 0.25&middot;Q<sup>0.5</sup>).
The fixed level is the rating curve's level at the unit's rated flow Q_ref = 166.37 m<sup>3</sup>/s (81.22 m), so
the two units have the same net head there: below it the rated river is lower (more head), above it higher (less
head).</p>
<h4>What to look at</h4>
<p><code>H_fixed</code>, <code>H_rated</code> (net head, IEC 60041), <code>P_fixed</code>, <code>P_rated</code>,
<code>eta_fixed</code>, <code>eta_rated</code> and the cavitation margins <code>sigma_fixed</code>, <code>sigma_rated</code>
against <code>Q_fixed</code>, <code>Q_rated</code>. The flow loop of each unit (time constant 20 s) follows the slow
ramp closely, so the sweep is a sequence of near-steady operating points; a steady point at one discharge is
obtained by setting Q_start = Q_end.</p>
</html>"));
end TailwaterEffect;
