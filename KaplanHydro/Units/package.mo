within KaplanHydro;
package Units "SI types of the quantities used in the library"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>Real types with SI <code>unit</code> and a convenient <code>displayUnit</code>.
They carry the same <code>quantity</code> and <code>unit</code> strings as the
corresponding <code>Modelica.Units.SI</code> types, so that values exchanged with
Modelica Standard Library components keep their meaning.</p>
</html>"));
end Units;
