within KaplanHydro.Data;
record ReferenceKaplanUnit "Rated data of a medium-head Kaplan unit: 30 MW at 20 m, 136.4 rpm, D = 4.7 m, H = 3 s, Tw = 1.5 s"
  extends KaplanHydro.Icons.Record;
  parameter KaplanHydro.Units.Power P_r = 30e6 "Rated shaft power" annotation (Dialog(group="Rated point"));
  parameter KaplanHydro.Units.Height H_r = 20 "Rated net head" annotation (Dialog(group="Rated point"));
  parameter KaplanHydro.Units.Efficiency eta_r = 0.92 "Turbine efficiency at the rated point" annotation (Dialog(group="Rated point"));
  parameter KaplanHydro.Units.VolumeFlowRate Q_r = 166.37
    "Rated flow P_r/(rho*g*H_r*eta_r) with the default density and gravity of the Environment"
    annotation (Dialog(group="Rated point"));
  parameter Real n_r = 3000/22 "Rated speed [rpm]: synchronous speed of a 50 Hz generator with 22 pole pairs"
    annotation (Dialog(group="Rated point"));
  parameter KaplanHydro.Units.AngularVelocity w_r = n_r*2*3.141592653589793/60 "Rated angular velocity (14.28 rad/s)"
    annotation (Dialog(group="Rated point"));
  parameter KaplanHydro.Units.Length D = 4.7 "Runner diameter" annotation (Dialog(group="Runner"));
  parameter KaplanHydro.Units.Time H_inertia = 3 "Inertia constant J*w_r^2/(2*P_r) of turbine and generator"
    annotation (Dialog(group="Rotor"));
  parameter KaplanHydro.Units.Inertia J = 2*H_inertia*P_r/w_r^2 "Moment of inertia of turbine and generator (8.83e5 kg.m2)"
    annotation (Dialog(group="Rotor"));
  parameter KaplanHydro.Units.Length L_water = 60 "Length of the water passage from intake to draft-tube exit"
    annotation (Dialog(group="Water passage"));
  parameter KaplanHydro.Units.Area A_water = 34 "Equivalent cross-section of the water passage"
    annotation (Dialog(group="Water passage"));
  parameter KaplanHydro.Units.Time Tw = 1.498 "Water starting time L_water*Q_r/(g*A_water*H_r) with the default gravity of the Environment"
    annotation (Dialog(group="Water passage"));
  parameter Real n11_r = n_r*D/sqrt(H_r) "Rated unit speed [rpm with D in m and H in m] (143.3)"
    annotation (Dialog(group="Runner"));
  parameter Real Q11_r = Q_r/(D^2*sqrt(H_r)) "Rated unit discharge [m^0.5/s] (1.68)" annotation (Dialog(group="Runner"));
  annotation (Documentation(info="<html>
<p>A realistic medium-size, medium-head Kaplan unit for the characteristic-based models and their
examples (the thesis plant, with T<sub>w</sub> &asymp; 40 s and H = &frac12;J&omega;<sup>2</sup>/P &asymp; 0.06 s, is far from
any built unit).</p>
<table border=\"1\" cellspacing=\"0\" cellpadding=\"2\">
<tr><th>Quantity</th><th>Value</th><th>How chosen</th></tr>
<tr><td>P_r, H_r</td><td>30 MW, 20 m</td><td>a typical river-plant Kaplan (choice)</td></tr>
<tr><td>n_r</td><td>136.4 rpm</td><td>statistical specific speed of built Kaplan units,
n<sub>s</sub> &asymp; 2419/H<sup>0.489</sup> = 559 (n<sub>s</sub> = n&radic;P[kW]/H<sup>1.25</sup>; de Siervo &amp; de Leva 1976,
as used in hydropower textbooks) gives 136.5 rpm, rounded to the synchronous speed 3000/22 rpm</td></tr>
<tr><td>D</td><td>4.7 m</td><td>the same statistics' peripheral-speed coefficient
k<sub>u</sub> = 0.79 + 1.61&middot;10<sup>&minus;3</sup>n<sub>s</sub> = 1.69 and D = 84.5&middot;k<sub>u</sub>&radic;H/n</td></tr>
<tr><td>&eta;_r, Q_r</td><td>0.92, 166.4 m<sup>3</sup>/s</td><td>Q_r = P_r/(&rho;gH_r&eta;_r)</td></tr>
<tr><td>H_inertia, J</td><td>3 s, 8.83&middot;10<sup>5</sup> kg&middot;m<sup>2</sup></td><td>hydro generators have H of 2&ndash;4 s
(Kundur, Power System Stability and Control, table 3.2); J = 2HP_r/&omega;<sub>r</sub><sup>2</sup></td></tr>
<tr><td>L_water, A_water, Tw</td><td>60 m, 34 m<sup>2</sup>, 1.50 s</td><td>short low-head intake, spiral case and draft
tube (4.9 m/s at rated flow); T<sub>w</sub> = LQ<sub>r</sub>/(gAH<sub>r</sub>) in the usual 1&ndash;3 s of such units</td></tr>
</table>
<p>The unit quantities at the rated point, n<sub>11</sub> = 143.3 rpm and Q<sub>11</sub> = 1.68 m<sup>0.5</sup>/s, lie in the
range of medium-head Kaplan runners and near the peak of the default
<a href=\"modelica://KaplanHydro.Data.HillChart\">HillChart</a>. <code>kaplantools.turbine.reference</code>
computes the same values. Q_r and Tw are stated as numbers, computed with the
<code>environment</code>'s default constants (a record cannot reach the inner environment); set them
anew when changing P_r, H_r, eta_r or the water passage.</p>
</html>"));
end ReferenceKaplanUnit;
