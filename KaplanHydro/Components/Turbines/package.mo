within KaplanHydro.Components;
package Turbines "The turbine unit: wicket gate, Kaplan runners, cam, servomotors, IEEE per-unit turbine"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>The hydraulic machine: the <code>WicketGate</code> (guide vanes, thesis eq 3.13), which belongs to
the turbine unit and is set by its governor, and the <code>KaplanTurbine</code> runner
(eqs 3.14&ndash;3.24), which turns the water's pressure drop into shaft torque.</p>
<p>The double-regulated unit as engineers model it: the <code>HillChartKaplanTurbine</code> (flow and
torque from a hill chart in unit quantities, free rotor speed), the <code>Combinator</code> (cam) and the
gate and blade <code>Servomotor</code>s; and the per-unit <code>IEEEHydroTurbine</code> (IEEE 1992) with the
GovHydro4 Kaplan option, for power-system studies.</p>
</html>"));
end Turbines;
