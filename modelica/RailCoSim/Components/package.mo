within RailCoSim;
package Components "Rotational mechanical components"
end Components;
