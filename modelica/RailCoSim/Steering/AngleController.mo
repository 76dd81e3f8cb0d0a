within RailCoSim.Steering;
block AngleController "Middle loop: P from the relative yaw-angle error to a relative yaw-rate reference"
  parameter RailCoSim.Steering.Units.RateGain kAngle(start = 40) "proportional gain (bandwidth of the angle loop)";
  parameter RailCoSim.SI.AngularVelocity wLimit(min = 0, start = 0.0785) "limit of the yaw-rate reference (rated wheelset yaw rate, thesis eq. 4-10)";
  input RailCoSim.SI.Angle psi_ref "yaw-angle reference relative to the bogie";
  input RailCoSim.SI.Angle psi_meas "measured yaw angle relative to the bogie";
  output RailCoSim.SI.AngularVelocity w_ref "yaw-rate reference relative to the bogie (limited)";
equation
  w_ref = max(-wLimit, min(wLimit, kAngle*(psi_ref - psi_meas)));
  annotation(Documentation(info = "<html><p>The servo position loop of the thesis'
cascade (Fig. 4-4), closed on the motor angle: the measured relative yaw angle is the
motor encoder angle divided by the reducer ratio. Together with the PI speed loop it
acts on the wheelset yaw dynamics as a PID with derivative on the measurement
(proportional <i>k</i><sub>&omega;</sub><i>k</i><sub>angle</sub> + <i>k</i><sub>&omega;</sub>/<i>T</i><sub>&omega;</sub>,
derivative <i>k</i><sub>&omega;</sub>, integral <i>k</i><sub>&omega;</sub><i>k</i><sub>angle</sub>/<i>T</i><sub>&omega;</sub>),
which is stable for every positive yaw inertia, damping and stiffness of the plant.</p></html>"));
end AngleController;
