within;
model TableInterpolationTest "KaplanHydro.Functions tables swept by time (test model)"
  parameter Real g1[4] = {0, 1, 2.5, 4} "Nodes of the first axis";
  parameter Real g2[3] = {-1, 0, 2} "Nodes of the second axis";
  parameter Real g3[2] = {10, 20} "Nodes of the third axis";
  parameter Real y1[4] = {1, 3, -2, 0.5} "1-D table";
  parameter Real y2[4, 3] = [1, 2, 0; 3, -1, 4; 0.5, 0, 2; 2, 2, -3] "2-D table";
  parameter Real y3[4, 3, 2] = {{{1, 2}, {0, 1}, {3, -1}}, {{2, 2}, {1, 0}, {-2, 4}},
    {{0, 1}, {5, 3}, {1, 1}}, {{-1, 0}, {2, 2}, {0, 6}}} "3-D table";
  Real a1 = -0.5 + time "Argument sweeping the first axis and beyond it";
  Real a2 = -1.5 + 0.8*time "Argument sweeping the second axis and beyond it";
  Real a3 = 8 + 3*time "Argument sweeping the third axis and beyond it";
  Real v1 = KaplanHydro.Functions.Interpolate1D(a1, g1, y1) "Clamped 1-D interpolation";
  Real v1e = KaplanHydro.Functions.Interpolate1D(a1, g1, y1, extrapolate=true) "Extrapolating 1-D interpolation";
  Real v2 = KaplanHydro.Functions.Interpolate2D(a1, a2, g1, g2, y2) "Clamped 2-D interpolation";
  Real v3 = KaplanHydro.Functions.Interpolate3D(a1, a2, a3, g1, g2, g3, y3) "Clamped 3-D interpolation";
  Real x(start=0, fixed=true) "Integral of v3";
equation
  // The state makes rumoca 0.10.2's native simulator evaluate the time-dependent variables at every output point.
  der(x) = v3;
  annotation (experiment(StopTime=5, Tolerance=1e-8),
    Documentation(info="<html><p>Interpolation in 1-D, 2-D and 3-D tables along a path through and beyond the grids.</p></html>"));
end TableInterpolationTest;
