within KaplanHydro.Components.Turbines;
model KaplanTurbine "Kaplan runner with adjustable blades: pressure drop, torque and speed (thesis eqs 3.14-3.24)"
  extends KaplanHydro.Interfaces.PartialTwoPort;

  parameter KaplanHydro.Units.Length r = 2 "Mean radius of the runner blades (thesis table 3.2)"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.Area A = 12.6 "Cross-sectional area of the runner (thesis table 3.2)"
    annotation (Dialog(group="Geometry"));
  parameter KaplanHydro.Units.HydraulicResistance Cf = 0.05
    "Turbulent friction coefficient of the runner: dp_friction = Cf*Q*|Q| (thesis section 3.2.3)"
    annotation (Dialog(group="Losses"));
  parameter Boolean use_theta_in = false "Take the blade angle from the input theta_in"
    annotation (Evaluate=true, HideResult=true, Dialog(group="Blade angle"), choices(checkBox=true));
  parameter KaplanHydro.Units.Angle theta_fixed = 0.7853981633974483
    "Blade angle when use_theta_in = false, 45 deg (thesis Fig. 3.12)"
    annotation (Dialog(group="Blade angle", enable=not use_theta_in));
  parameter KaplanHydro.Units.Time T_servo = 1
    "Time constant of the blade servomotor that moves the blades to the commanded angle"
    annotation (Dialog(group="Blade angle"));
  parameter KaplanHydro.Units.Power P_hydro_small = 1
    "Hydraulic power below which the efficiency is reported as zero (avoids 0/0 at Q = 0)"
    annotation (Dialog(tab="Advanced"));

  KaplanHydro.Interfaces.RealInput theta_in(unit="rad") if use_theta_in
    "Blade angle [rad], must lie in (0, 90 deg)"
    annotation (Placement(transformation(extent={{-20,-20},{20,20}}, rotation=270, origin={0,120})));
  KaplanHydro.Interfaces.Flange_b flange "Turbine shaft"
    annotation (Placement(transformation(extent={{-10,-110},{10,-90}})));

  KaplanHydro.Units.Angle theta(start=theta_fixed, fixed=true)
    "Blade angle to the horizontal plane (theta in thesis Fig. 3.4)";
  KaplanHydro.Units.Area k_runner "Effective runner factor 1/2*r*sin(2*theta)*A (eqs 3.22, 3.24)";
  KaplanHydro.Units.PressureDifference dp_friction "Friction pressure drop (eq 3.18)";
  KaplanHydro.Units.PressureDifference p_m "Pressure drop converted into shaft torque (eq 3.17)";
  KaplanHydro.Units.Torque M_in "Torque exerted by the water on the runner (eq 3.22)";
  KaplanHydro.Units.AngularVelocity w "Angular velocity of the runner (eq 3.24)";
  KaplanHydro.Units.Height H_net "Net head across the turbine, dp/(rho*g)";
  KaplanHydro.Units.Power P_shaft "Mechanical power delivered to the shaft, M_in*w";
  KaplanHydro.Units.Power P_hydro "Hydraulic power rho*g*H_net*Q (eq 2.5)";
  KaplanHydro.Units.Efficiency eta "Turbine efficiency P_shaft/P_hydro (eq 2.6)";

protected
  KaplanHydro.Interfaces.RealInput theta_command(unit="rad") "Blade angle from the input or the parameter";

equation
  assert(r > 0, "KaplanTurbine: mean runner radius r = " + String(r) + " m must be positive");
  assert(A > 0, "KaplanTurbine: runner area A = " + String(A) + " m2 must be positive");
  assert(T_servo > 0, "KaplanTurbine: servo time constant T_servo = " + String(T_servo) + " s must be positive");
  assert(Cf >= 0, "KaplanTurbine: friction coefficient Cf = " + String(Cf) + " Pa.s2/m6 must not be negative");
  assert(use_theta_in or (theta_fixed > 0 and theta_fixed < 1.5707963267948966),
    "KaplanTurbine: blade angle theta_fixed = " + String(theta_fixed) + " rad lies outside (0, 90 deg): the runner would transmit no torque");
  assert(theta > 0 and theta < 1.5707963267948966,
    "KaplanTurbine: blade angle theta = " + String(theta) + " rad lies outside (0, 90 deg): the runner would transmit no torque");

  connect(theta_in, theta_command);
  if not use_theta_in then
    theta_command = theta_fixed;
  end if;
  // The blades follow the command through their servomotor, so theta is continuous and
  // differentiable: eq 3.24 ties the flow to the speed through theta, and a model that
  // reduces the index of the plant differentiates theta.
  T_servo*der(theta) = theta_command - theta;

  // Eqs 3.15, 3.17, 3.18: part of the drop is friction, the rest (p_m) drives the runner.
  dp_friction = Cf*Q*abs(Q);
  dp = dp_friction + p_m;
  k_runner = 0.5*r*sin(2*theta)*A;
  // Eq 3.22: torque of the blade-normal force component.
  M_in = k_runner*p_m;
  // Eq 3.24 (from the energy balance p_m*Q = M_in*w, eq 3.23).
  Q = k_runner*w;
  w = der(flange.phi);
  // The runner drives the shaft: the cut torque leaving the turbine is M_in.
  flange.tau = -M_in;

  H_net = dp/(environment.rho*environment.g);
  P_shaft = M_in*w;
  P_hydro = environment.rho*environment.g*H_net*Q;
  eta = if noEvent(abs(P_hydro) > P_hydro_small) then P_shaft/P_hydro else 0;

  annotation (
    Icon(coordinateSystem(preserveAspectRatio=false, extent={{-100,-100},{100,100}}),
      graphics={
        Polygon(points={{-100,30},{-40,60},{40,60},{100,30},{100,-30},{40,-60},{-40,-60},{-100,-30},{-100,30}},
          lineColor={0,127,255}, fillColor={0,127,255}, fillPattern=FillPattern.Solid),
        Rectangle(extent={{-6,60},{6,-90}}, lineColor={0,0,0}, fillColor={95,95,95},
          fillPattern=FillPattern.Solid),
        Ellipse(extent={{-16,16},{16,-16}}, lineColor={0,0,0}, fillColor={95,95,95},
          fillPattern=FillPattern.Solid),
        Polygon(points={{-10,8},{-70,40},{-76,20},{-12,-4},{-10,8}}, lineColor={0,0,0},
          fillColor={215,215,215}, fillPattern=FillPattern.Solid),
        Polygon(points={{10,-8},{70,-40},{76,-20},{12,4},{10,-8}}, lineColor={0,0,0},
          fillColor={215,215,215}, fillPattern=FillPattern.Solid),
        Polygon(points={{8,10},{40,50},{22,56},{-4,12},{8,10}}, lineColor={0,0,0},
          fillColor={215,215,215}, fillPattern=FillPattern.Solid),
        Polygon(points={{-8,-10},{-40,-50},{-22,-56},{4,-12},{-8,-10}}, lineColor={0,0,0},
          fillColor={215,215,215}, fillPattern=FillPattern.Solid),
        Text(extent={{-150,110},{150,70}}, textString="%name", textColor={0,0,255})}),
    Documentation(info="<html>
<p>Kaplan runner (thesis section 3.1.4, Fig. 3.4) with adjustable blade angle
&theta;. Hydraulic side: ports <code>port_a</code> (from the wicket gate) and
<code>port_b</code> (to the tailwater). Mechanical side: the shaft <code>flange</code>,
to be connected to a <a href=\"modelica://KaplanHydro.Components.TurbineInertia\">TurbineInertia</a>.</p>
<h4>Equations</h4>
<ul>
<li>Mass balance (eq 3.14): from <a href=\"modelica://KaplanHydro.Interfaces.PartialTwoPort\">PartialTwoPort</a>.</li>
<li>Pressure balance (eqs 3.15, 3.17): p<sub>in</sub> &minus; p<sub>out</sub> = dp_friction + p<sub>m</sub>.</li>
<li>Friction (eq 3.18): dp_friction = Cf&middot;Q&middot;|Q|.</li>
<li>Torque (eq 3.22): M<sub>in</sub> = &frac12;&middot;r&middot;sin(2&theta;)&middot;A&middot;p<sub>m</sub>.</li>
<li>Speed (eq 3.24): w = Q / (&frac12;&middot;r&middot;sin(2&theta;)&middot;A), with w = d(flange.phi)/dt.</li>
<li>Shaft power P_shaft = M<sub>in</sub>&middot;w, hydraulic power (eq 2.5)
P_hydro = &rho;&middot;g&middot;H<sub>net</sub>&middot;Q with H<sub>net</sub> = (p<sub>in</sub> &minus; p<sub>out</sub>)/(&rho;g),
efficiency (eq 2.6) &eta; = P_shaft/P_hydro, reported as 0 when |P_hydro| &lt; <code>P_hydro_small</code>.</li>
</ul>
<h4>Decisions</h4>
<ul>
<li>The thesis's list of the turbine's Dymola equations (section 3.2.2) repeats the
wicket gate's pressure law by mistake; the equations of section 3.1.4 (3.15, 3.17,
3.18, 3.22, 3.24) are what the turbine means and are implemented here.</li>
<li>The momentum balance eq 3.16 (M<sub>in</sub> &minus; M<sub>j</sub> &minus; M<sub>f</sub> &minus; M<sub>gen</sub> = 0) is not
written here: the runner passes M<sub>in</sub> to the shaft through its flange, and the
balance is closed by <code>TurbineInertia</code> (eqs 3.25, 3.26) and
<code>GeneratorLoad</code> (eq 3.27), so each torque lives in the component that causes it.</li>
<li>Eq 3.24 ties the runner speed rigidly to the flow. Connected to a
<code>TurbineInertia</code>, whose speed is a differentiated variable, and a
<code>Penstock</code>, whose flow is one, this makes the assembled plant a DAE of
index 2; the rotor inertia then adds J/k<sup>2</sup> to the water inertia
&rho;L/A of the penstock. Modelica tools reduce the index automatically.</li>
<li>Eq 3.23 (p<sub>m</sub>&middot;Q = M<sub>in</sub>&middot;w) follows from 3.22 and 3.24 and is therefore not
written separately: P_shaft equals p<sub>m</sub>&middot;Q, and &eta; = p<sub>m</sub>/(p<sub>m</sub> + Cf&middot;Q|Q|).</li>
<li>Q<sup>2</sup> of eq 3.18 is written Q&middot;|Q| (flow reversal).</li>
<li>The blade angle is not set instantly: the blades follow the commanded angle
(<code>theta_fixed</code> or the input <code>theta_in</code>) through a first-order servomotor,
T_servo&middot;d&theta;/dt = &theta;<sub>command</sub> &minus; &theta;, starting at <code>theta_fixed</code>.
The thesis treats &theta; as a constant. The servo is needed once &theta; varies: through eq 3.24
the rigid coupling of flow and speed involves &theta;, and the index reduction of the assembled
plant differentiates it, which a raw input signal cannot provide. With a constant command equal to
<code>theta_fixed</code> the servo stays at rest and the thesis's model is reproduced exactly. Real
Kaplan blade servomotors take seconds to tens of seconds for their stroke; the default
T_servo = 1 s keeps the blades close to the command.</li>
<li>The blade angle must lie strictly within (0, 90&deg;): at the limits
sin(2&theta;) = 0 and the runner transmits no torque, which eq 3.24 turns into an infinite speed.</li>
</ul>
</html>"));
end KaplanTurbine;
