within KaplanHydro.Functions;
function Interpolate3D "Trilinear interpolation in a table y(x1, x2, x3)"
  input Real x1 "First argument";
  input Real x2 "Second argument";
  input Real x3 "Third argument";
  input Real grid1[:] "Nodes of x1, strictly increasing";
  input Real grid2[:] "Nodes of x2, strictly increasing";
  input Real grid3[:] "Nodes of x3, strictly increasing";
  input Real table[size(grid1, 1), size(grid2, 1), size(grid3, 1)] "Values at the nodes, table[i, j, k] at (grid1[i], grid2[j], grid3[k])";
  input Boolean extrapolate = false "= true: extrapolate linearly outside the grid; false: hold the edge values";
  output Real y "Interpolated value";
protected
  Real w1[size(grid1, 1)] = KaplanHydro.Functions.LinearWeights(x1, grid1, extrapolate) "Weights along x1";
  Real w2[size(grid2, 1)] = KaplanHydro.Functions.LinearWeights(x2, grid2, extrapolate) "Weights along x2";
  Real w3[size(grid3, 1)] = KaplanHydro.Functions.LinearWeights(x3, grid3, extrapolate) "Weights along x3";
  Real s "Sum over the third axis at one (i, j)";
algorithm
  y := 0;
  for i in 1:size(grid1, 1) loop
    for j in 1:size(grid2, 1) loop
      s := 0;
      for k in 1:size(grid3, 1) loop
        s := s + w3[k]*table[i, j, k];
      end for;
      y := y + w1[i]*w2[j]*s;
    end for;
  end for;
  annotation (Documentation(info="<html>
<p>y = &Sigma;<sub>i</sub> &Sigma;<sub>j</sub> &Sigma;<sub>k</sub> w<sub>i</sub>(x<sub>1</sub>)
v<sub>j</sub>(x<sub>2</sub>) u<sub>k</sub>(x<sub>3</sub>) y<sub>ijk</sub> with the one-dimensional weights of
<a href=\"modelica://KaplanHydro.Functions.LinearWeights\">LinearWeights</a>: trilinear interpolation
between the eight corners of the grid cell that contains the point, exact at the nodes. A Kaplan
hill chart, e.g. efficiency as a function of unit speed, gate opening and blade angle, is such a
table. Outside the grid each argument is clamped to its range unless
<code>extrapolate = true</code>. The cost grows with the number of nodes (every node carries a
weight), which is small for hill charts of some ten nodes per axis.</p>
</html>"));
end Interpolate3D;
