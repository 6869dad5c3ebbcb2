within KaplanHydro.Units;
type QuadraticTorqueCoefficient = Real (final quantity="QuadraticTorqueCoefficient", final unit="N.m.s2/rad2") "Coefficient of a torque proportional to the squared angular velocity"
  annotation (Documentation(info="<html><p>Coefficient of a torque proportional to the squared angular velocity [N.m.s2/rad2].</p></html>"));
