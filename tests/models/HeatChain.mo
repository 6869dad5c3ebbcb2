within;
model HeatChain "Heat conduction along a bar of N cells, written with for loops, slices and array built-ins (test model)"
  parameter Integer N = 6 "Number of cells";
  parameter Real L = 1 "Length of the bar";
  parameter Real xc[N] = linspace(0.5*L/N, L - 0.5*L/N, N) "Cell centres";
  parameter Real C[N] = fill(2, N) "Heat capacity of each cell";
  parameter Real G = 3 "Conductance between neighbouring cells and to the left boundary";
  parameter Real T_left = 1 "Temperature of the left boundary";
  parameter Real q[N] = 0.5*ones(N) + xc "Heat input to each cell";
  Real T[N](start = zeros(N), each fixed = true) "Cell temperatures";
  Real Q[N - 1] "Heat flow from cell i to cell i + 1";
  Real E "Stored heat";
  Real T_mean "Mean temperature";
  Real T_end "Temperature of the insulated right end";
equation
  for i in 1:N - 1 loop
    Q[i] = G*(T[i] - T[i + 1]);
  end for;
  C[1]*der(T[1]) = G*(T_left - T[1]) - Q[1] + q[1];
  for i in 2:N - 1 loop
    C[i]*der(T[i]) = Q[i - 1] - Q[i] + q[i];
  end for;
  C[N]*der(T[N]) = Q[N - 1] + q[N];
  E = sum(C .* T);
  T_mean = sum(T[2:N])/size(T, 1) + T[1]/N;
  T_end = T[end];
  annotation (experiment(StopTime=4, Tolerance=1e-8),
    Documentation(info="<html><p>A linear system C dT/dt = A T + b: its solution is T(t) = T<sub>&infin;</sub> +
e<sup>C<sup>-1</sup>A t</sup> (T(0) &minus; T<sub>&infin;</sub>).</p></html>"));
end HeatChain;
