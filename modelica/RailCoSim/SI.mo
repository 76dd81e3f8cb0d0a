within RailCoSim;
package SI "SI types used by RailCoSim (units per ISO 80000)"
  type Angle = Real(quantity = "Angle", unit = "rad");
  type AngularVelocity = Real(quantity = "AngularVelocity", unit = "rad/s");
  type Torque = Real(quantity = "Torque", unit = "N.m");
  type Inertia = Real(quantity = "MomentOfInertia", unit = "kg.m2", min = 0);
  type RotationalSpringConstant = Real(quantity = "RotationalSpringConstant", unit = "N.m/rad");
  type RotationalDampingConstant = Real(quantity = "RotationalDampingConstant", unit = "N.m.s/rad");
  type Power = Real(quantity = "Power", unit = "W");
  type Energy = Real(quantity = "Energy", unit = "J");
  type Time = Real(quantity = "Time", unit = "s");
end SI;
