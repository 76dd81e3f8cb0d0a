within RailCoSim.Steering;
block SpeedController "Yaw-rate loop: PI from the relative yaw-rate error to the wheelset torque demand, torque limit, anti-windup"
  parameter RailCoSim.SI.RotationalDampingConstant kSpeed(start = 2e5) "proportional gain, wheelset torque per yaw-rate error";
  parameter RailCoSim.SI.Time TiSpeed(min = 1e-6, start = 0.05) "integral time";
  parameter RailCoSim.SI.Torque tauLimit(min = 0, start = 64e3) "torque limit at the wheelset (thesis eq. 4-8)";
  parameter RailCoSim.SI.Time TawSpeed(min = 1e-6, start = 0.02) "anti-windup (back-calculation) time constant";
  parameter RailCoSim.SI.Time TresetSpeed(min = 1e-6, start = 0.01) "time constant of the integrator reset while disabled";
  input RailCoSim.SI.AngularVelocity w_ref "yaw-rate reference relative to the bogie";
  input RailCoSim.SI.AngularVelocity w_meas "measured yaw rate relative to the bogie";
  input Real on(unit = "1") "1 = controller active, 0 = disabled";
  output RailCoSim.SI.Torque tau_ref "wheelset yaw-torque demand (limited)";
  output RailCoSim.SI.Torque tau_unlim "unlimited controller output";
  RailCoSim.SI.Torque x_speed(start = 0, fixed = true) "integrator state";
equation
  tau_unlim = kSpeed*(w_ref - w_meas) + x_speed;
  tau_ref = max(-tauLimit, min(tauLimit, tau_unlim));
  der(x_speed) = if on > 0.5 then kSpeed/TiSpeed*(w_ref - w_meas) + (tau_ref - tau_unlim)/TawSpeed
                 else -x_speed/TresetSpeed;
  annotation(Documentation(info = "<html><p>The speed loop of the thesis (Fig. 4-6), written
on the wheelset side of the reducer (the motor speed is <code>ratio</code> times the
relative yaw rate). The plant is the wheelset yaw admittance
1/(<i>I s</i> + <i>c</i> + <i>k</i>/<i>s</i>) with the creep yaw damping
<i>c</i> = 2<i>f</i><sub>33</sub><i>a</i>&sup2;/<i>V</i> (0.56 MN.m.s/rad at 30 m/s) and the
primary yaw stiffness <i>k</i>. The gain <i>k</i><sub>&omega;</sub> is kept below
<i>c</i> at every operating speed (0.28 MN.m.s/rad at 60 m/s), so the loop never
becomes inertia-dominated and the delayed feedback through a 1 ms co-simulation step
stays well damped (<i>k</i><sub>&omega;</sub><i>h</i>/<i>I</i> &lt; 0.22 for
<i>I</i> = 915 kg.m&sup2;). The integral state is reset to zero while disabled;
back-calculation prevents windup against the torque limit.</p></html>"));
end SpeedController;
