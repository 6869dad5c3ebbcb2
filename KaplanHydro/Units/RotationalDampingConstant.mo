within KaplanHydro.Units;
type RotationalDampingConstant = Real (final quantity="RotationalDampingConstant", final unit="N.m.s/rad") "Viscous rotational damping constant"
  annotation (Documentation(info="<html><p>Viscous rotational damping constant [N.m.s/rad].</p></html>"));
