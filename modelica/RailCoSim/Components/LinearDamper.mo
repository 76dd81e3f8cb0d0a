within RailCoSim.Components;
model LinearDamper "Speed-proportional resistance to ground: the connected body feels -d*w"
  parameter RailCoSim.SI.RotationalDampingConstant d(start = 1) "damping constant";
  RailCoSim.Interfaces.Flange flange "flange";
  RailCoSim.SI.Power lossPower "dissipated power (>= 0)";
equation
  flange.tau = d*flange.w "torque needed to turn the damper; its reaction -d*w brakes the body";
  lossPower = d*flange.w^2;
end LinearDamper;
