within KaplanHydro;
package Types "Enumerations used as parameter choices"
  extends KaplanHydro.Icons.Package;

  annotation (Documentation(info="<html><p>Enumeration types for the choices that
components offer as parameters.</p></html>"));
end Types;
