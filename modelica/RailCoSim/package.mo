within;
package RailCoSim "Rail vehicle co-simulation library: vehicle dynamics, traction and steering drives"
  annotation(Documentation(info = "<html>
<p>Standard Modelica 3.x, self-contained (no Modelica Standard Library).
Acausal components inside the library; causal inputs and outputs only at the
exported models (see <code>modelica/exports.txt</code>).</p>
<p>Rotational connectors are in <em>speed form</em> (angular velocity as
potential, torque as flow). Compliant elements carry their deflection as a
state, so no component differentiates a variable that is algebraically tied to
a state: every system stays index 1 without index reduction, which the
embedded compiler (pymoca + CasADi) does not perform.</p>
</html>"));
end RailCoSim;
