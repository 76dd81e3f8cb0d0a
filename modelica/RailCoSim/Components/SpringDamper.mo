within RailCoSim.Components;
model SpringDamper "Linear torsional spring and damper in parallel; the deflection is a state"
  parameter RailCoSim.SI.RotationalSpringConstant c(start = 1e4) "spring constant";
  parameter RailCoSim.SI.RotationalDampingConstant d(start = 10) "damping constant";
  parameter RailCoSim.SI.Angle phi_rel0 = 0 "initial deflection";
  RailCoSim.Interfaces.Flange flange_a "driving side";
  RailCoSim.Interfaces.Flange flange_b "driven side";
  RailCoSim.SI.Angle phi_rel(start = phi_rel0, fixed = true) "deflection phi_b - phi_a";
  RailCoSim.SI.AngularVelocity w_rel "relative angular velocity w_b - w_a";
  RailCoSim.SI.Torque tau "element torque c*phi_rel + d*w_rel; it acts as +tau on the a-side body and -tau on the b-side body";
  RailCoSim.SI.Power lossPower "power dissipated in the damper (>= 0)";
equation
  w_rel = flange_b.w - flange_a.w;
  der(phi_rel) = w_rel;
  tau = c*phi_rel + d*w_rel;
  flange_b.tau = tau;
  flange_a.tau = -tau;
  lossPower = d*w_rel^2;
  annotation(Documentation(info = "<html><p>With deflection
<code>phi_rel = phi_b - phi_a</code> the element torque is
<code>tau = c phi_rel + d w_rel</code>. The cut torques on the element are
<code>flange_b.tau = tau</code> and <code>flange_a.tau = -tau</code>, so the
element acts with <code>+tau</code> on the a-side body and <code>-tau</code> on
the b-side body: a shaft whose b end lags (<code>phi_rel &lt; 0</code>) pulls
the b end forward and holds the a end back. A shaft driven from a therefore
has <code>tau &lt; 0</code>. Power balance: <code>flange_a.tau*flange_a.w +
flange_b.tau*flange_b.w = -d(c phi_rel^2/2)/dt - d w_rel^2</code>.</p></html>"));
end SpringDamper;
