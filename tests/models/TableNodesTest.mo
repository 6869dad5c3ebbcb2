within;
model TableNodesTest "KaplanHydro.Functions tables evaluated at arguments given as parameters (test model)"
  parameter Real g1[4] = {0, 1, 2.5, 4} "Nodes of the first axis";
  parameter Real g2[3] = {-1, 0, 2} "Nodes of the second axis";
  parameter Real g3[2] = {10, 20} "Nodes of the third axis";
  parameter Real y1[4] = {1, 3, -2, 0.5} "1-D table";
  parameter Real y2[4, 3] = [1, 2, 0; 3, -1, 4; 0.5, 0, 2; 2, 2, -3] "2-D table";
  parameter Real y3[4, 3, 2] = {{{1, 2}, {0, 1}, {3, -1}}, {{2, 2}, {1, 0}, {-2, 4}},
    {{0, 1}, {5, 3}, {1, 1}}, {{-1, 0}, {2, 2}, {0, 6}}} "3-D table";
  parameter Real p1 = 0.3 "First argument";
  parameter Real p2 = 0.7 "Second argument";
  parameter Real p3 = 12 "Third argument";
  Real v1 = KaplanHydro.Functions.Interpolate1D(p1, g1, y1) "Clamped 1-D interpolation";
  Real v1e = KaplanHydro.Functions.Interpolate1D(p1, g1, y1, extrapolate=true) "Extrapolating 1-D interpolation";
  Real v2 = KaplanHydro.Functions.Interpolate2D(p1, p2, g1, g2, y2) "Clamped 2-D interpolation";
  Real v2e = KaplanHydro.Functions.Interpolate2D(p1, p2, g1, g2, y2, extrapolate=true) "Extrapolating 2-D interpolation";
  Real v3 = KaplanHydro.Functions.Interpolate3D(p1, p2, p3, g1, g2, g3, y3) "Clamped 3-D interpolation";
  Real v3e = KaplanHydro.Functions.Interpolate3D(p1, p2, p3, g1, g2, g3, y3, extrapolate=true) "Extrapolating 3-D interpolation";
  Real x(start=0, fixed=true) "A state, so that the FMU has one";
equation
  der(x) = -x;
  annotation (experiment(StopTime=1, Tolerance=1e-8),
    Documentation(info="<html><p>The tables of TableInterpolationTest at one point given by parameters.</p></html>"));
end TableNodesTest;
