within RailCoSim.Examples;
model DrivenShaft "Motor rotor -> compliant shaft -> wheelset with speed-proportional resistance"
  input RailCoSim.SI.Torque tau_motor(start = 500) "motor air-gap torque";
  output RailCoSim.SI.AngularVelocity w_motor "motor speed";
  output RailCoSim.SI.AngularVelocity w_wheel "wheelset speed";
  output RailCoSim.SI.Torque tau_shaft "torque transmitted by the shaft from motor to wheelset (positive when driving)";
  output RailCoSim.SI.Power P_loss "power dissipated in shaft damping and resistance";
  RailCoSim.Components.TorqueSource motor;
  RailCoSim.Components.Inertia rotor(J = 8.5);
  RailCoSim.Components.SpringDamper shaft(c = 2.0e5, d = 150);
  RailCoSim.Components.Inertia wheelset(J = 160);
  RailCoSim.Components.LinearDamper resistance(d = 12);
equation
  motor.tau = tau_motor;
  connect(motor.flange, rotor.flange_a);
  connect(rotor.flange_b, shaft.flange_a);
  connect(shaft.flange_b, wheelset.flange_a);
  connect(wheelset.flange_b, resistance.flange);
  w_motor = rotor.w;
  w_wheel = wheelset.w;
  tau_shaft = -shaft.tau;
  P_loss = shaft.lossPower + resistance.lossPower;
  annotation(
    experiment(StartTime = 0, StopTime = 10, Tolerance = 1e-8, Interval = 0.01),
    Documentation(info = "<html><p>Plot <code>w_motor</code>, <code>w_wheel</code> and
<code>tau_shaft</code>: the shaft oscillation decays and both speeds approach
<code>tau_motor/d</code>.</p></html>"));
end DrivenShaft;
