within KaplanHydro.Components;
package Mechanics "The shaft: rotor inertia and generator load"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>The rotational side of the plant: <code>TurbineInertia</code> (turbine and generator rotor with
mechanical friction, thesis eqs 3.25&ndash;3.26) and <code>GeneratorLoad</code> (load torque, eq 3.27
or constant power), <code>GridGenerator</code> (stiff grid with disconnection) and <code>ShaftPower</code> (a prime mover
given by its power in per unit, for the power-system governor-turbine models).</p>
</html>"));
end Mechanics;
