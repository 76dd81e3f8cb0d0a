within;
package RunTests "Test-only FMUs for the main job"
  model FailingTraction "TractionDrive interface whose torque becomes NaN after 1 s (fault injection)"
    input Real omega_wheel(unit = "rad/s", start = 0) "wheelset spin speed";
    input Real v_ref(unit = "m/s", start = 0) "speed reference";
    output Real tau_wheel(unit = "N.m") "torque on the axle: sqrt(1 - time), NaN after 1 s";
    output Real P_elec(unit = "W") "electrical power";
  equation
    tau_wheel = 300*sqrt(1 - time);
    P_elec = tau_wheel*omega_wheel;
  end FailingTraction;
end RunTests;
