within RailCoSim.Interfaces;
connector Flange "Rotational flange in speed form: angular velocity (potential) and torque (flow)"
  RailCoSim.SI.AngularVelocity w "absolute angular velocity of the flange";
  flow RailCoSim.SI.Torque tau "cut torque acting on the component, positive into it";
  annotation(Documentation(info = "<html><p>The power flowing into a component through a
flange is <code>tau*w</code>. Speed form (instead of angle form) keeps compliant
couplings index 1: see the package documentation.</p></html>"));
end Flange;
