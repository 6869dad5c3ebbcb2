within KaplanHydro.Units;
type Inertia = Real (final quantity="MomentOfInertia", final unit="kg.m2") "Moment of inertia"
  annotation (Documentation(info="<html><p>Moment of inertia [kg.m2].</p></html>"));
