within KaplanHydro.Functions;
function Interpolate1D "Linear interpolation in a table y(x)"
  input Real x "Argument";
  input Real grid[:] "Nodes of x, strictly increasing";
  input Real table[size(grid, 1)] "Values at the nodes";
  input Boolean extrapolate = false "= true: extrapolate linearly outside the grid; false: hold the edge values";
  output Real y "Interpolated value";
algorithm
  y := KaplanHydro.Functions.LinearWeights(x, grid, extrapolate)*table;
  annotation (Documentation(info="<html>
<p>y = &Sigma;<sub>k</sub> w<sub>k</sub>(x) y<sub>k</sub> with the weights of
<a href=\"modelica://KaplanHydro.Functions.LinearWeights\">LinearWeights</a>: at a node
x = x<sub>k</sub> the result is y<sub>k</sub> exactly; between x<sub>j</sub> and x<sub>j+1</sub> it is
y<sub>j</sub> + (x &minus; x<sub>j</sub>)/(x<sub>j+1</sub> &minus; x<sub>j</sub>) (y<sub>j+1</sub> &minus; y<sub>j</sub>).
Outside the grid it holds the edge value (y<sub>1</sub> or y<sub>n</sub>) unless
<code>extrapolate = true</code>. A cam curve (blade angle over gate opening) is such a table.</p>
</html>"));
end Interpolate1D;
