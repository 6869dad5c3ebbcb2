model DispatchedPowerhouse "Two units on a large pond, dispatched over a rising flow; unit 1 trips"
  inner KaplanHydro.Environment environment(g=9.81);
  KaplanHydro.Components.Waterway.Reservoir pond(nPorts=1, z_port={90},
    geometry=KaplanHydro.Types.ReservoirGeometry.Trapezoidal, z_bottom=80, A_bottom=1e12, z_start=100, z_overflow=120);
  KaplanHydro.Components.Powerhouse.Powerhouse ph(n_units=2, T_start=60);
  KaplanHydro.Components.Waterway.TailwaterRating river(z0=78, c=0.25, b=0.5, z_port={74});
  KaplanHydro.Control.RunOfRiver.Dispatcher dispatch(n_units=2, n_split=4, T_sample=60, T_min=300);
  KaplanHydro.Control.Ramp demand(height=240, duration=1500, offset=30, startTime=300);
  KaplanHydro.Control.Step trip1(height=1, startTime=2100);
equation
  connect(pond.ports[1], ph.port_a);
  connect(ph.port_b, river.ports[1]);
  dispatch.Q_units = demand.y;
  dispatch.H_net = ph.units[2].H_net;
  dispatch.Q_max = ph.units[2].Q_max;
  dispatch.available[1] = if ph.units[1].state_out > 3.5 then 0 else 1;
  dispatch.available[2] = if ph.units[2].state_out > 3.5 then 0 else 1;
  ph.run = dispatch.run;
  ph.Q_set = dispatch.Q_set;
  ph.trip = {trip1.y, 0};
  annotation (experiment(StopTime=2700, Interval=30, Tolerance=1e-8));
end DispatchedPowerhouse;
