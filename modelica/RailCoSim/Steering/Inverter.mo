within RailCoSim.Steering;
model Inverter "Average-value three-phase voltage-source inverter fed from a stiff DC supply, with conduction and switching losses"
  parameter RailCoSim.SI.Voltage Vdc(min = 1, start = 600) "DC supply voltage";
  parameter RailCoSim.SI.Voltage Vce0(min = 0, start = 1.0) "threshold voltage of a conducting switch or diode";
  parameter RailCoSim.SI.Resistance rce(min = 0, start = 0.05) "slope resistance of a conducting switch or diode";
  parameter RailCoSim.SI.Frequency fsw(min = 0, start = 10e3) "switching frequency";
  parameter RailCoSim.SI.Energy Esw(min = 0, start = 3e-3) "switching energy Eon + Eoff + Err per switching period at Vsw_ref, Isw_ref";
  parameter RailCoSim.SI.Voltage Vsw_ref(min = 1, start = 600) "reference voltage of the switching-energy datum";
  parameter RailCoSim.SI.Current Isw_ref(min = 1e-3, start = 25) "reference current of the switching-energy datum";
  parameter RailCoSim.SI.Current Ieps(min = 1e-9, start = 1e-3) "regularisation of the current amplitude at zero current";
  input RailCoSim.SI.Voltage vd_ref "d-axis voltage reference";
  input RailCoSim.SI.Voltage vq_ref "q-axis voltage reference";
  input RailCoSim.SI.Current i_d "d-axis phase current";
  input RailCoSim.SI.Current i_q "q-axis phase current";
  input Real on(unit = "1") "1 = switching, 0 = gates blocked";
  output RailCoSim.SI.Voltage v_d "d-axis output voltage (average over a switching period)";
  output RailCoSim.SI.Voltage v_q "q-axis output voltage (average over a switching period)";
  output RailCoSim.SI.Current I_hat "phase-current amplitude";
  output RailCoSim.SI.Power P_ac "power delivered to the motor terminals";
  output RailCoSim.SI.Power P_cond "conduction losses of the six switches and diodes";
  output RailCoSim.SI.Power P_sw "switching losses";
  output RailCoSim.SI.Power P_loss "total inverter loss";
  output RailCoSim.SI.Power P_dc "power drawn from the DC supply";
  output RailCoSim.SI.Current i_dc "current drawn from the DC supply";
equation
  v_d = if on > 0.5 then vd_ref else 0;
  v_q = if on > 0.5 then vq_ref else 0;
  I_hat = sqrt(i_d^2 + i_q^2 + Ieps^2) - Ieps;
  P_ac = 1.5*(v_d*i_d + v_q*i_q);
  P_cond = if on > 0.5 then 3*(Vce0*2/3.141592653589793*I_hat + rce*I_hat^2/2) else 0;
  P_sw = if on > 0.5 then 3*fsw*Esw*(Vdc/Vsw_ref)*(2/3.141592653589793*I_hat/Isw_ref) else 0;
  P_loss = P_cond + P_sw;
  P_dc = P_ac + P_loss;
  i_dc = P_dc/Vdc;
  annotation(Documentation(info = "<html>
<p>Average-value model: over a switching period the leg voltages equal their
references (no PWM ripple), so the dq voltages are the references (already limited
to <i>V</i><sub>dc</sub>/&radic;3 by the controller). Energy balance:
<i>P</i><sub>dc</sub> = <i>V</i><sub>dc</sub><i>i</i><sub>dc</sub> =
3/2(<i>v<sub>d</sub>i<sub>d</sub></i> + <i>v<sub>q</sub>i<sub>q</sub></i>) + <i>P</i><sub>cond</sub> + <i>P</i><sub>sw</sub>.</p>
<p>Losses for sinusoidal phase currents of amplitude <i>&Icirc;</i> =
&radic;(<i>i<sub>d</sub></i>&sup2; + <i>i<sub>q</sub></i>&sup2;): in each leg exactly one
device (switch or diode) conducts the phase current at any time, so per phase the
conduction loss is <i>V</i><sub>ce0</sub>&lang;|<i>i</i>|&rang; + <i>r</i><sub>ce</sub>&lang;<i>i</i>&sup2;&rang;
with &lang;|<i>i</i>|&rang; = 2<i>&Icirc;</i>/&pi; and &lang;<i>i</i>&sup2;&rang; = <i>&Icirc;</i>&sup2;/2;
switching energy scales linearly with blocked voltage and commutated current:
<i>P</i><sub>sw</sub> = 3 <i>f</i><sub>sw</sub><i>E</i><sub>sw</sub>(<i>V</i><sub>dc</sub>/<i>V</i><sub>ref</sub>)(2<i>&Icirc;</i>/&pi;)/<i>I</i><sub>ref</sub>.
Defaults: a 1200 V / 25 A IGBT six-pack (typical data-sheet values
<i>V</i><sub>ce0</sub> &asymp; 1 V, <i>r</i><sub>ce</sub> &asymp; 50 m&Omega;,
<i>E</i><sub>on</sub> + <i>E</i><sub>off</sub> + <i>E</i><sub>rr</sub> &asymp; 3 mJ at 600 V / 25 A),
10 kHz. At the rated point (&Icirc; = 12 A) this gives 34 W + 27 W, an inverter
efficiency of 98.9 %.</p>
<p>The small regularisation <code>Ieps</code> keeps the amplitude differentiable at
zero current and gives exactly <i>&Icirc;</i> = 0 there. Gates blocked
(<code>on</code> = 0): no voltage, no loss.</p>
</html>"));
end Inverter;
