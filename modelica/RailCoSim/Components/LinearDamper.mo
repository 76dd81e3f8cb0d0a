within RailCoSim.Components;
model LinearDamper "Speed-proportional resistance torque to ground: tau = -d*w"
  parameter RailCoSim.SI.RotationalDampingConstant d(start = 1) "damping constant";
  RailCoSim.Interfaces.Flange flange "flange";
  RailCoSim.SI.Power lossPower "dissipated power (>= 0)";
equation
  flange.tau = -d*flange.w;
  lossPower = d*flange.w^2;
end LinearDamper;
