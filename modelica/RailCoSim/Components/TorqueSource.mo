within RailCoSim.Components;
model TorqueSource "Drives a flange with a prescribed torque (signal input)"
  RailCoSim.Interfaces.Flange flange "driven flange";
  input RailCoSim.SI.Torque tau "torque applied to the flange";
equation
  flange.tau = tau;
end TorqueSource;
