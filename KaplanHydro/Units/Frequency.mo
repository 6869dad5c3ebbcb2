within KaplanHydro.Units;
type Frequency = Real (final quantity="Frequency", final unit="Hz") "Frequency"
  annotation (Documentation(info="<html><p>Frequency [Hz], e.g. the electrical frequency of a bus.</p></html>"));
