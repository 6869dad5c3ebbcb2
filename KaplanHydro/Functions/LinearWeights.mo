within KaplanHydro.Functions;
function LinearWeights "Hat-function weights of piecewise-linear interpolation on one grid axis"
  input Real x "Argument";
  input Real grid[:] "Grid nodes, strictly increasing";
  input Boolean extrapolate = false "= true: continue the first and the last interval linearly; false: clamp to the grid";
  output Real w[size(grid, 1)] "Weight of each node";
protected
  Integer n = size(grid, 1) "Number of nodes";
  Real t[size(grid, 1) + 1] "Position within each interval, t[i + 1] for interval i";
  Real tau "Position within one interval before limiting";
algorithm
  t[1] := 1;
  t[n + 1] := 0;
  for i in 1:n - 1 loop
    tau := (x - grid[i])/(grid[i + 1] - grid[i]);
    if not (extrapolate and i == 1) then
      tau := max(tau, 0);
    end if;
    if not (extrapolate and i == n - 1) then
      tau := min(tau, 1);
    end if;
    t[i + 1] := tau;
  end for;
  for k in 1:n loop
    w[k] := t[k] - t[k + 1];
  end for;
  annotation (Documentation(info="<html>
<p>For the nodes x<sub>1</sub> &lt; x<sub>2</sub> &lt; &hellip; &lt; x<sub>n</sub> (n &ge; 2),
the position of <code>x</code> within interval i is</p>
<p>t<sub>i</sub> = min(max((x &minus; x<sub>i</sub>)/(x<sub>i+1</sub> &minus; x<sub>i</sub>), 0), 1),
&nbsp; i = 1, &hellip;, n &minus; 1, &nbsp; with t<sub>0</sub> = 1 and t<sub>n</sub> = 0,</p>
<p>and the weight of node k is w<sub>k</sub> = t<sub>k&minus;1</sub> &minus; t<sub>k</sub>. In the
interval j that contains x, t<sub>i</sub> = 1 for i &lt; j and t<sub>i</sub> = 0 for i &gt; j, so
only w<sub>j</sub> = 1 &minus; t<sub>j</sub> and w<sub>j+1</sub> = t<sub>j</sub> are non-zero:
&Sigma; w<sub>k</sub> y<sub>k</sub> = y<sub>j</sub> + t<sub>j</sub> (y<sub>j+1</sub> &minus; y<sub>j</sub>),
linear interpolation. The weights always sum to 1. Outside the grid the limits on
t<sub>i</sub> clamp <code>x</code> to the nearest node; with <code>extrapolate = true</code> the
lower limit of t<sub>1</sub> and the upper limit of t<sub>n&minus;1</sub> are dropped, which
continues the first and the last interval linearly.</p>
<p>The formulation needs no search for the interval and no subscript that depends on
<code>x</code>, so that it is a closed expression for every back end. The nodes must be strictly
increasing (not checked here, to keep the function free of side effects).</p>
</html>"));
end LinearWeights;
