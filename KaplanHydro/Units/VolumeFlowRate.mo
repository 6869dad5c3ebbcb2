within KaplanHydro.Units;
type VolumeFlowRate = Real (final quantity="VolumeFlowRate", final unit="m3/s") "Volume flow rate"
  annotation (Documentation(info="<html><p>Volume flow rate [m3/s].</p></html>"));
