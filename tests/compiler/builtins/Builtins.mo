within;
package Builtins "Built-in functions, enumerations, der(expr), a table-interpolation function"
  function interp1 "piecewise-linear interpolation in a table (xs ascending), clamped"
    input Real xs[:] "abscissae";
    input Real ys[size(xs, 1)] "ordinates";
    input Real x "argument";
    output Real y "interpolated value";
  protected
    Integer n = size(xs, 1);
  algorithm
    y := ys[1];
    for i in 1:n - 1 loop
      if x >= xs[i] then
        y := ys[i] + (ys[i + 1] - ys[i])*(min(x, xs[i + 1]) - xs[i])/(xs[i + 1] - xs[i]);
      end if;
    end for;
  end interp1;

  model Math "every output a closed-form function of time"
    Real s(start = 0, fixed = true);
    output Real a_atan2 = atan2(sin(3*time) - 0.2, cos(3*time));
    output Real a_integer = integer(3*time - 1);
    output Real a_semiLinear = semiLinear(time - 0.5, 2, 3);
    output Real a_homotopy = homotopy(sin(time), time);
    output Real a_piecewise = sign(time - 0.3) + abs(time - 0.7) + max(time, 0.4) + min(time, 0.6);
    output Real a_exp = sqrt(1 + time) + exp(-time) + log(2 + time) + log10(3 + time);
    output Real a_trig = sinh(time) + cosh(time) + tanh(time) + asin(0.5*time) + acos(0.4*time) + atan(time) + tan(time);
    output Real a_round = floor(4*time) + ceil(4*time);
    output Real a_smooth = smooth(1, noEvent(if time > 0.5 then (time - 0.5)^2 else 0));
  equation
    der(s) = 1;
  end Math;

  model Table "1-D table interpolation over parameter arrays; the integral is a state"
    parameter Real xs[4] = {0, 1, 2, 4};
    parameter Real ys[4] = {0, 2, 1, 5};
    output Real y "interpolated";
    Real area(start = 0, fixed = true);
  equation
    y = interp1(xs, ys, 2*time);
    der(area) = y;
  end Table;

  type Mode = enumeration(off "no decay", on "decay");
  model Enumeration "an enumeration parameter selects the equation"
    parameter Mode mode = Mode.on;
    Real x(start = 1, fixed = true);
  equation
    der(x) = if mode == Mode.on then -x else 0;
  end Enumeration;

  model DerOfExpression "der() of a variable that is an expression of the state"
    Real x(start = 1, fixed = true);
    Real y;
  equation
    y = 2*x;
    der(y) = -y;
  end DerOfExpression;

  connector RealInput = input Real "Blocks-style input connector";
  connector RealOutput = output Real "Blocks-style output connector";
  block Gain "y = k u"
    parameter Real k = 2;
    RealInput u;
    RealOutput y;
  equation
    y = k*u;
  end Gain;

  model BlockDiagram "RealInput/RealOutput connectors: x' = -0.1*3*2*x"
    Gain g1(k = 2), g2(k = 3);
    Real x(start = 1, fixed = true);
    parameter String label = "not used by any equation";
  equation
    connect(g1.y, g2.u);
    g1.u = x;
    der(x) = -0.1*g2.y;
  end BlockDiagram;

  model Oscillator "matrix literal, matrix-vector product, scalar product, x[end]"
    parameter Real A[2, 2] = [0, 1; -4, -0.4];
    parameter Real B[2, 2] = [1, 2; 3, 4];
    Real x[2](start = {1, 0}, each fixed = true);
    Real C[2, 2] "A*B";
    output Real n2 = x*x;
    output Real last = x[end];
    output Real c12 = C[1, 2];
  equation
    der(x) = A*x;
    C = A*B;
  end Oscillator;

  record Pair
    Real p;
    Real q;
  end Pair;
  model RecordVariable "a record component with equations for its fields"
    Pair r;
    Real x(start = 1, fixed = true);
  equation
    r.p = x;
    r.q = 2*r.p;
    der(x) = -r.q;
  end RecordVariable;

  function twoOutputs
    input Real x;
    output Real a;
    output Real b;
  algorithm
    a := 2*x;
    b := 3*x;
  end twoOutputs;
  model MultiOutput "(a, b) = f(x), x' = -a + b - 2 x = -x: x = exp(-t), a = 2 x, b = 3 x"
    Real a, b;
    Real x(start = 1, fixed = true);
  equation
    (a, b) = twoOutputs(x);
    der(x) = -a + b - 2*x;
  end MultiOutput;
  function sumAndSpread "(s, d) of a vector: an array output beside a scalar one"
    input Real v[:];
    output Real s;
    output Real d[2];
  algorithm
    s := sum(v);
    d := {max(v), min(v)};
  end sumAndSpread;
  function viaTwoOutputs "(p, q) := twoOutputs(u) inside a function: 2 u + 3 u"
    input Real u;
    output Real y;
  protected
    Real p;
    Real q;
  algorithm
    (p, q) := twoOutputs(u);
    y := p + q;
  end viaTwoOutputs;
  model MultiOutputForms "an array output, a call in a function (rumoca 0.10.2 cannot flatten (, b) = f(x))"
    Real x(start = 1, fixed = true) "x = exp(-t)";
    Real a "2 x";
    Real b "3 x";
    Real s "x + 2 x + 4 x = 7 x";
    Real d[2] "{4 x, x}";
    Real y "5 x";
  equation
    der(x) = -x;
    (a, b) = twoOutputs(x);
    (s, d) = sumAndSpread({x, 2*x, 4*x});
    y = viaTwoOutputs(x);
  end MultiOutputForms;

  function wrapAngle "mod() in a function: phi wrapped into [0, 2 pi)"
    input Real phi;
    output Real w;
  algorithm
    w := mod(phi, 2*3.141592653589793);
  end wrapAngle;
  model ModOfTime "mod, rem and div of time-varying Real and Integer arguments"
    output Real y = mod(5*time - 2, 1.5) "sawtooth in [0, 1.5)";
    Real r = rem(2 - 5*time, 1.5) "sign of the dividend";
    Real d = div(5*time - 2, 1.5) "quotient rounded towards zero";
    Integer i = integer(10*time) - 3 "from -3 up";
    Integer k = mod(i, 4) "in 0..3";
    Integer kr = rem(i, 4) "sign of i";
    Integer kd = div(i,
      4) "towards zero (a call over two lines)";
    Real w = wrapAngle(7*time - 1) "in a function";
    Real s(start = 0, fixed = true) "integral of the sawtooth mod(time, 0.3)";
  equation
    der(s) = mod(time, 0.3);
  end ModOfTime;
  model QuotientPlace "an error after a rewritten mod(): its line must stay right"
    Real y = mod(time,
      2);
    Real z = undefinedName + 1;
  end QuotientPlace;
  model StringConstantBesideSubscript "a String constant and a parameter subscript"
    constant String label = "gain" "a label [-]";
    parameter Integer n = 3 "size [1]";
    parameter Integer k = 2 "index [1]";
    parameter Real a[n] = {1, 2, 3} "values [1]";
    Real x(start = 0, fixed = true) "state [1]";
  equation
    der(x) = a[k];
  end StringConstantBesideSubscript;
  model DiagonalAndIndexArray "diagonal(); a subscript given by an Integer parameter array"
    parameter Integer seq[3] = {3, 1, 2} "a permutation, read in subscripts";
    parameter Real d[3] = {1, 2, 3} "decay rates [1/s]";
    Real x[3](each start = 1, each fixed = true) "x[k] = exp(-d[k] t)";
    Real y "x[seq[1]] = x[3]";
    Real z "sum of d[seq[k]] x[k]";
    Real w "seq[2] time (seq also read as a value)";
  equation
    der(x) = -diagonal(d)*x;
    y = x[seq[1]];
    z = sum(d[seq[k]]*x[k] for k in 1:3);
    w = seq[2]*time;
  end DiagonalAndIndexArray;
  model OuterProductAndSkew "outerProduct(a, b) and skew(a) of a = (1, 2, 3) t"
    Real a[3] = {1, 2, 3}*time;
    Real b[2] = {4, 5};
    Real o[3, 2] = outerProduct(a, b) "o[i, j] = a[i] b[j]";
    Real s[3, 3] = skew(a) "s*v = cross(a, v)";
  end OuterProductAndSkew;
  model DerOfProduct "der(x*y) = -x with y = 1 + t: x = (1 + t)^-2; der(2*z) = -z: z = exp(-t/2)"
    Real y = 1 + time "a time-varying factor";
    Real x(start = 1, fixed = true) "(1 + t)^-2";
    Real z(start = 1, fixed = true) "exp(-t/2)";
  equation
    der(x*y) = -x;
    der(2*z) = -z;
  end DerOfProduct;
  model DerOfArray "der(2*v) of an array: refused"
    Real v[2](each start = 1, each fixed = true);
  equation
    der(2*v) = -v;
  end DerOfArray;
end Builtins;
