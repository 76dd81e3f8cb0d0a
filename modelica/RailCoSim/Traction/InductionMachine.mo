within RailCoSim.Traction;
model InductionMachine "Squirrel-cage induction machine: dq model in a frame rotating at w_frame, flux linkages as states, massless rotor"
  parameter RailCoSim.SI.Resistance Rs = 6.97e-3 "stator resistance per phase (thesis table 3-2)";
  parameter RailCoSim.SI.Resistance Rr = 4.718e-3 "rotor resistance per phase, referred to the stator (thesis table 3-2)";
  parameter RailCoSim.SI.Inductance Lls = 0.0205e-3 "stator leakage inductance (thesis table 3-2)";
  parameter RailCoSim.SI.Inductance Llr = 0.3027e-3 "rotor leakage inductance, referred to the stator (thesis table 3-2)";
  parameter RailCoSim.SI.Inductance Lm = 8.46e-3 "magnetising (mutual) inductance (thesis table 3-2)";
  parameter RailCoSim.Traction.Units.Ratio p = 2 "number of pole pairs (thesis table 3-2)";
  parameter RailCoSim.SI.RotationalDampingConstant B = 0.08 "viscous friction coefficient of the rotor bearings (thesis table 3-2, 'friction 0.08 N.m.s')";
  parameter RailCoSim.SI.MagneticFlux psi_s_start = 0 "start value of the stator d-axis flux linkage (guess when initialised in steady state)";
  parameter RailCoSim.SI.MagneticFlux psi_r_start = 0 "start value of the rotor d-axis flux linkage (guess when initialised in steady state)";
  final parameter RailCoSim.SI.Inductance Ls = Lls + Lm "stator self inductance Ls = Lls + Lm";
  final parameter RailCoSim.SI.Inductance Lr = Llr + Lm "rotor self inductance Lr = Llr + Lm";
  final parameter Real D(unit = "H2") = Ls*Lr - Lm^2 "determinant of the inductance matrix [Ls Lm; Lm Lr]";
  RailCoSim.Interfaces.Flange flange "rotor shaft (speed form)";
  input RailCoSim.SI.Voltage v_sd "stator d-axis voltage (peak phase value, amplitude-invariant transform)";
  input RailCoSim.SI.Voltage v_sq "stator q-axis voltage (peak phase value, amplitude-invariant transform)";
  input RailCoSim.SI.AngularVelocity w_frame "electrical angular velocity of the dq reference frame";
  RailCoSim.SI.MagneticFlux psi_sd(start = psi_s_start) "stator d-axis flux linkage";
  RailCoSim.SI.MagneticFlux psi_sq(start = 0) "stator q-axis flux linkage";
  RailCoSim.SI.MagneticFlux psi_rd(start = psi_r_start) "rotor d-axis flux linkage";
  RailCoSim.SI.MagneticFlux psi_rq(start = 0) "rotor q-axis flux linkage";
  RailCoSim.SI.Current i_sd "stator d-axis current (peak)";
  RailCoSim.SI.Current i_sq "stator q-axis current (peak)";
  RailCoSim.SI.Current i_rd "rotor d-axis current referred to the stator (peak)";
  RailCoSim.SI.Current i_rq "rotor q-axis current referred to the stator (peak)";
  RailCoSim.SI.Current i_s "stator current space-vector magnitude = peak phase current";
  RailCoSim.SI.AngularVelocity w_m "mechanical rotor speed";
  RailCoSim.SI.AngularVelocity w_r "electrical rotor speed p*w_m";
  RailCoSim.SI.Torque T_em "electromagnetic (air-gap) torque on the rotor";
  RailCoSim.SI.Torque T_fric "bearing friction torque B*w_m";
  RailCoSim.SI.Power P_in "electrical power into the stator terminals 3/2*(v_sd*i_sd + v_sq*i_sq)";
  RailCoSim.SI.Power P_cu_s "stator copper loss 3/2*Rs*(i_sd^2 + i_sq^2)";
  RailCoSim.SI.Power P_cu_r "rotor copper loss 3/2*Rr*(i_rd^2 + i_rq^2)";
  RailCoSim.SI.Power P_fric "friction loss B*w_m^2";
  RailCoSim.SI.Power P_loss "total machine loss P_cu_s + P_cu_r + P_fric (iron loss not modelled)";
  RailCoSim.SI.Power P_shaft "mechanical power delivered at the shaft (T_em - T_fric)*w_m";
  RailCoSim.SI.Energy W_mag "magnetic field energy 3/4*(psi_s.i_s + psi_r.i_r)";
equation
  // currents from flux linkages: [psi_s; psi_r] = [Ls Lm; Lm Lr]*[i_s; i_r] per axis
  i_sd = (Lr*psi_sd - Lm*psi_rd)/D;
  i_sq = (Lr*psi_sq - Lm*psi_rq)/D;
  i_rd = (Ls*psi_rd - Lm*psi_sd)/D;
  i_rq = (Ls*psi_rq - Lm*psi_sq)/D;
  // voltage equations in the frame rotating at w_frame (short-circuited rotor cage)
  der(psi_sd) = v_sd - Rs*i_sd + w_frame*psi_sq;
  der(psi_sq) = v_sq - Rs*i_sq - w_frame*psi_sd;
  der(psi_rd) = -Rr*i_rd + (w_frame - w_r)*psi_rq;
  der(psi_rq) = -Rr*i_rq - (w_frame - w_r)*psi_rd;
  // torque from the power balance (see documentation)
  T_em = 1.5*p*(psi_sd*i_sq - psi_sq*i_sd);
  w_m = flange.w;
  w_r = p*w_m;
  T_fric = B*w_m;
  // massless rotor: the shaft carries T_em - T_fric; the cut torque on the machine is its reaction
  flange.tau = -(T_em - T_fric);
  i_s = sqrt(i_sd^2 + i_sq^2);
  P_in = 1.5*(v_sd*i_sd + v_sq*i_sq);
  P_cu_s = 1.5*Rs*(i_sd^2 + i_sq^2);
  P_cu_r = 1.5*Rr*(i_rd^2 + i_rq^2);
  P_fric = T_fric*w_m;
  P_loss = P_cu_s + P_cu_r + P_fric;
  P_shaft = (T_em - T_fric)*w_m;
  W_mag = 0.75*(psi_sd*i_sd + psi_sq*i_sq + psi_rd*i_rd + psi_rq*i_rq);
  annotation(Documentation(info = "<html>
<h4>Model</h4>
<p>Space vectors use the <em>amplitude-invariant</em> Clarke/Park transform (thesis eq. 3-34,
3-36 scaled by 2/3), so d and q quantities are peak phase values and the three-phase power is
3/2 times the dq dot product. In a frame turning at the electrical angular velocity
<code>w_frame</code> (thesis eq. 3-35) the voltage equations are (thesis eq. 3-37, 3-38, with the
rotor cage short-circuited, v_r = 0):</p>
<pre>
  v_s = Rs*i_s + d(psi_s)/dt + j*w_frame*psi_s
  0   = Rr*i_r + d(psi_r)/dt + j*(w_frame - p*w_m)*psi_r
  psi_s = Ls*i_s + Lm*i_r,   psi_r = Lm*i_s + Lr*i_r,   Ls = Lls + Lm,  Lr = Llr + Lm
</pre>
<p>The extracted thesis eq. 3-39 is garbled (it writes Ls + Lm where Ls is meant to be the
leakage inductance, and mixes d/q indices); the flux equations above are the standard ones of
the T equivalent circuit (Krause et al.). The four flux linkages are the states; the currents
follow from inverting the 2x2 inductance matrix per axis (determinant D = Ls*Lr - Lm^2).</p>
<h4>Torque (re-derived; thesis eq. 3-40 has a sign/index error)</h4>
<p>With j*psi = (-psi_q, psi_d), Re(j*w*psi*conj(i)) = w*(psi_d*i_q - psi_q*i_d). Multiplying the
stator and rotor equations by 3/2*conj(i) and adding:</p>
<pre>
  3/2 Re(v_s conj(i_s)) = 3/2 Rs|i_s|^2 + 3/2 Rr|i_r|^2 + dW_mag/dt
                         + 3/2 w_frame (psi_sd i_sq - psi_sq i_sd)
                         + 3/2 (w_frame - p w_m)(psi_rd i_rq - psi_rq i_rd)
</pre>
<p>Because psi_sd*i_sq - psi_sq*i_sd = Lm*(i_rd*i_sq - i_rq*i_sd) = -(psi_rd*i_rq - psi_rq*i_rd),
the w_frame terms cancel and the remainder p*w_m*3/2*(psi_sd*i_sq - psi_sq*i_sd) is the
mechanical power T_em*w_m, so</p>
<pre>  T_em = 3/2 p (psi_sd i_sq - psi_sq i_sd) = 3/2 p Lm (i_sq i_rd - i_sd i_rq)</pre>
<p>independent of the frame. In steady state with slip s = (w_e - p w_m)/w_e this reduces to the
equivalent-circuit torque 3 p |I_r,rms|^2 (Rr/s)/w_e (checked in
<code>tests/physics/test_traction.py</code>).</p>
<h4>Mechanics</h4>
<p>The rotor is massless here: the drive is rigidly geared to the wheelset, so the rotor
inertia (2.1 kg.m2, table 3-2) is referred to the wheelset in the vehicle model (thesis eq. 3-11:
J_eff = J_w + ratio^2*J_m). The shaft carries T_em - B*w_m (thesis eq. 3-41 without the
inertia term). Losses: stator and rotor copper and viscous friction; iron losses are not
modelled (table 3-2 gives no core-loss resistance).</p>
</html>"));
end InductionMachine;
