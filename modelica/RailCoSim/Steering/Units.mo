within RailCoSim.Steering;
package Units "Derived SI types used by the steering actuator that RailCoSim.SI does not define"
  type AngleGainPerLength = Real(quantity = "AnglePerLength", unit = "rad/m") "gain from a lateral displacement to a yaw angle";
  type RateGain = Real(quantity = "RateGain", unit = "1/s") "gain from an angle error to an angular-velocity reference";
  type AngularFrequency = Real(quantity = "AngularFrequency", unit = "rad/s") "angular frequency (loop bandwidth)";
  type ResistancePerTime = Real(quantity = "ResistancePerTime", unit = "Ohm/s") "integral gain of a current controller (V per A.s)";
  type CurvatureGain = Real(quantity = "Length2", unit = "m2") "gain from a curvature to a lateral displacement";
  annotation(Documentation(info = "<html><p>Types for controller gains whose units are not
in <code>RailCoSim.SI</code>. The types are declared here (and not in SI.mo) so
that the steering package stays self-contained.</p></html>"));
end Units;
