within KaplanHydro.Control.RunOfRiver;
block Dispatcher "Units in service and their flows for the best total efficiency at the current net head, with hysteresis and a minimum time between changes"
  parameter Integer n_units = 3 "Number of units" annotation (Evaluate=true, Dialog(group="Units"));
  parameter KaplanHydro.Data.OnCamEfficiency efficiency "On-cam efficiency of a unit" annotation (Dialog(group="Units"));
  parameter KaplanHydro.Units.Length D = 4.7 "Runner diameter" annotation (Dialog(group="Units"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_min = 0.3*166.37 "Smallest flow of a unit in service"
    annotation (Dialog(group="Units"));
  parameter KaplanHydro.Units.Time T_sample = 60 "Interval between dispatch decisions" annotation (Dialog(group="Dispatch"));
  parameter KaplanHydro.Units.Time T_min = 1800 "Minimum time between two changes of the number of units"
    annotation (Dialog(group="Dispatch"));
  parameter Real d_eta(unit="1") = 0.005 "Efficiency gain that justifies a change (hysteresis)" annotation (Dialog(group="Dispatch"));
  parameter Integer n_split = 8 "Candidate flows of the odd unit per unit count on the coarse grid (see BestSplit)"
    annotation (Evaluate=true, Dialog(tab="Advanced"));
  parameter Integer n_refine = 3 "Refinement steps about the best candidate of the grid (see BestSplit)"
    annotation (Evaluate=true, Dialog(tab="Advanced"));
  parameter Integer k_start = 0 "Units in service at the start" annotation (Dialog(tab="Initialization"));

  KaplanHydro.Interfaces.RealInput Q_units(unit="m3/s") "Flow the units are to pass [m3/s]"
    annotation (Placement(transformation(extent={{-140,40},{-100,80}})));
  KaplanHydro.Interfaces.RealInput H_net(unit="m") "Net head [m]"
    annotation (Placement(transformation(extent={{-140,0},{-100,40}})));
  KaplanHydro.Interfaces.RealInput Q_max(unit="m3/s") "Largest flow of a unit at the current head [m3/s]"
    annotation (Placement(transformation(extent={{-140,-40},{-100,0}})));
  KaplanHydro.Interfaces.RealInput available[n_units](each unit="1") "1 for each unit that can run (not tripped)"
    annotation (Placement(transformation(extent={{-140,-80},{-100,-40}})));
  KaplanHydro.Interfaces.RealOutput run[n_units](each unit="1") "Run command of each unit"
    annotation (Placement(transformation(extent={{100,30},{120,50}})));
  KaplanHydro.Interfaces.RealOutput Q_set[n_units](each unit="m3/s") "Flow set-point of each unit [m3/s]"
    annotation (Placement(transformation(extent={{100,-50},{120,-30}})));

  discrete Integer k(start=k_start, fixed=true) "Units in service (commanded)";
  discrete Real f(start=if k_start > 0 then 1/k_start else 1, fixed=true) "Share of the flow of the last unit in service";
  discrete KaplanHydro.Units.Time t_change(start=-1e9, fixed=true) "Time of the last change of k";

equation
  assert(T_sample > 0 and T_min >= 0 and d_eta >= 0, "Dispatcher " + getInstanceName() + ": T_sample = "
    + String(T_sample) + " s must be positive, T_min and d_eta not negative");
  assert(k_start >= 0 and k_start <= n_units, "Dispatcher " + getInstanceName() + ": k_start = " + String(k_start)
    + " must lie in [0, n_units]");

  when sample(T_sample, T_sample) then
    k = if time - pre(t_change) >= T_min then KaplanHydro.Control.RunOfRiver.NextUnitCount(Q_units, H_net, available,
      pre(k), Q_min, Q_max, d_eta, D, efficiency.Q11, efficiency.head, efficiency.eta, n_split, n_refine) else pre(k);
    f = if k >= 1 then KaplanHydro.Control.RunOfRiver.BestSplit(Q_units, H_net, k, Q_min, Q_max, D, efficiency.Q11,
      efficiency.head, efficiency.eta, n_split, true, n_refine) else 1;
    t_change = if k <> pre(k) then time else pre(t_change);
  end when;
  run = KaplanHydro.Control.RunOfRiver.UnitCommands(available, k, f, Q_units, false);
  Q_set = KaplanHydro.Control.RunOfRiver.UnitCommands(available, k, f, Q_units, true);

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={
        Rectangle(extent={{-100,-100},{100,100}}, lineColor={0,0,127}, fillColor={255,255,255}, fillPattern=FillPattern.Solid),
        Text(extent={{-80,40},{80,-40}}, textString="n, Q/n", textColor={0,0,127}),
        Text(extent={{-150,150},{150,110}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Every T_sample the dispatcher decides the number k of units in service with
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.NextUnitCount\">NextUnitCount</a> from the flow the units are
to pass, the net head and the units' flow limits, with the on-cam efficiency table
<a href=\"modelica://KaplanHydro.Data.OnCamEfficiency\">OnCamEfficiency</a>: the count of the best total
efficiency, kept unless another is better by d_eta (hysteresis) or the current one is infeasible. k changes at most
once per T_min (also when the flow leaves the current count's range; the spillway takes the excess meanwhile, and a
surplus of the units below their minimum flow shows in the pond level, which the level controller corrects), so no
unit starts or stops twice within T_min.</p>
<p>The k units in service are the first k available ones (index order); a unit that trips is no longer available
and the next one is started in its place without a decision. The last unit in service gets f&middot;Q_units, the others
(1 &minus; f)/(k &minus; 1)&middot;Q_units each (f from the decision, equal split f = 1/k in most cases); the units themselves
hold their set-points within their limits. Between decisions the count is kept and the split follows the flow.</p>
<p>Decision: the commands of the units are computed by the function
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.UnitCommands\">UnitCommands</a> from the decision (k, f)
and <code>available</code>, not by equations over an Integer array of the units' positions. Such an array assigned
in equations is a discrete array variable, which the project's FMU route does not take element by element, and a
Real array in its place turns the comparisons with the sampled k into a family of zero-crossing functions that
rumoca's native simulator refuses (\"clocked structured root families are not continuously monitored\"). Inside a
function the comparisons are plain evaluations; <code>available</code> changes only at the units' own events, so
no crossing is lost. The decisions (<code>k</code>, <code>f</code>, <code>t_change</code>) are scalars, and every
back end of the library takes the block.</p>
<p><code>n_split</code> is the number of candidate splits per count on the coarse grid and <code>n_refine</code>
the refinement steps about the best of them (BestSplit). The FMU route inlines the efficiency search
symbolically, so its build time grows with the candidates' number: the full grid of 40 (n_refine = 0, the
search before this default) did not build within 10 min on this 2-core machine under load; the default grid of
8 with three refinement steps is as close to an exhaustive search (the dispatch test checks both) and a
three-unit dispatcher bench built in 84 s at a load average of 40.</p>
</html>"));
end Dispatcher;
