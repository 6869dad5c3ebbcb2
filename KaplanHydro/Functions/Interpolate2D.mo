within KaplanHydro.Functions;
function Interpolate2D "Bilinear interpolation in a table y(x1, x2)"
  input Real x1 "First argument";
  input Real x2 "Second argument";
  input Real grid1[:] "Nodes of x1, strictly increasing";
  input Real grid2[:] "Nodes of x2, strictly increasing";
  input Real table[size(grid1, 1), size(grid2, 1)] "Values at the nodes, table[i, j] at (grid1[i], grid2[j])";
  input Boolean extrapolate = false "= true: extrapolate linearly outside the grid; false: hold the edge values";
  output Real y "Interpolated value";
protected
  Real w1[size(grid1, 1)] = KaplanHydro.Functions.LinearWeights(x1, grid1, extrapolate) "Weights along x1";
  Real w2[size(grid2, 1)] = KaplanHydro.Functions.LinearWeights(x2, grid2, extrapolate) "Weights along x2";
algorithm
  y := 0;
  for i in 1:size(grid1, 1) loop
    for j in 1:size(grid2, 1) loop
      y := y + w1[i]*w2[j]*table[i, j];
    end for;
  end for;
  annotation (Documentation(info="<html>
<p>y = &Sigma;<sub>i</sub> &Sigma;<sub>j</sub> w<sub>i</sub>(x<sub>1</sub>) v<sub>j</sub>(x<sub>2</sub>) y<sub>ij</sub>,
the tensor product of the one-dimensional weights of
<a href=\"modelica://KaplanHydro.Functions.LinearWeights\">LinearWeights</a>. In the grid cell
[x<sub>1,i</sub>, x<sub>1,i+1</sub>] &times; [x<sub>2,j</sub>, x<sub>2,j+1</sub>] this is bilinear interpolation
between the cell's four corner values; it is exact at the nodes and linear along every grid
line. Outside the grid each argument is clamped to its range unless <code>extrapolate = true</code>.</p>
</html>"));
end Interpolate2D;
