within RailCoSim;
package Examples "Small examples, exported as FMUs"
end Examples;
