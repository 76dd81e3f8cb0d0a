within RailCoSim.Traction;
block SpeedController "PI speed controller with a leaky integrator (static droop), torque limits and back-calculation anti-windup"
  parameter RailCoSim.SI.Torque T_nom = 2860 "nominal motor torque 900 kW/(3000 rpm) (thesis eq. 3-60)";
  parameter RailCoSim.Traction.Units.Ratio T_limit_pu = 1.5 "torque limit in per unit of T_nom (thesis section 3.3.6 d: 150 % of nominal)";
  parameter RailCoSim.SI.AngularVelocity w_base = 314.159 "base speed for the droop: 3000 rpm (table 3-2)";
  parameter RailCoSim.Traction.Units.Ratio droop = 0.001 "static droop: speed drop at nominal torque in per unit of w_base (0.1 %, i.e. 0.314 rad/s motor speed)";
  parameter RailCoSim.SI.Inertia J_design = 782 "inertia seen by the motor used for tuning: (m_axle*r0^2 + J_w)/ratio^2 + J_m with m_axle = (34000 + 2*3000 + 4*1400)/4 kg, r0 = 0.4575 m, J_w = 140 kg.m2 (table A-1), ratio 1.8, J_m = 2.1 kg.m2";
  parameter RailCoSim.SI.AngularVelocity w_s = 4 "speed-loop crossover frequency used for tuning (Kp = J_design*w_s)";
  parameter RailCoSim.SI.Time Ti = 1 "integral time of the PI (4/w_s)";
  final parameter RailCoSim.SI.Torque T_max = T_limit_pu*T_nom "torque limit";
  final parameter RailCoSim.SI.RotationalDampingConstant Kp = J_design*w_s "proportional gain";
  final parameter RailCoSim.Traction.Units.RotationalStiffness Ki = Kp/Ti "integral gain";
  final parameter RailCoSim.SI.RotationalDampingConstant K_dc = T_nom/(droop*w_base) "static (DC) gain: steady-state torque per rad/s of speed error";
  final parameter RailCoSim.SI.Time T_leak = (K_dc - Kp)/Ki "time constant of the integrator leak, chosen so that Kp + Ki*T_leak = K_dc";
  final parameter RailCoSim.SI.Time T_aw = Ti "back-calculation anti-windup time constant";
  input RailCoSim.SI.AngularVelocity w_ref "motor speed reference";
  input RailCoSim.SI.AngularVelocity w "measured motor speed";
  output RailCoSim.SI.Torque T_ref "torque reference, limited to +-T_max";
  RailCoSim.SI.Torque x(start = 0) "integral state";
  RailCoSim.SI.Torque T_unsat "torque reference before limiting";
  RailCoSim.SI.AngularVelocity e "speed error w_ref - w";
equation
  e = w_ref - w;
  T_unsat = Kp*e + x;
  T_ref = min(T_max, max(-T_max, T_unsat));
  der(x) = Ki*e - x/T_leak + (T_ref - T_unsat)/T_aw;
  annotation(Documentation(info = "<html>
<h4>Why not a pure PI</h4>
<p>Four drives, each with a PI on its own wheel speed, are coupled through one vehicle. Their
speeds differ by creep and rolling radius, so the four errors cannot all vanish; pure
integrators then have no unique equilibrium (their sum is fixed by the running resistance,
their distribution drifts and one axle can end up braking against another). The integrator
here leaks: dx/dt = Ki*e - x/T_leak, so in steady state x = Ki*T_leak*e and the drive has the
static characteristic</p>
<pre>  T = K_dc*(w_ref - w),   K_dc = Kp + Ki*T_leak = T_nom/(droop*w_base)</pre>
<p>Each drive's equilibrium is unique and the axles share load like generators on droop.
Steady-state speed error: e = T/K_dc, i.e. 0.1 % of 3000 rpm (0.314 rad/s) at nominal torque,
0.13 % of the speed reference at 60 m/s (236 rad/s motor speed), 0.2 % at 1.5*T_nom; inside the
0.5 % requirement at every speed above 20 m/s for nominal torque.</p>
<p>Load sharing (test <code>test_four_drives_on_one_vehicle_share_load</code>: four drives
on one car, linear creep 2*f33, wheel radii r0*(1 + [0.5, -0.5, 0.25, -0.25]e-3), 20 kN
running resistance at 50 m/s): with the droop the wheel forces settle at 7.8, 2.2, 6.4 and
3.6 kN. Pure integrators would have to hold every wheel at exactly w*, which forces
20, -10, 12.5 and -2.5 kN: two axles braking against the other two.</p>
<p>Tuning: with J_design the open loop Kp/(J s) crosses over at w_s = 4 rad/s; Ti = 1 s
places the PI zero at w_s/4. T_leak = (K_dc - Kp)/Ki = 1.9 s. The loop stays stable for a
slipping wheelset (inertia about 45 kg.m2 at the motor: crossover 70 rad/s, still 4x below
the current loop).</p>
</html>"));
end SpeedController;
