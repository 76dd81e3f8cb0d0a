within RailCoSim.Components;
model SpringDamper "Linear torsional spring and damper in parallel; the deflection is a state"
  parameter RailCoSim.SI.RotationalSpringConstant c(start = 1e4) "spring constant";
  parameter RailCoSim.SI.RotationalDampingConstant d(start = 10) "damping constant";
  parameter RailCoSim.SI.Angle phi_rel0 = 0 "initial deflection";
  RailCoSim.Interfaces.Flange flange_a "driving side";
  RailCoSim.Interfaces.Flange flange_b "driven side";
  RailCoSim.SI.Angle phi_rel(start = phi_rel0, fixed = true) "deflection phi_b - phi_a";
  RailCoSim.SI.AngularVelocity w_rel "relative angular velocity w_b - w_a";
  RailCoSim.SI.Torque tau "torque transmitted from a to b";
  RailCoSim.SI.Power lossPower "power dissipated in the damper (>= 0)";
equation
  w_rel = flange_b.w - flange_a.w;
  der(phi_rel) = w_rel;
  tau = c*phi_rel + d*w_rel;
  flange_b.tau = -tau;
  flange_a.tau = tau;
  lossPower = d*w_rel^2;
  annotation(Documentation(info = "<html><p>With deflection
<code>phi_rel = phi_b - phi_a</code> the element torque is
<code>tau = c phi_rel + d w_rel</code>; it acts as <code>+tau</code> on the
a-side body and <code>-tau</code> on the b-side body, so a twisted shaft pulls
the two ends together. Power balance: <code>flange_a.tau*flange_a.w +
flange_b.tau*flange_b.w = -d(c phi_rel^2/2)/dt - d w_rel^2</code>.</p></html>"));
end SpringDamper;
