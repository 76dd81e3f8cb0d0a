within RailCoSim.Traction;
model Gearbox "Rigid single-stage gearbox with a torque-proportional mesh loss (loss >= 0 in motoring and braking)"
  parameter RailCoSim.Traction.Units.Ratio ratio = 1.8 "speed ratio w_a/w_b (thesis eq. 3-51)";
  parameter RailCoSim.Traction.Units.Efficiency eta = 0.98 "mesh efficiency; typical single-stage helical traction gearbox 0.97 ... 0.985";
  parameter RailCoSim.SI.AngularVelocity w_eps = 0.1 "speed below which the loss fades out smoothly (regularised sign)";
  RailCoSim.Interfaces.Flange flange_a "motor (fast) side";
  RailCoSim.Interfaces.Flange flange_b "wheelset (slow) side";
  RailCoSim.SI.Torque tau_loss "loss torque referred to the motor side";
  RailCoSim.SI.Power P_loss "mesh loss";
equation
  flange_a.w = ratio*flange_b.w;
  tau_loss = (1 - eta)*abs(flange_a.tau)*flange_a.w/sqrt(flange_a.w^2 + w_eps^2);
  flange_b.tau = -ratio*(flange_a.tau - tau_loss);
  P_loss = tau_loss*flange_a.w;
  annotation(Documentation(info = "<html>
<p>The mesh loss torque is (1 - eta)*|tau_a|, always opposing the motion. With tau_a the torque
fed in at the motor side and w_a = ratio*w_b:</p>
<pre>
  tau_wheel = ratio*(tau_a - (1 - eta)*|tau_a|*sign(w_a))
  P_loss    = tau_a*w_a - tau_wheel*w_b = (1 - eta)*|tau_a|*|w_a|  >= 0
</pre>
<p>Motoring: tau_wheel = eta*ratio*tau_a. Braking (power from wheel to motor):
tau_wheel = (2 - eta)*ratio*tau_a, i.e. the motor sees the wheel torque reduced by the
loss; (2 - eta) differs from 1/eta by (1 - eta)^2 (0.04 % at eta = 0.98). sign(w) is
regularised as w/sqrt(w^2 + w_eps^2), so there is no event at standstill and the loss stays
non-negative.</p>
</html>"));
end Gearbox;
