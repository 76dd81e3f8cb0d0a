within RailCoSim;
package Interfaces "Connectors"
end Interfaces;
