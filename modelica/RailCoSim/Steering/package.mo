within RailCoSim;
package Steering "Wheelset steering actuator: PMSM, cascaded position/speed/current control, reducer"
  annotation(Documentation(info = "<html>
<p>Components of the wheelset active-steering actuator (thesis sections 4.2&ndash;4.4),
assembled and exported as <code>RailCoSim.SteeringDrive</code>:</p>
<ul>
<li><code>ReferenceGenerator</code>: pure-rolling lateral reference (eq. 4-1, re-derived with signs);</li>
<li><code>PositionController</code>, <code>AngleController</code>, <code>SpeedController</code>,
<code>CurrentController</code>: the cascaded control of Fig. 4-4, with a yaw-angle loop
inserted between the lateral position loop and the speed loop (see SteeringDrive);</li>
<li><code>PMSM</code>: dq model of the permanent-magnet motor (eqs. 4-23..4-25);</li>
<li><code>Inverter</code>: average-value inverter with conduction and switching losses;</li>
<li><code>Reducer</code>, <code>YawRateSource</code>: 1:200 reducer and the kinematically imposed
relative yaw rate (speed-form flanges);</li>
<li><code>Units</code>: controller-gain types missing from <code>RailCoSim.SI</code>.</li>
</ul>
</html>"));
end Steering;
