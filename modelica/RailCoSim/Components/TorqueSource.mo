within RailCoSim.Components;
model TorqueSource "Drives a flange with a prescribed torque (signal input)"
  RailCoSim.Interfaces.Flange flange "driven flange";
  input RailCoSim.SI.Torque tau "torque applied to the connected body";
equation
  flange.tau = -tau "cut torque on the source is the reaction of the torque it applies";
end TorqueSource;
