within RailCoSim.Traction;
model DCLink "DC-link capacitor fed from a DC voltage source behind a resistance"
  parameter RailCoSim.SI.Voltage V_supply = 1000 "supply (rectifier) DC voltage 1.35*740 V (thesis eq. 3-55)";
  parameter RailCoSim.SI.Resistance R_supply = 0.02 "source resistance of supply, transformer and rectifier: 18 V (1.8 %) drop at 900 A (900 kW); R*C = 0.6 ms";
  parameter RailCoSim.SI.Capacitance C = 0.03 "DC-link capacitance (thesis eq. 3-56)";
  input RailCoSim.SI.Current i_dc "current drawn by the inverter";
  RailCoSim.SI.Voltage V_dc(start = V_supply) "DC-link (capacitor) voltage";
  RailCoSim.SI.Current i_supply "current delivered by the supply";
  RailCoSim.SI.Power P_supply "power delivered by the ideal supply source V_supply*i_supply";
  RailCoSim.SI.Power P_loss "loss in the supply resistance";
  RailCoSim.SI.Energy W_C "energy stored in the capacitor";
equation
  i_supply = (V_supply - V_dc)/R_supply;
  C*der(V_dc) = i_supply - i_dc;
  P_supply = V_supply*i_supply;
  P_loss = R_supply*i_supply^2;
  W_C = 0.5*C*V_dc^2;
  annotation(Documentation(info = "<html>
<p>The rectified supply (thesis eq. 3-55: 1.35*740 V = 1000 V) is an ideal DC source behind
R_supply; the capacitor is sized by thesis eq. 3-56 (0.03 F). Regenerated power is assumed
to be accepted by the supply (receptive line; the braking chopper of section 3.3.6 b is
not modelled).</p>
<p>Stability with the constant-power inverter load (incremental resistance -V^2/P, about
-1.1 Ohm at 900 kW): the DC-link pole is -(1/R_supply - P/V_dc^2)/C, about -1630 1/s, stable for
R_supply &lt; V^2/P, and fast enough to settle within a communication step, slow enough for an
explicit Runge-Kutta step of a few milliseconds.</p>
</html>"));
end DCLink;
