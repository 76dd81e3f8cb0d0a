within RailCoSim.Traction;
block FieldOrientedController "Indirect rotor-flux-oriented control: current references, slip frequency, decoupled PI current regulators"
  parameter RailCoSim.SI.Resistance Rs_c = 6.97e-3 "stator resistance known to the controller (table 3-2)";
  parameter RailCoSim.SI.Resistance Rr_c = 4.718e-3 "rotor resistance known to the controller (table 3-2)";
  parameter RailCoSim.SI.Inductance Lls_c = 0.0205e-3 "stator leakage inductance known to the controller (table 3-2)";
  parameter RailCoSim.SI.Inductance Llr_c = 0.3027e-3 "rotor leakage inductance known to the controller (table 3-2)";
  parameter RailCoSim.SI.Inductance Lm_c = 8.46e-3 "magnetising inductance known to the controller (table 3-2)";
  parameter RailCoSim.Traction.Units.Ratio p_c = 2 "pole pairs known to the controller (table 3-2)";
  parameter RailCoSim.SI.MagneticFlux psi_ref = 0.9 "rotor flux reference: sized so that at 250 km/h (3-50) and nominal torque the stator voltage (539 V peak) stays inside the linear modulation limit V_dc/sqrt(3) = 577 V";
  parameter RailCoSim.SI.MagneticFlux psi_min = 0.05 "lower bound of the flux estimate used as divisor";
  parameter RailCoSim.SI.Current i_max = 2000 "stator q-current reference limit (peak); 1.5*nominal torque needs 1646 A at psi_ref";
  parameter RailCoSim.SI.AngularVelocity w_c = 300 "current-loop bandwidth (closed loop ~ 1/(1+s/w_c)): 10x above the speed loop, slow enough for an explicit integrator at 1 ms communication steps";
  final parameter RailCoSim.SI.Inductance Ls_c = Lls_c + Lm_c "stator self inductance";
  final parameter RailCoSim.SI.Inductance Lr_c = Llr_c + Lm_c "rotor self inductance";
  final parameter RailCoSim.SI.Time Tr_c = Lr_c/Rr_c "rotor time constant Lr/Rr (thesis eq. 3-43)";
  final parameter RailCoSim.SI.Inductance sigmaLs_c = Ls_c - Lm_c^2/Lr_c "stator transient inductance sigma*Ls";
  final parameter RailCoSim.SI.Resistance Rsig_c = Rs_c + Rr_c*(Lm_c/Lr_c)^2 "transient resistance Rs + Rr*(Lm/Lr)^2";
  final parameter Real kT(unit = "N.m/(Wb.A)") = 1.5*p_c*Lm_c/Lr_c "torque constant: T = kT*psi_r*i_sq";
  final parameter RailCoSim.SI.Resistance Kp_i = sigmaLs_c*w_c "current PI proportional gain sigma*Ls*w_c (pole-zero cancellation)";
  final parameter RailCoSim.Traction.Units.ResistancePerTime Ki_i = Rsig_c*w_c "current PI integral gain Rsig*w_c";
  final parameter RailCoSim.SI.Time T_aw = Kp_i/Ki_i "back-calculation anti-windup time constant of the current PIs";
  input RailCoSim.SI.Torque T_ref "electromagnetic torque reference from the speed controller";
  input RailCoSim.SI.AngularVelocity w_m "measured mechanical rotor speed";
  input RailCoSim.SI.Current i_sd "measured stator d-axis current (peak)";
  input RailCoSim.SI.Current i_sq "measured stator q-axis current (peak)";
  input RailCoSim.SI.Voltage v_sd "stator d-axis voltage actually applied by the inverter (after limiting)";
  input RailCoSim.SI.Voltage v_sq "stator q-axis voltage actually applied by the inverter (after limiting)";
  output RailCoSim.SI.Voltage v_sd_ref "stator d-axis voltage reference to the inverter";
  output RailCoSim.SI.Voltage v_sq_ref "stator q-axis voltage reference to the inverter";
  output RailCoSim.SI.AngularVelocity w_e "electrical speed of the estimated rotor-flux frame (thesis eq. 3-46)";
  output RailCoSim.SI.MagneticFlux psi_r(start = psi_ref) "estimated rotor flux, d component in the controller frame (thesis eq. 3-43 plus the rotation term)";
  RailCoSim.SI.MagneticFlux psi_rq(start = 0) "estimated rotor flux, q component in the controller frame (zero when oriented)";
  output RailCoSim.SI.Current i_sd_ref "stator d-current reference (thesis eq. 3-44)";
  output RailCoSim.SI.Current i_sq_ref "stator q-current reference (thesis eq. 3-42)";
  output RailCoSim.SI.AngularVelocity w_sl "slip frequency (thesis eq. 3-45)";
  RailCoSim.SI.Voltage x_d(start = 0) "integral state of the d-current PI";
  RailCoSim.SI.Voltage x_q(start = 0) "integral state of the q-current PI";
  RailCoSim.SI.Voltage v_sd_ff "d-axis decoupling feed-forward";
  RailCoSim.SI.Voltage v_sq_ff "q-axis decoupling feed-forward";
protected
  RailCoSim.SI.MagneticFlux psi_div "flux estimate bounded below, used as divisor";
equation
  der(psi_r) = (Lm_c*i_sd - psi_r)/Tr_c + w_sl*psi_rq;
  der(psi_rq) = (Lm_c*i_sq - psi_rq)/Tr_c - w_sl*psi_r;
  psi_div = max(psi_r, psi_min);
  i_sd_ref = psi_ref/Lm_c;
  i_sq_ref = min(i_max, max(-i_max, T_ref/(kT*psi_div)));
  w_sl = Lm_c*i_sq/(Tr_c*psi_div);
  w_e = p_c*w_m + w_sl;
  v_sd_ff = -w_e*sigmaLs_c*i_sq - Lm_c/Lr_c*(p_c*w_m*psi_rq + psi_r/Tr_c);
  v_sq_ff = w_e*sigmaLs_c*i_sd + Lm_c/Lr_c*(p_c*w_m*psi_r - psi_rq/Tr_c);
  v_sd_ref = Kp_i*(i_sd_ref - i_sd) + x_d + v_sd_ff;
  v_sq_ref = Kp_i*(i_sq_ref - i_sq) + x_q + v_sq_ff;
  der(x_d) = Ki_i*(i_sd_ref - i_sd) + (v_sd - v_sd_ref)/T_aw;
  der(x_q) = Ki_i*(i_sq_ref - i_sq) + (v_sq - v_sq_ref)/T_aw;
  annotation(Documentation(info = "<html>
<h4>Indirect field orientation (thesis eq. 3-42 ... 3-46, re-derived)</h4>
<p>In a frame aligned with the rotor flux (psi_rq = 0) the rotor equation of
<code>InductionMachine</code> with i_r = (psi_r - Lm*i_s)/Lr gives</p>
<pre>
  Tr d(psi_r)/dt = Lm*i_sd - psi_r                     (3-43, Tr = Lr/Rr)
  w_sl = w_e - p*w_m = Lm*i_sq/(Tr*psi_r)              (3-45)
  T_em = 3/2 p (Lm/Lr) psi_r i_sq                      (=> 3-42: i_sq* = 2/3 1/p Lr/Lm T*/psi_r)
  i_sd* = psi_r*/Lm                                   (3-44)
  theta_e = integral of (p*w_m + w_sl) dt              (3-46; the thesis omits p: w_m there is electrical)
</pre>
<p>The controller frame is the integral of <code>w_e</code>; the machine model is written in the
same frame, so the angle itself is not needed. With exact machine parameters the actual rotor
flux aligns with d and the steady-state torque equals the reference exactly.</p>
<p><b>Flux model.</b> Eq. 3-43 is the d component of the rotor equation only under perfect
orientation. The controller integrates the full current model in its own frame from the
measured currents,</p>
<pre>  Tr d(psi_r)/dt = Lm*i_s - psi_r - j*w_sl*Tr*psi_r   (both components psi_r, psi_rq)</pre>
<p>which with exact parameters reproduces the machine's rotor flux, including the transient
q component. A first version used only eq. 3-43 and fed back psi_rq = 0: the unmodelled
back-EMF p*w_m*(Lm/Lr)*psi_rq (about 36 V for psi_rq = 0.08 Wb) disturbed the current loops,
and in regenerative braking at 60 m/s the flux-orientation oscillation at the slip
frequency (lightly damped, 1/Tr = 0.54 1/s) grew through the speed loop. With the full model
in the feed-forward the current plant is exactly first order, and a step of i_sq* with the
matching slip step leaves the oriented flux undisturbed.</p>
<p><b>Slip from the measured current.</b> Eq. 3-45 is evaluated with the measured i_sq instead
of i_sq* (equal in steady state). Then the q component of the flux model obeys
Tr d(psi_rq)/dt = -psi_rq: the frame stays locked to the modelled rotor flux while the current
loop settles. With i_sq* the 3 ms current-loop lag rotated the frame against the flux and
the flux dropped by 2.5 % after a torque step, recovering only with Tr = 1.9 s.</p>
<h4>Current regulators</h4>
<p>With psi_s = sigma*Ls*i_s + (Lm/Lr)*psi_r and the rotor equation above the stator equation
becomes</p>
<pre>  v_s = Rsig i_s + sigma Ls di_s/dt + j w_e sigma Ls i_s + (Lm/Lr)(j p w_m - 1/Tr) psi_r</pre>
<p>(psi_r complex: psi_r + j*psi_rq).</p>
<p>with Rsig = Rs + Rr (Lm/Lr)^2. The cross-coupling and back-EMF terms are fed forward
(<code>v_sd_ff</code>, <code>v_sq_ff</code>), leaving the first-order plant
1/(Rsig + sigma Ls s), which PI regulators with Kp = sigma*Ls*w_c and Ki = Rsig*w_c turn into a
first-order closed loop of bandwidth w_c (pole-zero cancellation). Back-calculation anti-windup
(time constant Kp/Ki) acts when the inverter limits the voltage. The thesis (figure 3-32) uses
hysteresis current control with a 20 kHz switching limit; an average-value model needs a
continuous regulator instead, and w_c = 300 rad/s keeps the model non-stiff.</p>
</html>"));
end FieldOrientedController;
