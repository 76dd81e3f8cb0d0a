package Linear "Test models: linear equation blocks"
  model ReluctanceNetwork
    "Moving-coil actuator's magnetic network at a fixed armature: a badly conditioned linear block"
    parameter Real Rc(unit = "Ohm") = 2.86 "coil resistance";
    parameter Real N = 140 "coil turns";
    parameter Real u(unit = "V") = 4.29 "coil voltage";
    parameter Real Vpm(unit = "A") = 1400 "magnetomotive force of the permanent magnet";
    parameter Real Ra(unit = "1/H") = 8.4175e6 "air gap and magnet, part a";
    parameter Real Rb(unit = "1/H") = 3.6075e6 "air gap and magnet, part b";
    parameter Real Rl1(unit = "1/H") = 3.1486e7 "leakage 1";
    parameter Real Rl2(unit = "1/H") = 3.0928e7 "leakage 2";
    Real Phi(unit = "Wb", start = -1.6632e-4, fixed = true) "coil flux";
    Real i(unit = "A") "coil current";
    Real VG(unit = "A") "ground node";
    Real VA(unit = "A") "coil node";
    Real VB(unit = "A") "magnet node";
    Real Phi_a_p(unit = "Wb"), Phi_a_n(unit = "Wb"), Phi_a(unit = "Wb"), V_a(unit = "A");
    Real Phi_b_p(unit = "Wb"), Phi_b_n(unit = "Wb"), Phi_b(unit = "Wb"), V_b(unit = "A");
    Real Phi_1p(unit = "Wb"), Phi_1n(unit = "Wb"), Phi_1(unit = "Wb"), V_1(unit = "A");
    Real Phi_2p(unit = "Wb"), Phi_2n(unit = "Wb"), Phi_2(unit = "Wb"), V_2(unit = "A");
    Real Phi_cp(unit = "Wb"), Phi_cn(unit = "Wb"), V_c(unit = "A");
    Real Phi_mp(unit = "Wb"), Phi_mn(unit = "Wb");
    Real Phi_g(unit = "Wb") "flux into the ground";
  equation
    // two-port flux tubes: V = Phi R, flux in at p equals flux out at n
    V_a = VB - VA; V_a = Phi_a * Ra; Phi_a = Phi_a_p; 0 = Phi_a_p + Phi_a_n;
    V_b = VB - VG; V_b = Phi_b * Rb; Phi_b = Phi_b_p; 0 = Phi_b_p + Phi_b_n;
    V_1 = VG - VA; V_1 = Phi_1 * Rl1; Phi_1 = Phi_1p; 0 = Phi_1p + Phi_1n;
    V_2 = VG - VA; V_2 = Phi_2 * Rl2; Phi_2 = Phi_2p; 0 = Phi_2p + Phi_2n;
    // magnet: constant mmf from B to G
    VG - VB = Vpm; 0 = Phi_mp + Phi_mn;
    // coil: mmf N i between A and G; induced voltage -N der(Phi), so u = Rc i - N der(Phi)
    V_c = VA - VG; V_c = N * i; Phi = Phi_cp; 0 = Phi_cp + Phi_cn;
    u = Rc * i - N * der(Phi);
    // nodes (flux conservation) and the ground
    0 = Phi_a_n + Phi_1n + Phi_2n + Phi_cp;
    0 = Phi_a_p + Phi_b_p + Phi_mn;
    0 = Phi_b_n + Phi_1p + Phi_2p + Phi_cn + Phi_mp + Phi_g;
    VG = 0;
    annotation (Documentation(info = "<html><p>The magnetic network of a moving-coil
      actuator (fixed armature): reluctances of 1e6..1e7 1/H beside fluxes of 1e-4 Wb
      make its linear block ill-conditioned (condition number about 1e15 unscaled).</p></html>"));
  end ReluctanceNetwork;
  model Dependent "Two linearly dependent equations: structurally regular, numerically singular"
    Real x "first unknown";
    Real y "second unknown";
  equation
    x + y = sin(time);
    2 * x + 2 * y = 2 * sin(time);
  end Dependent;
  model SingularOnlyAtStart "a block whose matrix [[x, x], [1, 2]] is singular at the start value x = 0 only"
    Real x(start = 0) "x = 1 + t: the initial equation moves it away from its start value";
    Real a "2";
    Real b "1";
  initial equation
    x = 1;
  equation
    der(x) = 1;
    x*a + x*b = 3*x;
    a + 2*b = 4;
  end SingularOnlyAtStart;
end Linear;
