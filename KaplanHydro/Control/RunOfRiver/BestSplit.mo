within KaplanHydro.Control.RunOfRiver;
function BestSplit "Best split of a flow among j identical units (one odd unit, the others equal): its plant efficiency or the odd unit's share"
  input KaplanHydro.Units.VolumeFlowRate Q "Flow the units are to pass";
  input KaplanHydro.Units.Height H "Net head";
  input Integer j "Number of units in service";
  input KaplanHydro.Units.VolumeFlowRate Q_min "Smallest flow of a unit in service";
  input KaplanHydro.Units.VolumeFlowRate Q_max "Largest flow of a unit at the head H";
  input KaplanHydro.Units.Length D "Runner diameter";
  input Real Q11[:] "Unit discharge nodes of the efficiency table";
  input Real head[:] "Head nodes of the efficiency table";
  input Real eta[size(Q11, 1), size(head, 1)] "On-cam efficiency table";
  input Integer n_split = 40 "Candidate flows of the last unit between Q_min and the equal share";
  input Boolean share = false "= true: return the last unit's share of Q; false: the plant efficiency (-1 if infeasible)";
  input Integer n_refine = 0 "Refinement steps about the best candidate of the grid (each halves the step, two candidates)";
  output Real r "Plant efficiency of the best split, or the last unit's share of Q";
protected
  Real w_head[size(head, 1)] = KaplanHydro.Functions.LinearWeights(H, head) "Weights of the head nodes at H";
  Real c[size(Q11, 1)] = eta*w_head "On-cam efficiency at the head H at the unit discharge nodes (the bilinear table's column at H)";
  Real q_centre "Centre of the current refinement pair";
  Real q_lo "Smallest flow of the last unit (Q_min)";
  Real q_hi "Largest flow of the last unit (the equal share)";
  Real h "Step between candidates of the last unit's flow";
  Real best "Best efficiency so far";
  Real f_best "Share of the last unit at the best split";
  Real q_last "Flow of the last unit";
  Real q_other "Flow of each other unit";
  Real e "Efficiency of a candidate";
  Real x "Unit discharge factor 1/(D^2*sqrt(H))";
algorithm
  x := 1/(D^2*sqrt(max(H, 0.1)));
  best := -1;
  f_best := 1/max(j, 1);
  q_lo := Q_min;
  q_hi := Q/max(j, 1);
  h := (q_hi - q_lo)/n_split;
  q_centre := q_hi;
  for m in 0:n_split + 2*n_refine loop
    // m <= n_split: the grid (m = n_split is the equal split); then n_refine pairs at half the previous step on
    // either side of the best candidate so far.
    // Refinement candidate r = m - n_split: pair (r + 1)/2 rounded down, below the centre for odd r, above for even r
    // (written with (-1)^r rather than mod/div, which the FMU route does not take).
    q_centre := if m > n_split and (-1)^(m - n_split) < 0 then f_best*Q else q_centre;
    q_last := if j == 1 then Q elseif m <= n_split then q_lo + m*h else min(max(q_centre
      + (-1)^(m - n_split + 1)*h/2^((m - n_split + (1 - (-1)^(m - n_split))/2)/2), q_lo), q_hi);
    q_other := if j == 1 then 0 else (Q - q_last)/max(j - 1, 1);
    if j >= 1 and q_last >= Q_min and q_last <= Q_max and (j == 1 or (q_other >= Q_min and q_other <= Q_max)) then
      e := (KaplanHydro.Functions.Interpolate1D(q_last*x, Q11, c)*q_last
        + (j - 1)*KaplanHydro.Functions.Interpolate1D(q_other*x, Q11, c)*q_other)/Q;
    else
      e := -1;
    end if;
    if e > best + 1e-12 then
      best := e;
      f_best := q_last/Q;
    end if;
  end for;
  r := if share then f_best else best;
  annotation (Documentation(info="<html>
<p>Candidate splits of Q among j units: the last unit takes q<sub>last</sub> = Q_min + (m/n_split)(Q/j &minus; Q_min),
m = 0 &hellip; n_split (m = n_split: the equal split), the other j &minus; 1 units (Q &minus; q<sub>last</sub>)/(j &minus; 1) each; a
split is feasible when every flow lies in [Q_min, Q_max]. Its plant efficiency is &Sigma;&eta;(q<sub>i</sub>, H)q<sub>i</sub>/Q
(one head for all units) from the on-cam efficiency table. After the grid, <code>n_refine</code> steps each try the
two flows half the previous step below and above the best candidate so far (clamped to [Q_min, Q/j]), so the
search resolves (Q/j &minus; Q_min)/(n_split&middot;2<sup>n_refine</sup>) with n_split + 1 + 2&middot;n_refine candidates.
Returns the best split's efficiency (&minus;1 when no split is feasible) or, with <code>share = true</code>, its
q<sub>last</sub>/Q (one function with one output, so that every back end can call it inside a when-clause).</p>
<p>The head is the same for every candidate, so the table is reduced once to its column at H
(c<sub>i</sub> = &Sigma;<sub>l</sub> w<sub>l</sub>(H)&eta;<sub>il</sub>, the head weights of the bilinear interpolation), and every
candidate reads c linearly in the unit discharge: the same value as the bilinear table, at a fifth of the
expression per candidate.</p>
<p>Decision: why a grid and a refinement rather than the equal split alone. For identical units with a power
curve P(q) concave in the flow, the optimum of &Sigma;P(q<sub>i</sub>) at fixed &Sigma;q<sub>i</sub> has equal incremental
power dP/dq at every unit in service (the equal-incremental-rate condition of economic dispatch), which for
identical units is the equal split. The on-cam efficiency of the library's chart is neither concave near Q_min nor
smooth (the bilinear hill chart has ripples of a few tenths of a percentage point in &eta;(q)): with two units
just above one unit's capacity the equal split loses up to 0.7 percentage points against the best unequal split,
and so do the candidates 'equal split or one unit at a flow limit' alone (computed against an exhaustive search
over 50 flows per unit at 14&ndash;26 m). A grid of 8 and three refinement steps (15 candidates per count) is as
close to the exhaustive search as a grid of 40 (worst loss 0.12 percentage points at 26 m; within 0.1 at the
16, 20 and 24 m of the dispatch test), and its expression is a third of the grid's. For units that are not
identical this family does not apply: each unit needs its own curve and the search its own dimension per unit
(or a precomputed table of the best splits).</p>
</html>"));
end BestSplit;
