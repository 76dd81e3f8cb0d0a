within RailCoSim.Steering;
block PositionController "Outer loop: PI from the lateral position error to a relative yaw-angle reference"
  parameter RailCoSim.Steering.Units.AngleGainPerLength kPos(start = 0.25) "proportional gain, yaw angle per lateral error";
  parameter RailCoSim.SI.Time TiPos(min = 1e-6, start = 0.5) "integral time of the position loop";
  parameter Real bSet(min = 0, max = 1, unit = "1", start = 0.6) "set-point weight of the proportional part (2-DOF PI: less overshoot on reference steps, same disturbance rejection)";
  parameter RailCoSim.SI.Angle psiLimit(min = 0, start = 0.01) "limit of the yaw-angle reference (relative to the bogie)";
  parameter RailCoSim.SI.Time TawPos(min = 1e-6, start = 0.1) "anti-windup (back-calculation) time constant";
  parameter RailCoSim.SI.Time TtrackPos(min = 1e-6, start = 0.01) "time constant with which the integrator tracks the measured angle while disabled";
  input RailCoSim.SI.Length y_set "lateral position reference";
  input RailCoSim.SI.Length y_meas "measured lateral position of the wheelset";
  input RailCoSim.SI.Angle psi_meas "measured yaw angle of the wheelset relative to the bogie";
  input Real on(unit = "1") "1 = controller active, 0 = disabled";
  output RailCoSim.SI.Angle psi_ref "yaw-angle reference relative to the bogie (limited)";
  output RailCoSim.SI.Angle psi_unlim "unlimited controller output";
  RailCoSim.SI.Angle x_pos(start = 0, fixed = true) "integrator state";
  RailCoSim.SI.Length e_y "lateral position error y_set - y_meas";
equation
  e_y = y_set - y_meas;
  psi_unlim = kPos*(bSet*y_set - y_meas) + x_pos;
  psi_ref = max(-psiLimit, min(psiLimit, psi_unlim));
  der(x_pos) = if on > 0.5 then kPos/TiPos*e_y + (psi_ref - psi_unlim)/TawPos
               else (psi_meas - kPos*(bSet*y_set - y_meas) - x_pos)/TtrackPos;
  annotation(Documentation(info = "<html>
<p>Plant seen by this loop: the lateral velocity of a wheelset relative to the track
is, to first order in the creepages and for forward speed <i>V</i> &gt; 0,
<i>dy</i>/<i>dt</i> &asymp; <i>V</i>&psi;<sub>t</sub> (lateral creepage
&xi;<sub>y</sub> = <i>y'</i>/<i>V</i> &minus; &psi;<sub>t</sub> is kept small by the
large lateral creep coefficient 2<i>f</i><sub>11</sub> = 20 MN, time constant
<i>m<sub>w</sub>V</i>/(2<i>f</i><sub>11</sub>) &asymp; 2 ms), where &psi;<sub>t</sub>
is the yaw angle relative to the track. The yaw angle is therefore the actuating
variable of the lateral position: an integrator with gain <i>V</i>. A yaw-<em>rate</em>
reference (the thesis' position&rarr;speed cascade, Fig. 4-4) would make the plant a
double integrator <i>V</i>/<i>s</i>&sup2;, which a P or PI controller cannot
stabilise; hence this PI produces a yaw-<em>angle</em> reference, which the
angle loop (<code>AngleController</code>, the classical servo position loop on the
motor angle) and the speed loop follow.</p>
<p>With the P part alone, the crossover of this loop is <i>k</i><sub>pos</sub><i>V</i>.
The integral part removes the steady-state error caused by the bogie's own yaw
angle relative to the track (&psi;<sub>t</sub> = &psi;<sub>rel</sub> + &psi;<sub>b,t</sub>)
and by any drift of the integrated relative yaw angle.</p>
<p>The proportional part acts on <code>bSet*y_set - y_meas</code> (set-point weighting):
the zero that a PI adds to the reference path of this type-2 loop (the plant is an
integrator) is moved, which reduces the overshoot after a reference step from about
17 % to 5 %, while the response to disturbances (bogie yaw, creep forces) is that of
the full PI.</p>
<p>While disabled the integrator tracks <code>psi_meas - kPos*(bSet*y_set - y_meas)</code>, so that at
switch-on <code>psi_ref</code> = <code>psi_meas</code> (bumpless start, no windup).</p>
</html>"));
end PositionController;
