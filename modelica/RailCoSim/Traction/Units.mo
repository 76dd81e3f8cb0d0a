within RailCoSim.Traction;
package Units "Types used by the traction drive that RailCoSim.SI does not declare"
  type Efficiency = Real(quantity = "Efficiency", unit = "1", min = 0, max = 1) "power ratio output/input";
  type Ratio = Real(quantity = "Ratio", unit = "1") "dimensionless ratio (gear ratio, pole pairs, per-unit values)";
  type ResistancePerTime = Real(quantity = "ResistancePerTime", unit = "Ohm/s") "integral gain of a current regulator, V/(A.s)";
  type RotationalStiffness = Real(quantity = "RotationalSpringConstant", unit = "N.m/rad") "integral gain of a speed regulator, N.m per rad of integrated speed error";
  type DampingRate = Real(quantity = "DampingCoefficient", unit = "1/s") "rate constant";
  annotation(Documentation(info = "<html><p>Derived types for the traction drive. The basic SI
types are in <code>RailCoSim.SI</code>; only what that package lacks is declared here.</p></html>"));
end Units;
