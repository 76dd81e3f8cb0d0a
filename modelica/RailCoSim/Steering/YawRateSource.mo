within RailCoSim.Steering;
model YawRateSource "Imposes the wheelset yaw rate relative to the bogie on a flange and measures the torque on the wheelset"
  RailCoSim.Interfaces.Flange flange "flange driven at the prescribed speed";
  input RailCoSim.SI.AngularVelocity w_prescribed "prescribed angular velocity (relative yaw rate of the wheelset)";
  RailCoSim.SI.Torque tau_on_body "torque that the connected drive exerts on the wheelset";
equation
  flange.w = w_prescribed;
  tau_on_body = flange.tau;
  annotation(Documentation(info = "<html><p>The cut torque flowing into this
component is the torque the drive applies to the body whose motion is prescribed
(the wheelset); its reaction acts on the bogie frame.</p></html>"));
end YawRateSource;
