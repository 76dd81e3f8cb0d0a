within RailCoSim.Steering;
model Reducer "Rigid speed reducer (motor -> wheelset relative yaw) with viscous loss sized from the rated efficiency"
  parameter Real ratio(min = 1, start = 200) "speed ratio motor / output (thesis eq. 4-11)";
  parameter RailCoSim.SI.RotationalDampingConstant dOut(min = 0, start = 0) "viscous loss coefficient referred to the output shaft";
  RailCoSim.Interfaces.Flange flange_a "input flange (motor side)";
  RailCoSim.Interfaces.Flange flange_b "output flange (wheelset side)";
  RailCoSim.SI.Power lossPower "power dissipated in the reducer (>= 0)";
equation
  flange_a.w = ratio*flange_b.w;
  0 = ratio*flange_a.tau + flange_b.tau - dOut*flange_b.w;
  lossPower = dOut*flange_b.w^2;
  annotation(Documentation(info = "<html><p>Massless, rigid: the input speed is
<code>ratio</code> times the output speed. Power balance
<code>flange_a.tau*flange_a.w + flange_b.tau*flange_b.w = lossPower</code> with a viscous
loss <i>d</i>&omega;&sup2; (the <i>B</i>&omega;<sub>m</sub> term of thesis eq. 4-18).
A viscous law is smooth and adds damping, unlike a load-dependent (Coulomb-type)
efficiency whose sign switch at zero speed would be a stiff, event-rich
non-linearity at the holding point; <code>dOut</code> is sized so that the reducer
efficiency is the catalogue value at the rated point (see SteeringDrive).</p></html>"));
end Reducer;
