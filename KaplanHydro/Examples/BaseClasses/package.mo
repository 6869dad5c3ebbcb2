within KaplanHydro.Examples;
package BaseClasses "Partial models shared by the examples"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html>
<p>Partial models from which several examples are built; not meant to be simulated on their own.</p>
</html>"));
end BaseClasses;
