within KaplanHydro.Types;
type GeneratorLoadCharacteristic = enumeration(
    KineticEnergy "Thesis load law: M_gen = 1/2*J*w^2 (eq 3.27)",
    ConstantPower "Constant electrical power: M_gen = P/w")
  "Torque law of the generator load"
  annotation (Documentation(info="<html>
<p>Choice of the load torque law of
<a href=\"modelica://KaplanHydro.Components.Mechanics.GeneratorLoad\">GeneratorLoad</a>.</p>
</html>"));
