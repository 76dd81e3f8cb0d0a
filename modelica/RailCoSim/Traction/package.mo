within RailCoSim;
package Traction "Traction drive: induction machine, field-oriented control, inverter, DC link, gearbox"
end Traction;
