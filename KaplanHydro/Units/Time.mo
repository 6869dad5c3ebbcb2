within KaplanHydro.Units;
type Time = Real (final quantity="Time", final unit="s") "Time"
  annotation (Documentation(info="<html><p>Time [s].</p></html>"));
