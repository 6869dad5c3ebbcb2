within KaplanHydro;
package Functions "Functions shared by the components: linear table interpolation"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>Piecewise-linear interpolation in tables of one, two and three arguments, for
characteristics given at grid nodes, such as a Kaplan hill chart (efficiency or flow as a
function of unit speed, gate opening and blade angle) or a cam curve (blade angle as a
function of gate opening).</p>
<ul>
<li><a href=\"modelica://KaplanHydro.Functions.LinearWeights\">LinearWeights</a>: the hat-function
weights of one grid axis; the three interpolation functions are weighted sums of table values
with these weights.</li>
<li><a href=\"modelica://KaplanHydro.Functions.Interpolate1D\">Interpolate1D</a>,
<a href=\"modelica://KaplanHydro.Functions.Interpolate2D\">Interpolate2D</a> and
<a href=\"modelica://KaplanHydro.Functions.Interpolate3D\">Interpolate3D</a>: linear, bilinear
and trilinear interpolation.</li>
</ul>
<p>Outside the grid the functions hold the value at the nearest edge (clamped) unless
<code>extrapolate = true</code>, which continues the first and the last interval linearly.
Clamping is the default because a characteristic continued beyond its measured range
(an efficiency above its peak, a negative flow) is usually unphysical.</p>
<p>The functions are written with assignments and <code>for</code> loops over the grid only (no
<code>while</code>, no search for the interval, no subscript that depends on the argument), so
that they are continuous and piecewise differentiable in their arguments and every back end,
including the library's own FMU route, translates them into closed expressions.</p>
</html>"));
end Functions;
