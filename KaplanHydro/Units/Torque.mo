within KaplanHydro.Units;
type Torque = Real (final quantity="Torque", final unit="N.m") "Torque"
  annotation (Documentation(info="<html><p>Torque [N.m].</p></html>"));
