package UserPlant "A user's plant in a file of its own, outside the library (test model)"
  model QuadraticLoad "The user's own generator load: M = k*w*|w| on a KaplanHydro flange"
    parameter Real k(unit="N.m.s2/rad2") = 6192.5 "Load coefficient (thesis eq 3.27: J/2)";
    KaplanHydro.Interfaces.Flange_a flange "Generator shaft";
    Real w(unit="rad/s") "Shaft speed";
  equation
    w = der(flange.phi);
    flange.tau = k*w*abs(w);
    annotation (Documentation(info="<html><p>A load torque opposing the rotation.</p></html>"));
  end QuadraticLoad;

  model Plant "The thesis plant with a gate ramp and the user's load"
    inner KaplanHydro.Environment environment;
    KaplanHydro.Components.WaterSource source(Q_fixed=200);
    KaplanHydro.Components.Dam dam(A=190000, h_start=18);
    KaplanHydro.Components.Penstock penstock(L=1000, A=28, Cf=1.0, Q_start=200);
    KaplanHydro.Components.WicketGate gate(Cf=0.5, use_delta_in=true);
    KaplanHydro.Components.KaplanTurbine turbine(r=2, A=12.6, Cf=0.05, theta_fixed=0.7853981633974483);
    KaplanHydro.Components.TurbineInertia inertia(J=12385, Km=1);
    KaplanHydro.Components.Tailwater tailwater;
    KaplanHydro.Control.Ramp gateRamp(height=-0.1, duration=100, offset=0.4363323129985824, startTime=200)
      "Closes the gate by 0.1 rad";
    QuadraticLoad load;
  equation
    connect(source.port, dam.port_a);
    connect(dam.port_b, penstock.port_a);
    connect(penstock.port_b, gate.port_a);
    connect(gate.port_b, turbine.port_a);
    connect(turbine.port_b, tailwater.port);
    connect(turbine.flange, inertia.flange_a);
    connect(inertia.flange_b, load.flange);
    connect(gateRamp.y, gate.delta_in);
    annotation (experiment(StopTime=1000, Interval=5, Tolerance=1e-06),
      Documentation(info="<html><p>KaplanHydro components, a KaplanHydro.Control.Ramp on the gate
and a load written by the user (QuadraticLoad above).</p></html>"));
  end Plant;
  annotation (Documentation(info="<html><p>A user's package.</p></html>"));
end UserPlant;
