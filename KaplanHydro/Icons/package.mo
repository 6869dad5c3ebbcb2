within KaplanHydro;
package Icons "Icons shared by the library's packages"

  annotation (Documentation(info="<html>
<p>Partial classes that only carry graphics, used by the packages of the
library so that every package looks alike in the package browser.</p>
</html>"));
end Icons;
