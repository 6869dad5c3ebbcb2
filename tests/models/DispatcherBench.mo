within;
model DispatcherBench "Dispatcher of three units over a rising flow; unit 2 becomes unavailable at 1500 s (test model)"
  KaplanHydro.Control.RunOfRiver.Dispatcher d(n_units=3, n_split=4, T_sample=60, T_min=300)
    "Few candidate splits (n_split = 4): the FMU route inlines the efficiency search, its build time grows with it";
  Real q = 30 + 0.2*time "Flow the units are to pass [m3/s]";
  Real a2 = if time < 1500 then 1 else 0 "Availability of unit 2";
equation
  d.Q_units = q;
  d.H_net = 20;
  d.Q_max = 180;
  d.available = {1, a2, 1};
  annotation (experiment(StopTime=2400, Interval=30, Tolerance=1e-08));
end DispatcherBench;
