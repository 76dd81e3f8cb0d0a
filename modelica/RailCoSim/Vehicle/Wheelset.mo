within RailCoSim.Vehicle;
model Wheelset "Solid-axle wheelset with conical wheels: lateral, yaw and spin dynamics and wheel-rail contact"
  parameter RailCoSim.SI.Mass m = 1400 "wheelset mass (table A-1)";
  parameter RailCoSim.SI.Inertia I_z = 915 "yaw moment of inertia (table A-1)";
  parameter RailCoSim.SI.Inertia I_spin = 140 "spin moment of inertia of the axle incl. the inertia of the drive referred to it (I_wy + ratio^2 J_motor, eq. 3-11)";
  parameter RailCoSim.SI.Length half_gauge = 0.7465 "half distance between the contact points a (table A-1)";
  parameter RailCoSim.SI.Length r_nominal = 0.4575 "nominal rolling radius r0 (table A-1)";
  parameter Real conicity = 0.15 "equivalent conicity lambda (table A-1)";
  parameter RailCoSim.SI.Force f11_ref = 10.2e6 "lateral creep coefficient at the reference load (table A-1)";
  parameter RailCoSim.SI.Force f33_ref = 15e6 "longitudinal creep coefficient at the reference load (table A-1)";
  parameter Real mu_friction = 0.15 "coefficient of friction (table A-1)";
  parameter RailCoSim.SI.Force N_ref = 55917 "wheel normal load for which f11 and f33 are given (eq. 3-17)";
  parameter RailCoSim.SI.Mass m_load = 11400 "static mass carried by the wheelset, m_c/4 + m_b/2 + m_w (section 3.2.3)";
  parameter RailCoSim.SI.TranslationalSpringConstant K_rail = 2.0e7 "lateral rail stiffness at flange contact (eq. 3-23)";
  parameter RailCoSim.SI.Length delta_f = 0.00923 "flange clearance (table A-1)";
  parameter RailCoSim.SI.Velocity V_min = 0.5 "speed below which creepages are regularised";
  parameter Real beta_eps = 1e-6 "regularisation of |F'|/(mu N) at zero creepage: keeps the derivative finite (force error < 4e-7)";
  parameter RailCoSim.SI.Acceleration g = 9.81 "gravitational acceleration";
  parameter RailCoSim.SI.Length y0 = 0 "initial lateral displacement";
  parameter RailCoSim.SI.Angle psi0 = 0 "initial yaw angle";
  parameter RailCoSim.SI.AngularVelocity omega0 = 80 "initial spin speed";

  RailCoSim.Interfaces.Flange axle "axle flange: spin speed and drive torque (after the gearbox)";

  // signals from the vehicle (set by equations in the enclosing model)
  input RailCoSim.SI.Velocity V "vehicle speed along the track";
  input RailCoSim.SI.Acceleration dV "time derivative of V";
  input RailCoSim.SI.Curvature kappa "track curvature at the wheelset (> 0: left-hand curve)";
  input Real dkappa_ds(unit = "1/m2") "rate of change of curvature along the track";
  input RailCoSim.SI.Angle phi "cant angle at the wheelset (> 0: right rail higher)";
  input RailCoSim.SI.Length y_irr "lateral alignment of the track under the wheelset";
  input RailCoSim.SI.Force F_susp "lateral force of the primary suspension on the wheelset";
  input RailCoSim.SI.Torque M_susp "yaw moment of the primary suspension on the wheelset";
  input RailCoSim.SI.Torque tau_steer "yaw torque of the steering actuator on the wheelset";

  RailCoSim.SI.Length y(start = y0, fixed = true) "lateral displacement w.r.t. the track centre line (> 0: left)";
  RailCoSim.SI.Velocity v(start = 0, fixed = true) "lateral velocity";
  RailCoSim.SI.Angle psi(start = psi0, fixed = true) "yaw angle w.r.t. the track tangent";
  RailCoSim.SI.AngularVelocity w(start = 0, fixed = true) "yaw rate w.r.t. the track tangent";
  RailCoSim.SI.AngularVelocity omega(start = omega0, fixed = true) "spin speed";

  RailCoSim.SI.Length y_rel "lateral displacement w.r.t. the (irregular) rails";
  RailCoSim.SI.Length r_l "rolling radius of the left wheel";
  RailCoSim.SI.Length r_r "rolling radius of the right wheel";
  RailCoSim.SI.Angle gamma_c "contact angle of the cone";
  RailCoSim.SI.Angle phi_w "roll angle of the wheelset relative to the track plane";
  RailCoSim.SI.Force W "axle load normal to the track plane";
  RailCoSim.SI.Force N "normal force per wheel";
  RailCoSim.SI.Force N_ly "lateral component of the left normal force";
  RailCoSim.SI.Force N_ry "lateral component of the right normal force";
  RailCoSim.SI.Velocity Vc "speed used in the creepage denominators";
  Real xi_x_l "longitudinal creepage, left wheel";
  Real xi_x_r "longitudinal creepage, right wheel";
  Real xi_y "lateral creepage (both wheels)";
  Real load_factor "(N/N_ref)^(2/3), eq. 3-17";
  RailCoSim.SI.Force Fx_l "longitudinal creep force on the left wheel";
  RailCoSim.SI.Force Fx_r "longitudinal creep force on the right wheel";
  RailCoSim.SI.Force Fy_l "lateral creep force on the left wheel";
  RailCoSim.SI.Force Fy_r "lateral creep force on the right wheel";
  Real alpha_l "saturation factor, left wheel";
  Real alpha_r "saturation factor, right wheel";
  RailCoSim.SI.Length flange_gap "penetration of the flange beyond the clearance (0 inside the dead band)";
  RailCoSim.SI.Force F_flange "flange contact force on the wheelset (eq. 3-23)";
  RailCoSim.SI.Force F_X "longitudinal (track direction) contact force on the wheelset";
  RailCoSim.SI.Force F_Y "lateral creep force on the wheelset in track axes";
  RailCoSim.SI.Torque M_creep "yaw moment of the longitudinal creep forces";
  RailCoSim.SI.Torque M_grav "yaw moment of the normal forces of the yawed wheelset";
  RailCoSim.SI.Power P_contact "power dissipated in the two contact patches (>= 0, eq. 3-68)";
  RailCoSim.SI.Energy E_pot "potential energy: gravitational stiffness and flange spring";
  RailCoSim.SI.Power P_frame "power of the moving-frame terms (centrifugal, cant, curve rotation) on this wheelset";
equation
  // contact geometry of a conical wheelset on knife-edge rails
  y_rel = y - y_irr;
  r_l = r_nominal + conicity*y_rel;
  r_r = r_nominal - conicity*y_rel;
  gamma_c = atan(conicity);
  phi_w = conicity*y_rel/half_gauge;
  W = m_load*g*cos(phi);
  N = W/(2*cos(gamma_c));
  N_ly = -N*sin(gamma_c + phi_w);
  N_ry = N*sin(gamma_c - phi_w);
  // creepages (eqs. 3-13, 3-14; spin creep is left out: see documentation)
  Vc = max(V, V_min);
  xi_x_l = (V + psi*v - half_gauge*(w + V*kappa) - omega*r_l)/Vc;
  xi_x_r = (V + psi*v + half_gauge*(w + V*kappa) - omega*r_r)/Vc;
  xi_y = (v - V*psi)/Vc;
  // Kalker linear creep with load scaling (3-16, 3-17), Johnson-Vermeulen saturation (3-18..3-20)
  load_factor = (N/N_ref)^(2/3);
  alpha_l = RailCoSim.Vehicle.johnsonVermeulen(sqrt(((f33_ref*xi_x_l)^2 + (f11_ref*xi_y)^2)*load_factor^2/(mu_friction*N)^2 + beta_eps^2));
  alpha_r = RailCoSim.Vehicle.johnsonVermeulen(sqrt(((f33_ref*xi_x_r)^2 + (f11_ref*xi_y)^2)*load_factor^2/(mu_friction*N)^2 + beta_eps^2));
  Fx_l = -alpha_l*load_factor*f33_ref*xi_x_l;
  Fx_r = -alpha_r*load_factor*f33_ref*xi_x_r;
  Fy_l = -alpha_l*load_factor*f11_ref*xi_y;
  Fy_r = -alpha_r*load_factor*f11_ref*xi_y;
  // flange contact: dead-band spring (3-23)
  flange_gap = if y_rel > delta_f then y_rel - delta_f elseif y_rel < -delta_f then y_rel + delta_f else 0;
  F_flange = -K_rail*flange_gap;
  // resultants in track axes
  F_X = Fx_l + Fx_r - psi*(Fy_l + Fy_r);
  F_Y = Fy_l + Fy_r + psi*(Fx_l + Fx_r);
  M_creep = -half_gauge*(Fx_l - Fx_r);
  M_grav = -half_gauge*psi*(N_ly - N_ry);
  // equations of motion in the track-following frame (3-4, 3-5, 3-11)
  der(y) = v;
  m*der(v) = F_Y + N_ly + N_ry + F_flange + F_susp + m*(g*sin(phi) - V^2*kappa*cos(phi));
  der(psi) = w;
  I_z*der(w) = M_creep + M_grav + M_susp + tau_steer - I_z*(dV*kappa + V^2*dkappa_ds);
  axle.w = omega;
  I_spin*der(omega) = axle.tau - (r_l*Fx_l + r_r*Fx_r);
  // energy
  P_contact = -Vc*(Fx_l*xi_x_l + Fx_r*xi_x_r + (Fy_l + Fy_r)*xi_y);
  E_pot = W*half_gauge/conicity*(1 - cos(phi_w)) + 0.5*K_rail*flange_gap^2 - 0.5*half_gauge*W*conicity*psi^2;
  P_frame = m*(g*sin(phi) - V^2*kappa*cos(phi))*v - I_z*(dV*kappa + V^2*dkappa_ds)*w - V*kappa*M_creep;
  annotation(Documentation(info = "<html>
<p>Axes: x forward along the track, y to the left, z up; yaw positive counter-clockwise
seen from above. <code>y</code> and <code>psi</code> are measured in a frame that follows
the track centre line at the wheelset (curvature <code>kappa &gt; 0</code> for a left-hand
curve, cant <code>phi &gt; 0</code> when the right (outer) rail is higher).</p>
<h4>Contact geometry</h4>
<p>Conical wheels of conicity <code>lambda</code> on knife-edge rails: rolling radii
<code>r_l,r = r0 &plusmn; lambda y_rel</code> (<code>y_rel = y - y_irr</code> relative to the
rails), contact angle <code>delta = atan(lambda)</code>, wheelset roll relative to the track
<code>phi_w = lambda y_rel/a</code>. The normal forces are perpendicular to the wheel
surfaces, which roll with the wheelset (eq. 3-21): <code>N_ly = -N sin(delta + phi_w)</code>,
<code>N_ry = N sin(delta - phi_w)</code>; the vertical balance
<code>N (cos(delta+phi_w) + cos(delta-phi_w)) = W</code> gives <code>N = W/(2 cos delta)</code>
(to first order; eq. 3-22). Their sum <code>-W sin(phi_w)</code> is the gravitational
stiffness <code>W lambda/a</code>, derived from the potential
<code>W (a/lambda)(1 - cos phi_w)</code> (the work of lifting the axle load). The axle load
<code>W = m_load g cos(phi)</code> is the static share of the vehicle; the vehicle's own
lateral gravity and centrifugal components are carried by each body separately (trap noted
in SPEC §5).</p>
<h4>Creepages (re-derived, cf. eqs. 3-13..3-15 and appendix C)</h4>
<p>The wheelset centre moves with <code>V</code> along the track and <code>v</code> across
it; the wheelset frame turns with the absolute yaw rate <code>w + V kappa</code> and spins
with <code>omega</code> about its axle. The slip velocity of the wheel material at the left
contact point (at <code>+a</code>) relative to the rail is, in wheelset axes and to first
order in small angles,
<code>v_x = V + psi v - a (w + V kappa) - omega r_l</code>, <code>v_y = v - V psi</code>;
at the right contact point <code>+a</code> becomes <code>-a</code>. Divided by <code>V</code>
these are the creepages. For <code>kappa &gt; 0</code> the left wheel is on the inside: pure
rolling (<code>xi_x = 0</code> on both wheels with <code>psi = w = 0</code>) requires
<code>r_r - r_l = 2 a kappa r0</code>, i.e. <code>y* = -a r0 kappa/lambda</code>
(eq. 4-1: the wheelset moves towards the outside of the curve) and <code>omega = V/r0</code>
exactly. The lateral rail alignment <code>y_irr</code> moves the contact geometry; its rate
<code>V dy_irr/ds</code> cancels against the change of the angle of attack in the lateral
creepage and is therefore not needed. The <code>sec(delta)</code> factor of the lateral
creepage in the contact plane (&lt; 1.2 % for lambda &le; 0.15) and spin creepage are left
out: with conical wheels the spin creepage is dominated by the constant term
<code>&#8723;lambda/r0</code>, whose lateral forces cancel between the wheels, and table A-1
gives no spin coefficient f22 for a consistent spin moment; without it the energy
dissipated would not be positive definite.</p>
<h4>Creep forces</h4>
<p>Kalker's linear coefficients scaled with the normal load, <code>f = (N/N_ref)^(2/3) f*</code>
(eq. 3-17), <code>F' = -f xi</code> (3-16), saturated per wheel with
<code>beta = |F'|/(mu N)</code> and <code>F = alpha(beta) F'</code> (3-18..3-20).</p>
<h4>Equations of motion</h4>
<p>With the contact forces resolved into track axes (<code>F_X = &Sigma;F_x - psi &Sigma;F_y</code>,
<code>F_Y = &Sigma;F_y + psi &Sigma;F_x</code> - the transpose of the velocity transformation,
which keeps the power balance exact),</p>
<pre>
m dv/dt   = F_Y + N_ly + N_ry + F_flange + F_susp + m (g sin phi - V^2 kappa cos phi)   (3-4)
I_z dw/dt = -a (Fx_l - Fx_r) - a psi (N_ly - N_ry) + M_susp + tau_steer - I_z d(V kappa)/dt   (3-5, 4-3)
I_spin d(omega)/dt = tau_axle - (r_l Fx_l + r_r Fx_r)                                (3-11)
</pre>
<p>The last term of the yaw equation is the angular acceleration of the track frame
(non-zero in transitions). <code>P_contact = -V &Sigma;(F xi)</code> is the power dissipated in
the contact patches (eq. 3-68 in time form); with <code>F = -alpha f xi</code> it equals
<code>V &Sigma; alpha f xi^2 &ge; 0</code>. The flange force is the dead-band spring of
eq. 3-23 (restoring, so negative for <code>y_rel &gt; delta_f</code>).</p></html>"));
end Wheelset;
