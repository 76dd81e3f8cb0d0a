within RailCoSim.Traction;
block AverageInverter "Average-value two-level IGBT inverter: voltage limit from the DC link, conduction and switching losses, DC current from the power balance"
  parameter RailCoSim.SI.Voltage V_ce0 = 1.0 "device threshold voltage (IGBT and diode taken equal): 1700 V / 1400 A class module, V_CEsat about 2.0 V and V_F about 1.8 V at 1400 A, 125 degC (e.g. Infineon FF1400R17IP4 datasheet level)";
  parameter RailCoSim.SI.Resistance r_on = 0.7e-3 "device slope resistance: (2.0 V - 1.0 V)/1400 A, same module class";
  parameter RailCoSim.SI.Energy E_sw_ref = 1.0 "switching energy per switching period and phase, E_on + E_off + E_rec, at V_sw_ref and I_sw_ref (about 0.43 + 0.38 + 0.22 J for the same module class)";
  parameter RailCoSim.SI.Voltage V_sw_ref = 900 "DC voltage at which E_sw_ref is specified";
  parameter RailCoSim.SI.Current I_sw_ref = 1400 "collector current at which E_sw_ref is specified";
  parameter RailCoSim.SI.Frequency f_sw = 1000 "switching frequency, typical of large traction inverters (0.5 ... 1.5 kHz)";
  parameter RailCoSim.Traction.Units.Ratio m_max = 1.0 "maximum modulation: |v| <= m_max*V_dc/sqrt(3) (space-vector PWM linear range; overmodulation not modelled)";
  parameter RailCoSim.SI.Voltage v_small = 1e-3 "regularisation of the voltage magnitude used as divisor";
  constant Real pi = 3.14159265358979 "pi";
  input RailCoSim.SI.Voltage v_sd_ref "d-axis voltage reference (peak)";
  input RailCoSim.SI.Voltage v_sq_ref "q-axis voltage reference (peak)";
  input RailCoSim.SI.Voltage V_dc "DC-link voltage";
  input RailCoSim.SI.Current i_sd "stator d-axis current (peak)";
  input RailCoSim.SI.Current i_sq "stator q-axis current (peak)";
  output RailCoSim.SI.Voltage v_sd "d-axis voltage applied to the machine";
  output RailCoSim.SI.Voltage v_sq "q-axis voltage applied to the machine";
  output RailCoSim.SI.Current i_dc "current drawn from the DC link";
  output RailCoSim.SI.Power P_ac "AC power delivered to the machine 3/2*(v_sd*i_sd + v_sq*i_sq)";
  output RailCoSim.SI.Power P_loss "inverter loss P_cond + P_sw";
  output RailCoSim.SI.Power P_cond "conduction loss of the six devices";
  output RailCoSim.SI.Power P_sw "switching loss of the six devices";
  output RailCoSim.SI.Voltage v_max "largest phase voltage amplitude available, m_max*V_dc/sqrt(3)";
  output RailCoSim.Traction.Units.Ratio k_lim "|v| applied / |v| requested (1 = not limiting)";
  RailCoSim.SI.Voltage v_sq_max "q-axis voltage left inside the limit circle";
  RailCoSim.SI.Current i_s "phase current amplitude";
  RailCoSim.SI.Current i_avg "rectified mean of a phase current 2/pi*i_s";
equation
  v_max = m_max*V_dc/sqrt(3);
  // d-axis (flux) priority: the flux keeps its voltage, q gets what is left of the circle
  v_sd = max(-v_max, min(v_max, v_sd_ref));
  v_sq_max = sqrt(max(v_max^2 - v_sd^2, 0));
  v_sq = max(-v_sq_max, min(v_sq_max, v_sq_ref));
  k_lim = sqrt(v_sd^2 + v_sq^2)/max(sqrt(v_sd_ref^2 + v_sq_ref^2), v_small);
  i_s = sqrt(i_sd^2 + i_sq^2);
  i_avg = 2/pi*i_s;
  P_cond = 3*(V_ce0*i_avg + r_on*i_s^2/2);
  P_sw = 3*f_sw*E_sw_ref*(V_dc/V_sw_ref)*(i_avg/I_sw_ref);
  P_loss = P_cond + P_sw;
  P_ac = 1.5*(v_sd*i_sd + v_sq*i_sq);
  i_dc = (P_ac + P_loss)/V_dc;
  annotation(Documentation(info = "<html>
<p>No PWM: the machine receives the fundamental of the modulated voltage, i.e. the reference,
limited to the circle |v| &lt;= m_max*V_dc/sqrt(3) with d-axis priority: v_sd is kept (limited
to the circle radius) and v_sq is clipped to what remains. Uniform scaling of both components
was tried first: at 75 m/s and 5 kN.m wheel load it let the flux collapse and the torque
fell to 4 % of the reference; with d priority the flux is held and the torque is limited by
the available q voltage.</p>
<h4>Losses per phase leg with sinusoidal current of amplitude i_s</h4>
<p>At every instant the phase current flows through exactly one device of its leg (upper or
lower IGBT, or the antiparallel diode). With IGBT and diode modelled by the same threshold
V_ce0 and slope r_on the conduction loss of a leg is independent of modulation index and
power factor:</p>
<pre>  P_cond = 3*(V_ce0*mean|i| + r_on*mean(i^2)) = 3*(V_ce0*2 i_s/pi + r_on*i_s^2/2)</pre>
<p>Switching energy scales linearly with the blocked voltage and the switched current
(datasheet-level approximation), one turn-on, one turn-off and one diode recovery per period:</p>
<pre>  P_sw = 3*f_sw*E_sw_ref*(V_dc/V_sw_ref)*(mean|i|/I_sw_ref)</pre>
<p>At 900 kW (i_s about 1100 A) the loss is about 5 kW, an inverter efficiency near 99.4 %.
DC side: V_dc*i_dc = P_ac + P_loss (lossless energy storage in the average model).</p>
</html>"));
end AverageInverter;
