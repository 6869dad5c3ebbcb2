within;
model FunctionAlgorithmTest "Functions with for loops, if statements, early return, array arguments and results (test model)"
  function Horner "Polynomial c[1] + c[2] x + ... by Horner's scheme, its magnitude limited to ymax"
    input Real x;
    input Real c[:];
    input Real ymax;
    output Real y;
  protected
    Real acc;
  algorithm
    acc := 0;
    for i in size(c, 1):-1:1 loop
      acc := acc*x + c[i];
    end for;
    y := acc;
    if acc > ymax then
      y := ymax;
      return;
    end if;
    if acc < -ymax then
      y := -ymax;
    end if;
  end Horner;
  function Moments "Cumulative sums of v and the sum of its signed squares v[i]*|v[i]|"
    input Real v[:];
    output Real s[size(v, 1)];
    output Real sq;
  algorithm
    s[1] := v[1];
    for i in 2:size(v, 1) loop
      s[i] := s[i - 1] + v[i];
    end for;
    sq := 0;
    for i in 1:size(v, 1) loop
      if v[i] < 0 then
        sq := sq - v[i]^2;
      else
        sq := sq + v[i]^2;
      end if;
    end for;
    annotation (smoothOrder=1);
  end Moments;
  function Square "u^2, with its derivative declared"
    input Real u;
    output Real y;
  algorithm
    y := u*u;
    annotation (derivative=SquareDer);
  end Square;
  function SquareDer "Derivative of Square"
    input Real u;
    input Real du;
    output Real dy;
  algorithm
    dy := 2*u*du;
  end SquareDer;
  parameter Real c[4] = {0.2, -1, 0.5, 0.3} "Polynomial coefficients";
  parameter Real ymax = 0.8 "Limit of the polynomial";
  Real x(start = 2, fixed = true) "State driven by the limited polynomial";
  Real p "Limited polynomial of x";
  Real s[3] "Cumulative sums";
  Real sq "Sum of squares";
  Real z "Square of x: its derivative comes from index reduction";
  Real v "der(z)";
equation
  p = Horner(x, c, ymax);
  der(x) = -p;
  (s, sq) = Moments({x, 2*x, 1 - time});
  z = Square(x);
  der(z) = v;
  annotation (experiment(StopTime=6, Tolerance=1e-8),
    Documentation(info="<html><p>der(x) = &minus;min(max(p(x), &minus;y<sub>max</sub>), y<sub>max</sub>) with the cubic p;
z = x<sup>2</sup> makes the model index 2, so that index reduction differentiates the function.</p></html>"));
end FunctionAlgorithmTest;
