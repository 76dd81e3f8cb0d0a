within RailCoSim.Components;
model Inertia "Rigid rotor: J*der(w) = flange_a.tau + flange_b.tau"
  parameter RailCoSim.SI.Inertia J(start = 1) "moment of inertia";
  RailCoSim.Interfaces.Flange flange_a "left flange";
  RailCoSim.Interfaces.Flange flange_b "right flange";
  RailCoSim.SI.Angle phi(start = 0, fixed = true) "rotation angle";
  RailCoSim.SI.AngularVelocity w(start = 0, fixed = true) "angular velocity";
equation
  flange_a.w = w;
  flange_b.w = w;
  der(phi) = w;
  J*der(w) = flange_a.tau + flange_b.tau;
  annotation(Documentation(info = "<html><p>Newton's second law for rotation; both cut
torques act on the rotor (flow into the component is positive).</p></html>"));
end Inertia;
