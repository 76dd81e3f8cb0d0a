within RailCoSim;
package Steering "Wheelset steering actuator: PMSM, cascaded position/speed/current control, reducer"
end Steering;
