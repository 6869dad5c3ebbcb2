within KaplanHydro.Types;
type PipeFriction = enumeration(
    Coefficient "Thesis law: dp = Cf*Q*|Q| over the whole pipe (eq 3.7)",
    Darcy "Darcy-Weisbach: dp = f*L/D*rho/(2*A^2)*Q*|Q|")
  "Friction law of an elastic penstock"
  annotation (Documentation(info="<html>
<p>Choice of the friction law of
<a href=\"modelica://KaplanHydro.Components.Waterway.ElasticPenstock\">ElasticPenstock</a>:
the thesis's lumped coefficient Cf (eq 3.7) or the Darcy&ndash;Weisbach law with a friction factor f.</p>
</html>"));
