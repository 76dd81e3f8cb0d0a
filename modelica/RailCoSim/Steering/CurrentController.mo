within RailCoSim.Steering;
block CurrentController "Inner loop: torque demand -> dq current references (eq. 4-26, i_d* = 0) -> decoupled PI current control -> limited dq voltage references"
  parameter Real gearRatio(min = 1, start = 200) "reducer ratio motor speed / wheelset relative yaw rate";
  parameter Integer nPolePairs(min = 1, start = 20) "pole pairs of the motor model used by the controller";
  parameter RailCoSim.SI.MagneticFlux psiCtrl(min = 1e-6, start = 0.891) "permanent-magnet flux linkage used by the controller";
  parameter RailCoSim.SI.Inductance LdCtrl(min = 1e-9, start = 0.022) "d-axis inductance used by the controller";
  parameter RailCoSim.SI.Inductance LqCtrl(min = 1e-9, start = 0.022) "q-axis inductance used by the controller";
  parameter RailCoSim.SI.Resistance RCtrl(min = 0, start = 2.6) "stator resistance used by the controller";
  parameter RailCoSim.Steering.Units.AngularFrequency omegaCurrent(min = 1e-6, start = 1000) "closed-loop bandwidth of the current loops";
  parameter RailCoSim.SI.Voltage vLimit(min = 0, start = 346.4) "limit of the dq voltage vector amplitude (V_dc/sqrt(3), linear space-vector modulation)";
  parameter RailCoSim.SI.Time TresetCurrent(min = 1e-6, start = 0.01) "time constant of the integrator reset while disabled";
  final parameter RailCoSim.SI.Resistance kpD = LdCtrl*omegaCurrent "d-axis proportional gain L_d*omega_i (pole-zero cancellation)";
  final parameter RailCoSim.SI.Resistance kpQ = LqCtrl*omegaCurrent "q-axis proportional gain L_q*omega_i (pole-zero cancellation)";
  final parameter RailCoSim.Steering.Units.ResistancePerTime kiCur = RCtrl*omegaCurrent "integral gain R_s*omega_i of both axes";
  input RailCoSim.SI.Torque tau_ref "wheelset yaw-torque demand";
  input RailCoSim.SI.Current i_d "measured d-axis current";
  input RailCoSim.SI.Current i_q "measured q-axis current";
  input RailCoSim.SI.AngularVelocity w_el "electrical angular velocity p*omega_m";
  input Real on(unit = "1") "1 = controller active, 0 = disabled";
  output RailCoSim.SI.Torque T_ref "motor air-gap torque reference tau_ref/ratio";
  output RailCoSim.SI.Current id_ref "d-axis current reference (0: maximum torque per ampere for a surface PMSM)";
  output RailCoSim.SI.Current iq_ref "q-axis current reference, eq. 4-26";
  output RailCoSim.SI.Voltage vd_ref "d-axis voltage reference (limited)";
  output RailCoSim.SI.Voltage vq_ref "q-axis voltage reference (limited)";
  RailCoSim.SI.Voltage vd_unlim "unlimited d-axis voltage";
  RailCoSim.SI.Voltage vq_unlim "unlimited q-axis voltage";
  Real k_lim(unit = "1") "voltage-vector scaling factor, 1 when not limited";
  RailCoSim.SI.Voltage x_d(start = 0, fixed = true) "d-axis integrator state";
  RailCoSim.SI.Voltage x_q(start = 0, fixed = true) "q-axis integrator state";
equation
  T_ref = tau_ref/gearRatio;
  id_ref = 0;
  iq_ref = 2*T_ref/(3*nPolePairs*psiCtrl);
  vd_unlim = kpD*(id_ref - i_d) + x_d - w_el*LqCtrl*i_q;
  vq_unlim = kpQ*(iq_ref - i_q) + x_q + w_el*(LdCtrl*i_d + psiCtrl);
  k_lim = min(1, vLimit/sqrt(vd_unlim^2 + vq_unlim^2 + 1e-6));
  vd_ref = k_lim*vd_unlim;
  vq_ref = k_lim*vq_unlim;
  der(x_d) = if on > 0.5 then kiCur*(id_ref - i_d) + omegaCurrent*(vd_ref - vd_unlim) else -x_d/TresetCurrent;
  der(x_q) = if on > 0.5 then kiCur*(iq_ref - i_q) + omegaCurrent*(vq_ref - vq_unlim) else -x_q/TresetCurrent;
  annotation(Documentation(info = "<html>
<p>Torque to current (thesis eq. 4-26, re-derived from eq. 4-25 with
<i>i<sub>d</sub></i>* = 0): <i>T<sub>e</sub></i> = 3/2 <i>p</i> &psi;<sub>m</sub>
<i>i<sub>q</sub></i> &rArr; <i>i<sub>q</sub></i>* = 2<i>T</i>*/(3<i>p</i>&psi;<sub>m</sub>).</p>
<p>The thesis drives the phases with hysteresis (bang-bang) current control; an
average-value model replaces it by PI control in the rotor frame with decoupling
feed-forward of the rotational voltages (&minus;&omega;<sub>e</sub><i>L<sub>q</sub>i<sub>q</sub></i>,
&omega;<sub>e</sub>(<i>L<sub>d</sub>i<sub>d</sub></i> + &psi;<sub>m</sub>)). With
<i>k<sub>p</sub></i> = <i>L</i>&omega;<sub>i</sub> and <i>k<sub>i</sub></i> =
<i>R<sub>s</sub></i>&omega;<sub>i</sub> the PI zero cancels the winding pole
<i>R<sub>s</sub></i>/<i>L</i> and each current follows its reference as
&omega;<sub>i</sub>/(<i>s</i> + &omega;<sub>i</sub>). &omega;<sub>i</sub> = 1000 rad/s
(160 Hz) instead of the &gt; 1 kHz of a real drive: the eigenvalue &minus;1000 1/s lets
an explicit Dormand&ndash;Prince integrator take steps up to 3 ms, and the current
loop is still 25 times faster than the angle loop. The steady-state power balance
does not depend on this bandwidth.</p>
<p>The voltage vector is limited to <code>vLimit</code> by scaling; the integrators
use back-calculation with gain &omega;<sub>i</sub>, and are reset while disabled.</p>
</html>"));
end CurrentController;
