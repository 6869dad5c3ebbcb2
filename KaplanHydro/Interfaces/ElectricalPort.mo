within KaplanHydro.Interfaces;
connector ElectricalPort "AC bus of the electromechanical (phasor-free) model: frequency and active power"
  KaplanHydro.Units.Frequency f "Electrical frequency of the bus";
  flow KaplanHydro.Units.Power P "Active power flowing into the component through this port";

  annotation (
    defaultComponentName="port",
    Icon(coordinateSystem(preserveAspectRatio=true, extent={{-100,-100},{100,100}}),
      graphics={Rectangle(extent={{-100,100},{100,-100}}, lineColor={0,0,255},
        fillColor={0,0,255}, fillPattern=FillPattern.Solid)}),
    Documentation(info="<html>
<p>The electrical side of the units, loads and grids of
<a href=\"modelica://KaplanHydro.Components.Electrical\">Components.Electrical</a>, reduced to what the
speed governors and the rotor see in electromechanical (frequency) studies: the bus frequency
<code>f</code> [Hz] as the potential variable and the active power <code>P</code> [W] as the flow
variable, positive into the component. A generator delivers power (P &lt; 0 at its port), a load or a
grid takes it (P &gt; 0). Voltages, reactive power and phase angles are not carried: a component that
needs an angle (the infinite bus) integrates it from the frequency.</p>
</html>"));
end ElectricalPort;
