within RailCoSim;
model SteeringDrive "Wheelset active-steering actuator (one wheelset): pure-rolling reference, cascaded position/angle/speed/current control, PMSM, 1:200 reducer, average-value inverter"
  // Track and wheel geometry: must equal the values used by the vehicle model
  parameter Real lambda(min = 1e-6, unit = "1") = 0.15 "effective wheel conicity (thesis Table A-1: 0.15 or 0.08; bound to the vehicle model's value)";
  parameter RailCoSim.SI.Length r0 = 0.4575 "nominal wheel rolling radius (thesis Table A-1; bound to the vehicle model's value)";
  parameter RailCoSim.SI.Length a = 0.7465 "half of the track gauge (thesis Table A-1; bound to the vehicle model's value)";
  parameter Integer strategy(min = 0, max = 1) = 1 "steering strategy: 1 = pure rolling y* = -a*r0*kappa/lambda (thesis eq. 4-1), 0 = zero reference (centre line)";
  parameter RailCoSim.SI.Length y_ref_max(min = 0) = 0.00923 "limit of |y_ref| (flange clearance delta, thesis Table A-1)";
  // Position and angle loops
  parameter RailCoSim.SI.Velocity V_nom(min = 0.1) = 30 "design forward speed for the position gain (thesis matrix case R = 500 m, 125 mm cant deficiency: about 30 m/s)";
  parameter RailCoSim.Steering.Units.AngularFrequency omega_pos(min = 0) = 7.5 "crossover k_pos*V of the lateral position loop at V_nom (sizing: linear closed-loop analysis, see documentation)";
  parameter RailCoSim.SI.Time Ti_pos(min = 1e-6) = 0.5 "integral time of the position loop (sizing: PI zero at 2 rad/s, below the crossover)";
  parameter Real b_pos(min = 0, max = 1, unit = "1") = 0.6 "set-point weight of the position loop (sizing: overshoot below 7 % for V = 20..60 m/s)";
  parameter RailCoSim.SI.Angle psi_ref_max(min = 0) = 0.01 "limit of the relative yaw-angle reference (4 times the radial-steering angle 1.28 m/500 m)";
  parameter RailCoSim.Steering.Units.RateGain k_angle(min = 0) = 100 "angle loop gain (sizing: 1/10 of the current loop bandwidth)";
  parameter RailCoSim.SI.AngularVelocity w_ref_max(min = 0) = 0.0785 "limit of the relative yaw-rate reference (rated wheelset yaw rate, thesis eq. 4-10)";
  // Speed loop
  parameter RailCoSim.SI.RotationalDampingConstant k_speed(min = 0) = 2e5 "speed loop proportional gain at the wheelset (sizing: below the creep yaw damping 2*f33*a^2/V = 0.28 MN.m.s/rad at 60 m/s)";
  parameter RailCoSim.SI.Time Ti_speed(min = 1e-6) = 0.05 "speed loop integral time (sizing: PI zero at 20 rad/s, below the angle loop bandwidth)";
  parameter RailCoSim.SI.Torque tau_max(min = 0) = 64e3 "yaw-torque limit at the wheelset (thesis eq. 4-8)";
  parameter RailCoSim.SI.Time T_reset(min = 1e-6) = 0.01 "reset / tracking time constant of the controller integrators while disabled (sizing: faster than the loops, slow enough for an explicit integrator)";
  // Current loop
  parameter RailCoSim.Steering.Units.AngularFrequency omega_cur(min = 1e-6) = 1000 "current loop bandwidth (sizing: explicit-integrator friendly, see CurrentController)";
  // Reducer
  parameter Real ratio_gear(min = 1) = 200 "reducer ratio motor speed / relative wheelset yaw rate (thesis eq. 4-11)";
  parameter Real eta_gear(min = 0.5, max = 1, unit = "1") = 0.95 "reducer efficiency at the rated point (assumed: two-stage planetary gear or ball screw)";
  // Motor
  parameter Integer p(min = 1) = 20 "pole pairs (thesis eq. 4-9: 50 Hz at 150 rpm)";
  parameter RailCoSim.SI.AngularVelocity w_m_rated = 15.708 "rated motor speed 150 rpm (thesis eq. 4-9)";
  parameter RailCoSim.SI.Torque T_rated = 320 "rated motor torque = 64 kN.m / 200 (thesis eq. 4-12)";
  parameter RailCoSim.SI.MagneticFlux psi_m = 0.891 "PM flux linkage (sizing: back-EMF amplitude 280 V at 50 Hz, psi_m = 280/314.16)";
  parameter RailCoSim.SI.Resistance R_s = 2.6 "stator resistance (sizing: copper loss 559 W at the rated point, motor efficiency 90 %)";
  parameter RailCoSim.SI.Inductance L_d = 0.022 "d-axis inductance (sizing: w_e*L*i_q = 0.3 of the back-EMF at the rated point; surface PM, L_d = L_q = L_s of eq. 4-23)";
  parameter RailCoSim.SI.Inductance L_q = 0.022 "q-axis inductance (surface PM: equal to L_d)";
  parameter RailCoSim.SI.Inertia J_m = 0.1 "rotor inertia (assumed: typical of a 300 N.m low-speed torque motor); referred to the wheelset, see J_reflected";
  // Inverter and supply
  parameter RailCoSim.SI.Voltage V_dc = 600 "DC supply voltage (auxiliary DC bus, chosen)";
  parameter RailCoSim.SI.Voltage V_ce0 = 1.0 "IGBT/diode threshold voltage (typical 1200 V / 25 A module)";
  parameter RailCoSim.SI.Resistance r_ce = 0.05 "IGBT/diode slope resistance (typical 1200 V / 25 A module)";
  parameter RailCoSim.SI.Frequency f_sw = 10e3 "switching frequency (chosen)";
  parameter RailCoSim.SI.Energy E_sw = 3e-3 "switching energy Eon+Eoff+Err at 600 V / 25 A (typical 1200 V / 25 A module)";
  final parameter RailCoSim.Steering.Units.AngleGainPerLength k_pos = omega_pos/V_nom "position loop gain omega_pos/V_nom";
  final parameter RailCoSim.SI.RotationalDampingConstant d_gear = (1 - eta_gear)*T_rated*ratio_gear/(w_m_rated/ratio_gear) "reducer viscous loss coefficient at the wheelset giving eta_gear at the rated point";
  final parameter RailCoSim.SI.Inertia J_reflected = ratio_gear^2*J_m "motor rotor inertia referred to the wheelset yaw: to be added to the wheelset yaw inertia by the vehicle model";

  input RailCoSim.SI.Length y_w "lateral displacement of the wheelset relative to the track centre line, positive to the left";
  input RailCoSim.SI.Curvature kappa "track curvature at the wheelset, positive for a left-hand curve";
  input RailCoSim.SI.AngularVelocity dpsi_rel "yaw rate of the wheelset relative to its bogie frame, positive counter-clockwise seen from above";
  input Real enable(unit = "1", start = 1) "1 = active, 0 = passive (no torque, no power)";
  output RailCoSim.SI.Torque tau_yaw "yaw torque on the wheelset about the vertical axis, positive counter-clockwise seen from above; the reaction acts on the bogie frame";
  output RailCoSim.SI.Power P_elec "electrical power drawn from the DC supply";
  output RailCoSim.SI.Power P_loss "all actuator losses: motor copper, inverter and reducer";
  output RailCoSim.SI.Length y_ref "lateral position reference (pure rolling: -a*r0*kappa/lambda), positive to the left";
  output RailCoSim.SI.Power P_mech "mechanical power delivered to the wheelset relative yaw motion tau_yaw*dpsi_rel";
  output RailCoSim.SI.Power P_mag "rate of change of the magnetic energy stored in the motor";
  output RailCoSim.SI.Power P_loss_motor "motor copper loss";
  output RailCoSim.SI.Power P_loss_inverter "inverter conduction and switching loss";
  output RailCoSim.SI.Power P_loss_gear "reducer loss";
  output RailCoSim.SI.Torque T_e "motor air-gap torque";
  output RailCoSim.SI.AngularVelocity omega_m "motor speed";
  output RailCoSim.SI.Current i_s "stator current amplitude";
  output RailCoSim.SI.Angle psi_rel "relative yaw angle measured by the actuator (integral of dpsi_rel)";
  output RailCoSim.SI.Angle psi_ref "relative yaw-angle reference of the angle loop";
  output RailCoSim.SI.Torque tau_ref "yaw-torque demand of the speed loop";

  Real en(unit = "1") "enable state: 1 when enable > 0.5, else 0";
  RailCoSim.Steering.ReferenceGenerator reference(conicity = lambda, rollingRadius = r0, halfGauge = a, yLimit = y_ref_max, strategyCode = strategy) "pure-rolling position reference";
  RailCoSim.Steering.PositionController positionLoop(kPos = k_pos, TiPos = Ti_pos, bSet = b_pos, psiLimit = psi_ref_max, TawPos = 0.2*Ti_pos, TtrackPos = T_reset) "lateral position loop";
  RailCoSim.Steering.AngleController angleLoop(kAngle = k_angle, wLimit = w_ref_max) "relative yaw-angle loop";
  RailCoSim.Steering.SpeedController speedLoop(kSpeed = k_speed, TiSpeed = Ti_speed, tauLimit = tau_max, TawSpeed = 0.4*Ti_speed, TresetSpeed = T_reset) "relative yaw-rate loop";
  RailCoSim.Steering.CurrentController currentLoop(gearRatio = ratio_gear, nPolePairs = p, psiCtrl = psi_m, LdCtrl = L_d, LqCtrl = L_q, RCtrl = R_s, omegaCurrent = omega_cur, vLimit = V_dc/sqrt(3), TresetCurrent = T_reset) "torque-to-current and dq current control";
  RailCoSim.Steering.Inverter inverter(Vdc = V_dc, Vce0 = V_ce0, rce = r_ce, fsw = f_sw, Esw = E_sw, Vsw_ref = 600, Isw_ref = 25) "average-value inverter";
  RailCoSim.Steering.PMSM motor(polePairs = p, Rs = R_s, Ld = L_d, Lq = L_q, psiPM = psi_m, Toff = 1/omega_cur) "steering motor";
  RailCoSim.Steering.Reducer reducer(ratio = ratio_gear, dOut = d_gear) "1:200 speed reducer";
  RailCoSim.Steering.YawRateSource wheelset "relative yaw motion of the wheelset (kinematic input)";
initial equation
  psi_rel = 0;
equation
  en = if enable > 0.5 then 1 else 0;
  der(psi_rel) = dpsi_rel;
  // reference and position loop
  reference.kappa_track = kappa;
  y_ref = reference.y_star;
  positionLoop.y_set = y_ref;
  positionLoop.y_meas = y_w;
  positionLoop.psi_meas = psi_rel;
  positionLoop.on = en;
  psi_ref = positionLoop.psi_ref;
  // angle and speed loops
  angleLoop.psi_ref = psi_ref;
  angleLoop.psi_meas = psi_rel;
  speedLoop.w_ref = angleLoop.w_ref;
  speedLoop.w_meas = dpsi_rel;
  speedLoop.on = en;
  tau_ref = speedLoop.tau_ref;
  // current loop, inverter, motor
  currentLoop.tau_ref = tau_ref;
  currentLoop.i_d = motor.i_d;
  currentLoop.i_q = motor.i_q;
  currentLoop.w_el = motor.w_e;
  currentLoop.on = en;
  inverter.vd_ref = currentLoop.vd_ref;
  inverter.vq_ref = currentLoop.vq_ref;
  inverter.i_d = motor.i_d;
  inverter.i_q = motor.i_q;
  inverter.on = en;
  motor.v_d = inverter.v_d;
  motor.v_q = inverter.v_q;
  motor.on = en;
  // drive train: motor -> reducer -> wheelset (speed imposed)
  connect(motor.flange, reducer.flange_a);
  connect(reducer.flange_b, wheelset.flange);
  wheelset.w_prescribed = dpsi_rel;
  // outputs
  tau_yaw = en*wheelset.tau_on_body;
  P_mech = tau_yaw*dpsi_rel;
  P_loss_motor = motor.P_cu;
  P_loss_inverter = inverter.P_loss;
  P_loss_gear = en*reducer.lossPower;
  P_loss = P_loss_motor + P_loss_inverter + P_loss_gear;
  P_mag = motor.P_mag;
  P_elec = inverter.P_dc;
  T_e = motor.T_e;
  omega_m = motor.w_m;
  i_s = inverter.I_hat;
  annotation(
    experiment(StartTime = 0, StopTime = 1, Tolerance = 1e-6, Interval = 0.001),
    Documentation(info = "<html>
<p>One instance per wheelset (four instances of this FMU in a run).</p>
</html>"));
end SteeringDrive;
