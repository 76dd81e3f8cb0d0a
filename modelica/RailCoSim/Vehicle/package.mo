within RailCoSim;
package Vehicle "Vehicle dynamics: wheelsets, bogie frames, car body, wheel-rail contact, track terms"
end Vehicle;
