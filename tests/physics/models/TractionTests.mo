within;
package TractionTests "Test-only wrappers for tests/physics/test_traction.py"
  model MachineSteadyState "Bare induction machine fed with a balanced sinusoidal voltage at a prescribed slip"
    parameter RailCoSim.SI.Voltage V_hat = 500 "stator phase voltage amplitude (peak)";
    parameter RailCoSim.SI.Frequency f_e = 75 "supply frequency";
    parameter Real slip(unit = "1") = 0.01 "slip (w_e - p*w_m)/w_e; negative = generating";
    parameter Real frame(unit = "1") = 1 "speed of the dq frame in per unit of the supply angular frequency (1 = synchronous, 0 = stator-fixed)";
    constant Real pi = 3.14159265358979 "pi";
    final parameter RailCoSim.SI.AngularVelocity w_e = 2*pi*f_e "supply angular frequency";
    output RailCoSim.SI.Torque T_em "air-gap torque";
    output RailCoSim.SI.Current i_s "stator current amplitude (peak)";
    output RailCoSim.SI.Power P_in "electrical input power";
    output RailCoSim.SI.Power P_loss "machine loss";
    output RailCoSim.SI.Power P_shaft "shaft power";
    RailCoSim.Traction.InductionMachine machine "machine under test (table 3-2 defaults)";
    RailCoSim.Traction.WheelSpeedSource rotor "prescribed rotor speed";
  equation
    rotor.w = (1 - slip)*w_e/machine.p;
    connect(rotor.flange, machine.flange);
    machine.w_frame = frame*w_e;
    machine.v_sd = V_hat*cos((1 - frame)*w_e*time);
    machine.v_sq = V_hat*sin((1 - frame)*w_e*time);
    T_em = machine.T_em;
    i_s = machine.i_s;
    P_in = machine.P_in;
    P_loss = machine.P_loss;
    P_shaft = machine.P_shaft;
    annotation(experiment(StopTime = 1.5, Tolerance = 1e-8, Interval = 0.01));
  end MachineSteadyState;
end TractionTests;
