within KaplanHydro.Components;
package Turbines "The turbine unit: wicket gate and Kaplan runner"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>The hydraulic machine: the <code>WicketGate</code> (guide vanes, thesis eq 3.13), which belongs to
the turbine unit and is set by its governor, and the <code>KaplanTurbine</code> runner
(eqs 3.14&ndash;3.24), which turns the water's pressure drop into shaft torque.</p>
</html>"));
end Turbines;
