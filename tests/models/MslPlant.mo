model MslPlant "Thesis plant with MSL Inertia, Damper and Fixed on the shaft and an MSL Ramp on the gate (test model)"
  inner KaplanHydro.Environment environment;
  KaplanHydro.Components.WaterSource source(Q_fixed=200);
  KaplanHydro.Components.Dam dam(A=190000, h_start=18);
  KaplanHydro.Components.Penstock penstock(L=1000, A=28, Cf=1.0, Q_start=200);
  KaplanHydro.Components.WicketGate gate(Cf=0.5, use_delta_in=true);
  KaplanHydro.Components.KaplanTurbine turbine(r=2, A=12.6, Cf=0.05, theta_fixed=0.7853981633974483);
  Modelica.Mechanics.Rotational.Components.Inertia shaft(J=12385) "Turbine and generator rotor (thesis J)";
  Modelica.Mechanics.Rotational.Components.Damper friction(d=1) "Bearing friction Km*w (thesis eq 3.25)";
  Modelica.Mechanics.Rotational.Components.Fixed ground;
  KaplanHydro.Components.GeneratorLoad generator(J=12385);
  KaplanHydro.Components.Tailwater tailwater;
  Modelica.Blocks.Sources.Ramp gateRamp(height=0.1, duration=50, offset=0.4363323129985824, startTime=100)
    "Opens the gate from 25 deg by 0.1 rad";
equation
  connect(source.port, dam.port_a);
  connect(dam.port_b, penstock.port_a);
  connect(penstock.port_b, gate.port_a);
  connect(gate.port_b, turbine.port_a);
  connect(turbine.port_b, tailwater.port);
  connect(turbine.flange, shaft.flange_a);
  connect(shaft.flange_b, generator.flange);
  connect(shaft.flange_b, friction.flange_a);
  connect(friction.flange_b, ground.flange);
  connect(gateRamp.y, gate.delta_in);
  annotation (experiment(StopTime=1000, Interval=5, Tolerance=1e-06),
    Documentation(info="<html><p>The open-loop plant of KaplanHydro.Examples.OpenLoopPlant with the
shaft built from Modelica Standard Library parts: Rotational.Components.Inertia for the rotor,
a Damper to a Fixed flange for the friction torque Km&middot;w, and a Blocks.Sources.Ramp that
opens the wicket gate. The damper's relative angle is a state that nothing fixes: it starts at
its start value 0.</p></html>"));
end MslPlant;
