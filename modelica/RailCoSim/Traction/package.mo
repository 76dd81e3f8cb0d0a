within RailCoSim;
package Traction "Traction drive: induction machine, field-oriented control, inverter, DC link, gearbox"
  annotation(Documentation(info = "<html>
<p>Components of the traction drive exported as <code>RailCoSim.TractionDrive</code> (thesis
section 3.3): <code>InductionMachine</code> (dq model, table 3-2),
<code>FieldOrientedController</code> (indirect FOC, eq. 3-42 ... 3-46, PI current loops),
<code>SpeedController</code> (PI with droop and torque limits), <code>AverageInverter</code>
(average-value IGBT inverter with losses), <code>DCLink</code> (eq. 3-55, 3-56),
<code>Gearbox</code> (ratio 1.8, eq. 3-51) and <code>WheelSpeedSource</code>. Mechanics in speed
form through <code>RailCoSim.Interfaces.Flange</code>; the electrical side is an average-value
signal model in dq coordinates (amplitude-invariant transform: dq values are peak phase
values, power = 3/2 v.i).</p>
</html>"));
end Traction;
