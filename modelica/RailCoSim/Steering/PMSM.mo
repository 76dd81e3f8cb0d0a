within RailCoSim.Steering;
model PMSM "Permanent-magnet synchronous motor, dq model in the rotor frame (eqs. 4-23..4-25), speed-form flange"
  parameter Integer polePairs(min = 1, start = 20) "number of pole pairs p (thesis eq. 4-9)";
  parameter RailCoSim.SI.Resistance Rs(min = 0, start = 2.6) "stator phase resistance";
  parameter RailCoSim.SI.Inductance Ld(min = 1e-9, start = 0.022) "d-axis inductance";
  parameter RailCoSim.SI.Inductance Lq(min = 1e-9, start = 0.022) "q-axis inductance";
  parameter RailCoSim.SI.MagneticFlux psiPM(min = 0, start = 0.891) "permanent-magnet flux linkage (amplitude-invariant dq frame)";
  parameter RailCoSim.SI.Time Toff(min = 1e-6, start = 0.001) "decay time constant of the currents while the inverter is blocked";
  RailCoSim.Interfaces.Flange flange "rotor flange (motor shaft)";
  input RailCoSim.SI.Voltage v_d "d-axis stator voltage";
  input RailCoSim.SI.Voltage v_q "q-axis stator voltage";
  input Real on(unit = "1") "1 = inverter switching, 0 = inverter blocked";
  RailCoSim.SI.AngularVelocity w_m "mechanical angular velocity of the rotor";
  RailCoSim.SI.AngularVelocity w_e "electrical angular velocity p*w_m";
  RailCoSim.SI.Current i_d(start = 0, fixed = true) "d-axis stator current";
  RailCoSim.SI.Current i_q(start = 0, fixed = true) "q-axis stator current";
  RailCoSim.SI.Torque T_e "electromagnetic (air-gap) torque, eq. 4-25";
  RailCoSim.SI.Power P_cu "stator copper loss 3/2*Rs*(i_d^2 + i_q^2)";
  RailCoSim.SI.Power P_mag "rate of change of the stored magnetic energy";
  RailCoSim.SI.Energy W_mag "magnetic energy stored in the stator inductances 3/4*(Ld*i_d^2 + Lq*i_q^2)";
  RailCoSim.SI.Power P_el "electrical power into the terminals 3/2*(v_d*i_d + v_q*i_q)";
equation
  w_m = flange.w;
  w_e = polePairs*w_m;
  if on > 0.5 then
    Ld*der(i_d) = v_d - Rs*i_d + w_e*Lq*i_q;
    Lq*der(i_q) = v_q - Rs*i_q - w_e*(Ld*i_d + psiPM);
    T_e = 1.5*polePairs*(psiPM*i_q + (Ld - Lq)*i_d*i_q);
    P_cu = 1.5*Rs*(i_d^2 + i_q^2);
    P_mag = 1.5*(Ld*i_d*der(i_d) + Lq*i_q*der(i_q));
  else
    der(i_d) = -i_d/Toff;
    der(i_q) = -i_q/Toff;
    T_e = 0;
    P_cu = 0;
    P_mag = 0;
  end if;
  W_mag = 0.75*(Ld*i_d^2 + Lq*i_q^2);
  P_el = 1.5*(v_d*i_d + v_q*i_q);
  flange.tau = -T_e "massless rotor: the rotor inertia is referred to the wheelset yaw (see SteeringDrive)";
  annotation(Documentation(info = "<html>
<p>Rotor-frame (dq) equations, amplitude-invariant Park transform, re-derived from
the phase equations <i>v</i> = <i>R<sub>s</sub>i</i> + d&psi;/d<i>t</i> (thesis
eqs. 4-17..4-22; the extracted eqs. 4-23/4-24 drop the subscripts of the inductances):</p>
<pre>  v_d = Rs*i_d + Ld*di_d/dt - w_e*Lq*i_q
  v_q = Rs*i_q + Lq*di_q/dt + w_e*(Ld*i_d + psi_m)
  T_e = 3/2*p*(psi_m*i_q + (Ld - Lq)*i_d*i_q),   w_e = p*w_m</pre>
<p>(eq. 4-27 writes &theta;<sub>e</sub> = <i>p</i>/2 &theta;<sub>m</sub> with <i>p</i> the
pole <em>number</em>; here <i>p</i> is the number of pole <em>pairs</em>, consistent with
eq. 4-9, 50 Hz &times; 60 / 20 = 150 rpm.)</p>
<p>Power balance, exact at every instant:
3/2(<i>v<sub>d</sub>i<sub>d</sub></i> + <i>v<sub>q</sub>i<sub>q</sub></i>) = <code>P_cu</code> + <code>P_mag</code> + <i>T<sub>e</sub></i>&omega;<sub>m</sub>.</p>
<p>Inverter blocked (<code>on</code> = 0): no torque. With the gates off the windings
can only conduct through the freewheeling diodes into the DC link, which stops the
current within <i>L&Icirc;</i>/<i>V</i><sub>dc</sub> &lt; 0.5 ms; the model zeroes torque
and losses at once and relaxes the current states to zero with <code>Toff</code>
(the &lt; 3 J of magnetic energy is neglected). The back-EMF line voltage stays
below 600 V for relative yaw rates below 0.097 rad/s, so no diode current flows while
the actuator is passive.</p>
</html>"));
end PMSM;
