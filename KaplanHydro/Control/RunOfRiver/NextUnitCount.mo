within KaplanHydro.Control.RunOfRiver;
function NextUnitCount "Number of units in service and their split for the best total on-cam efficiency, with hysteresis against the current number"
  input KaplanHydro.Units.VolumeFlowRate Q "Flow the units are to pass";
  input KaplanHydro.Units.Height H "Net head";
  input Real available[:] "1 for each unit that can run, 0 for one that cannot";
  input Integer k_current "Units in service now";
  input KaplanHydro.Units.VolumeFlowRate Q_min "Smallest flow of a unit in service";
  input KaplanHydro.Units.VolumeFlowRate Q_max "Largest flow of a unit at the head H";
  input Real d_eta "Efficiency gain that justifies a change [1]";
  input KaplanHydro.Units.Length D "Runner diameter";
  input Real Q11[:] "Unit discharge nodes of the efficiency table";
  input Real head[:] "Head nodes of the efficiency table";
  input Real eta[size(Q11, 1), size(head, 1)] "On-cam efficiency table";
  input Integer n_split = 40 "Candidate flows of the last unit between Q_min and the equal share";
  input Integer n_refine = 0 "Refinement steps about the best candidate of each count (see BestSplit)";
  output Integer k "Units to have in service";
protected
  Integer n_avail "Units that can run";
  Integer k_best "Best feasible number (0 if none)";
  Real eta_best "Efficiency of k_best";
  Real eta_current "Best efficiency with k_current units, -1 if infeasible";
  Real eta_j "Best efficiency with j units";
algorithm
  n_avail := 0;
  for i in 1:size(available, 1) loop
    if available[i] > 0.5 then
      n_avail := n_avail + 1;
    end if;
  end for;
  k_best := 0;
  eta_best := -1;
  eta_current := -1;
  for j in 1:size(available, 1) loop
    eta_j := if j <= n_avail then KaplanHydro.Control.RunOfRiver.BestSplit(Q, H, j, Q_min, Q_max, D, Q11, head, eta,
      n_split, false, n_refine) else -1;
    if eta_j > eta_best then
      eta_best := eta_j;
      k_best := j;
    end if;
    if j == k_current then
      eta_current := eta_j;
    end if;
  end for;
  if k_best == 0 then
    // Nothing feasible: below one unit's minimum no unit, above all units' maximum all of them, equally.
    k_best := if Q < Q_min then 0 else n_avail;
  end if;
  k := if k_current >= 1 and eta_current >= 0 and eta_best < eta_current + d_eta then k_current else k_best;
  annotation (Documentation(info="<html>
<p>For j = 1 &hellip; (units available) units the candidate splits give the last unit q<sub>last</sub> =
Q_min + (m/n_split)(Q/j &minus; Q_min), m = 0 &hellip; n_split (m = n_split is the equal split), and the other j &minus; 1
units (Q &minus; q<sub>last</sub>)/(j &minus; 1) each; a split is feasible when every flow lies in [Q_min, Q_max]. Its plant
efficiency is &Sigma;&eta;(q<sub>i</sub>, H)q<sub>i</sub>/Q (one head for all units) with the on-cam efficiency table. The best
feasible count wins unless the current count is feasible and within <code>d_eta</code> of it (hysteresis). With
nothing feasible: no unit below one unit's minimum flow, all available units above their total capacity
(the spillway takes the rest). The split of a count comes from
<a href=\"modelica://KaplanHydro.Control.RunOfRiver.BestSplit\">BestSplit</a>.</p>
<p>Decision: why not only the equal split. Near a unit's minimum flow the efficiency is not concave in the flow, and
just above one unit's capacity the equal split of two units (each at about 50 %) loses up to 0.2 percentage points
against one unit near its best point and one at its minimum; the one-odd-unit family covers that case. The test of
<code>Dispatcher</code> compares the result with an exhaustive search over all splits.</p>
</html>"));
end NextUnitCount;
