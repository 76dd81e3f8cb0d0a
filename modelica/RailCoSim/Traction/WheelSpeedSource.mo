within RailCoSim.Traction;
model WheelSpeedSource "Prescribes the wheelset speed at a flange and measures the torque applied to the wheelset"
  RailCoSim.Interfaces.Flange flange "flange moving with the wheelset";
  input RailCoSim.SI.AngularVelocity w "prescribed wheelset spin speed";
  RailCoSim.SI.Torque tau "torque applied to the wheelset through the flange";
equation
  flange.w = w;
  tau = flange.tau;
end WheelSpeedSource;
