within;
package Probes "Feature probes of the embedded compiler (bench/feature_probes.py)"
  // -------------------------------------------------------------------------- shared classes
  model Leaf "x' = -p x; its own q is never used by an equation"
    parameter Real p = 1 "decay rate [1/s]";
    parameter Real q = 7 "a q inside the leaf, not the one of any modifier [1/s]";
    Real x(start = 1, fixed = true) "state [1]";
  equation
    der(x) = -p*x;
  end Leaf;

  model Mid "Holds a Leaf; has a q of its own"
    parameter Real q = 2 "q of the holder [1/s]";
    Leaf i "the leaf";
  end Mid;

  connector RealInput = input Real "Blocks-style input connector";
  connector RealOutput = output Real "Blocks-style output connector";

  connector Pin "Electrical pin"
    Real v "potential [V]";
    flow Real i "current into the component [A]";
  end Pin;

  connector HeatPort "Thermal port"
    Real T "temperature [K]";
    flow Real Q "heat flow into the component [W]";
  end HeatPort;

  connector Flange "Translational flange"
    Real s "position [m]";
    flow Real f "cut force into the component [N]";
  end Flange;

  record Props "Mass-spring data"
    parameter Real m "mass [kg]";
    parameter Real c "stiffness [N/m]";
  end Props;

  type Gear = enumeration(low "rate 1", mid "rate 2", high "rate 3") "Gear selection";

  // -------------------------------------------------------------------------- scoping
  model NestedModifier "m(i(p = q)): m.i.p is the q of THIS class (5), not Mid.q (2) nor Leaf.q (7)"
    parameter Real q = 5 "rate [1/s]";
    Mid m(i(p = q)) "holder";
  end NestedModifier;

  model SelfBinding "c(p = p): the component's p bound to the enclosing p (3)"
    parameter Real p = 3 "rate [1/s]";
    Leaf c(p = p) "leaf";
  end SelfBinding;

  model Gravity "der(v) = g with an outer g"
    outer parameter Real g "gravity [m/s2]";
    Real v(start = 0, fixed = true) "velocity [m/s]";
  equation
    der(v) = g;
  end Gravity;

  model Faller "A level between the inner and the outer declaration"
    Gravity fall "falling body";
  end Faller;

  model InnerOuter "inner g = 3.7 two levels above the outer: b.fall.v = 3.7 t"
    inner parameter Real g = 3.7 "gravity [m/s2]";
    Faller b "holder";
  end InnerOuter;

  model Base "x' = -k x + u0"
    parameter Real k = 1 "rate [1/s]";
    parameter Real u0 = 0 "input [1/s]";
    Real x(start = 1, fixed = true) "state [1]";
  equation
    der(x) = -k*x + u0;
  end Base;

  model ExtendsModifier "extends Base(k = 4, u0 = 2, x(start = 3)): x = 0.5 + 2.5 exp(-4 t)"
    extends Base(k = 4, u0 = 2, x(start = 3));
  end ExtendsModifier;

  partial model Source "A signal y"
    Real y "signal [1]";
  end Source;

  model ConstantSource "y = c"
    extends Source;
    parameter Real c = 2 "value [1]";
  equation
    y = c;
  end ConstantSource;

  model RampSource "y = slope t"
    extends Source;
    parameter Real slope = 1 "slope [1/s]";
  equation
    y = slope*time;
  end RampSource;

  model SourceHolder "Holds a replaceable source"
    replaceable ConstantSource s constrainedby Source "the source";
    Real out = s.y "copy of the source's signal [1]";
  end SourceHolder;

  model RedeclareComponent "h(redeclare RampSource s(slope = 3)): h.out = 3 t"
    SourceHolder h(redeclare RampSource s(slope = 3)) "holder";
  end RedeclareComponent;

  model ParameterExpression "b = a^2 + 1, c = b/a (= 2.5 for a = 2): x = exp(-c t)"
    parameter Real a = 2 "[1]";
    parameter Real b = a^2 + 1 "[1]";
    parameter Real c = b/a "rate [1/s]";
    Real x(start = 1, fixed = true) "state [1]";
  equation
    der(x) = -c*x;
  end ParameterExpression;

  // -------------------------------------------------------------------------- initialization
  model MomentumStart "p = m v, der(p) = -d v, p(start = 4, fixed = true): p = 4 exp(-d t/m)"
    parameter Real m = 2 "mass [kg]";
    parameter Real d = 1 "damping [N.s/m]";
    Real v "velocity [m/s]";
    Real p(start = 4, fixed = true) "momentum [kg.m/s]";
    Real s(start = 0, fixed = true) "position [m]";
  equation
    p = m*v;
    der(p) = -d*v;
    der(s) = v;
  end MomentumStart;

  model AliasStart "y = -x with y(start = 2, fixed = true), x free: x = -2 exp(-t)"
    Real x "state without a fixed start [1]";
    Real y(start = 2, fixed = true) "alias of -x [1]";
  equation
    der(x) = -x;
    y = -x;
  end AliasStart;

  model InitialEquation "initial x = 2 and der(y) = 0 with y' = x - y: y = (2 + 2 t) exp(-t)"
    Real x "state [1]";
    Real y "state [1]";
  initial equation
    x = 2;
    der(y) = 0;
  equation
    der(x) = -x;
    der(y) = x - y;
  end InitialEquation;

  model OverdeterminedInit "x(start = 1, fixed = true) and initial equation 2 x = 3: an error"
    Real x(start = 1, fixed = true) "state [1]";
  initial equation
    2*x = 3;
  equation
    der(x) = -x;
  end OverdeterminedInit;

  model MissingParameter "parameter k without binding, start or initial equation: an error"
    parameter Real k "rate, given no value [1/s]";
    Real x(start = 1, fixed = true) "state [1]";
  equation
    der(x) = -k*x;
  end MissingParameter;

  model SingularInit "initial x + y = 1 and 3 x + 3 y = 2: structurally regular, no solution"
    Real x "state [1]";
    Real y "state [1]";
  initial equation
    x + y = 1;
    3*x + 3*y = 2;
  equation
    der(x) = -x;
    der(y) = -2*y;
  end SingularInit;

  // -------------------------------------------------------------------------- events
  model BouncingBall "h'' = -g, reinit(v, -e pre(v)) when h < 0; impact count and time stamp"
    parameter Real g = 9.81 "gravity [m/s2]";
    parameter Real e = 0.7 "coefficient of restitution [1]";
    parameter Real h0 = 2 "initial height [m]";
    Real h(start = h0, fixed = true) "height [m]";
    Real v(start = 0, fixed = true) "velocity, up [m/s]";
    Integer n(start = 0, fixed = true) "impacts so far [1]";
    discrete Real t_hit(start = -1, fixed = true) "time of the last impact [s]";
  equation
    der(h) = v;
    der(v) = -g;
    when h < 0 then
      reinit(v, -e*pre(v));
      n = pre(n) + 1;
      t_hit = time;
    end when;
  end BouncingBall;

  model SampleCounter "when sample(0, 0.1): n = pre(n) + 1 (the tick at t = 0 counts); y' = n"
    Integer n(start = 0, fixed = true) "ticks so far [1]";
    Real y(start = 0, fixed = true) "integral of n [s]";
  equation
    when sample(0, 0.1) then
      n = pre(n) + 1;
    end when;
    der(y) = n;
  end SampleCounter;

  model PreFibonacci "when sample(0.05, 0.25): a = pre(b), b = pre(a) + pre(b): Fibonacci numbers"
    Integer a(start = 0, fixed = true) "F(k) after k ticks [1]";
    Integer b(start = 1, fixed = true) "F(k + 1) after k ticks [1]";
  equation
    when sample(0.05, 0.25) then
      a = pre(b);
      b = pre(a) + pre(b);
    end when;
  end PreFibonacci;

  model EdgeCounter "b = sin(3 t) > 0.4; when edge(b): count the rises and stamp their time"
    Boolean b "relation [1]";
    Integer rises(start = 0, fixed = true) "rising edges so far [1]";
    discrete Real t_rise(start = -1, fixed = true) "time of the last rise [s]";
  equation
    b = sin(3*time) > 0.4;
    when edge(b) then
      rises = pre(rises) + 1;
      t_rise = time;
    end when;
  end EdgeCounter;

  model ChangeCounter "x = cos(2 t) from x'' = -4 x; b = x > 0.2; when change(b): count both ways"
    Real x(start = 1, fixed = true) "position [1]";
    Real w(start = 0, fixed = true) "velocity [1/s]";
    Boolean b "relation [1]";
    Integer changes(start = 0, fixed = true) "changes so far [1]";
    discrete Real t_change(start = -1, fixed = true) "time of the last change [s]";
  equation
    der(x) = w;
    der(w) = -4*x;
    b = x > 0.2;
    when change(b) then
      changes = pre(changes) + 1;
      t_change = time;
    end when;
  end ChangeCounter;

  model ElsewhenPriority "k: +1 at x = 0.3; at x = 0.7 the first and the third branch: only +10"
    Real x(start = 0, fixed = true) "x = t [1]";
    Integer k(start = 0, fixed = true) "0, then 1, then 11 [1]";
  equation
    der(x) = 1;
    when x > 0.7 then
      k = pre(k) + 10;
    elsewhen x > 0.3 then
      k = pre(k) + 1;
    elsewhen x > 0.7 then
      k = pre(k) + 100;
    end when;
  end ElsewhenPriority;

  model WhenInitial "when initial(): a = 4, n = pre(n) + 1 (once, at initialization); x' = a"
    discrete Real a(start = 1, fixed = true) "rate [1/s]";
    Integer n(start = 0, fixed = true) "activations [1]";
    Real x(start = 0, fixed = true) "x = 4 t [1]";
  equation
    when initial() then
      a = 4;
      n = pre(n) + 1;
    end when;
    der(x) = a;
  end WhenInitial;

  model NoEventGuard "y = noEvent(if s > 0 then sqrt(s) else 0), s = sin(3 t); x' = noEvent(abs(sin(5 t)))"
    Real s = sin(3*time) "[1]";
    Real y = noEvent(if s > 0 then sqrt(s) else 0) "guarded square root [1]";
    Real x(start = 0, fixed = true) "integral of |sin 5t| [s]";
  equation
    der(x) = noEvent(abs(sin(5*time)));
  end NoEventGuard;

  model SmoothPoly "y = smooth(1, if x > 0.5 then (x - 0.5)^2 else 0), x = t; z' = y"
    Real x(start = 0, fixed = true) "x = t [s]";
    Real y "[s2]";
    Real z(start = 0, fixed = true) "z = (t - 0.5)^3/3 after 0.5 [s3]";
  equation
    der(x) = 1;
    y = smooth(1, if x > 0.5 then (x - 0.5)^2 else 0);
    der(z) = y;
  end SmoothPoly;

  model TimeEvent "when time >= 0.5: y = 1 and reinit(z, 2 pre(z)); x' = y, z' = 1"
    discrete Real y(start = 0, fixed = true) "0, then 1 [1]";
    Real x(start = 0, fixed = true) "max(t - 0.5, 0) [s]";
    Real z(start = 1, fixed = true) "1 + t, then 3 + (t - 0.5) [1]";
  equation
    when time >= 0.5 then
      y = 1;
      reinit(z, 2*pre(z));
    end when;
    der(x) = y;
    der(z) = 1;
  end TimeEvent;

  model BooleanIf "x = sin(2 t) (x'' = -4 x); b = x > 0.5; y' = if b then 1 else 0"
    Real x(start = 0, fixed = true) "position [1]";
    Real w(start = 2, fixed = true) "velocity [1/s]";
    Boolean b "x above 0.5 [1]";
    Real y(start = 0, fixed = true) "time spent above 0.5 [s]";
  equation
    der(x) = w;
    der(w) = -4*x;
    b = x > 0.5;
    der(y) = if b then 1 else 0;
  end BooleanIf;

  model Hysteresis "on = not pre(on) and u > 0.8 or pre(on) and u >= 0.2 (MSL form), u = sin(3 t)"
    Real u "input [1]";
    Boolean on(start = false, fixed = true) "relay output [1]";
    Real y(start = 0, fixed = true) "time spent on [s]";
  equation
    u = sin(3*time);
    on = not pre(on) and u > 0.8 or pre(on) and u >= 0.2;
    der(y) = if on then 1 else 0;
  end Hysteresis;

  // -------------------------------------------------------------------------- built-ins
  model Atan2 "y = atan2(sin(3 t), cos(3 t) - 0.3) (all quadrants), z = atan2(-2 t - 0.1, -1)"
    Real y = atan2(sin(3*time), cos(3*time) - 0.3) "[rad]";
    Real z = atan2(-2*time - 0.1, -1) "third quadrant [rad]";
  end Atan2;

  model ModRemDiv "mod, rem, div of parameters with a negative operand"
    parameter Real a = -7.5 "[1]";
    parameter Real b = 2 "[1]";
    parameter Integer i = -7 "[1]";
    parameter Integer j = 2 "[1]";
    parameter Integer k_div = div(i, j) "-3 [1]";
    parameter Integer k_mod = mod(i, j) "1 [1]";
    parameter Integer k_rem = rem(i, j) "-1 [1]";
    Real y_mod = mod(a, b) "0.5 [1]";
    Real y_rem = rem(a, b) "-1.5 [1]";
    Real y_div = div(a, b) "-3 [1]";
    Real x(start = 0, fixed = true) "x = (0.5 - 1.5 - 3) t [1]";
  equation
    der(x) = y_mod + y_rem + y_div;
  end ModRemDiv;

  model ModOfTime "mod, rem and div of time-varying arguments"
    Real y_mod = mod(3*time - 1, 0.7) "[1]";
    Real y_rem = rem(2.5 - 3*time, 0.7) "[1]";
    Real y_div = div(3*time - 1, 0.7) "[1]";
  end ModOfTime;

  model FloorCeil "floor, ceil and integer of 2.3 t - 0.71; s' = floor(3 t)"
    Real f = floor(2.3*time - 0.71) "[1]";
    Real c = ceil(2.3*time - 0.71) "[1]";
    Real k = integer(2.3*time - 0.71) "[1]";
    Real s(start = 0, fixed = true) "integral of floor(3 t) [s]";
  equation
    der(s) = floor(3*time);
  end FloorCeil;

  model Sign "y = sign(t - 0.35) + sign(0); z' = sign(cos(4 t)): z = asin(sin(4 t))/4"
    Real y = sign(time - 0.35) + sign(0) "[1]";
    Real z(start = 0, fixed = true) "triangle wave [s]";
  equation
    der(z) = sign(cos(4*time));
  end Sign;

  model SemiLinear "y = semiLinear(sin(2 t), 2, -1); z' = y"
    Real y = semiLinear(sin(2*time), 2, -1) "[1]";
    Real z(start = 0, fixed = true) "integral of y [s]";
  equation
    der(z) = y;
  end SemiLinear;

  model Homotopy "0 = homotopy(x^3 + x - u, x - u), u = 1 + t: the real root of x^3 + x = u"
    Real u = 1 + time "[1]";
    Real x(start = 0.5) "root [1]";
  equation
    0 = homotopy(x^3 + x - u, x - u);
  end Homotopy;

  model MinMaxVector "max and min of a vector {sin 2t, cos 2t, 0.3}, and of two scalars"
    Real v[3] = {sin(2*time), cos(2*time), 0.3} "[1]";
    Real vmax = max(v) "[1]";
    Real vmin = min(v) "[1]";
    Real m2 = max(sin(2*time), 0.5) + min(cos(2*time), -0.2) "[1]";
  end MinMaxVector;

  model SumProduct "v = {1 + t, 2 - t, 3 + 2 t}: sum, product and a sum reduction"
    Real v[3] = {1 + time, 2 - time, 3 + 2*time} "[1]";
    Real s = sum(v) "6 + 2 t [1]";
    Real p = product(v) "[1]";
    Real q = sum(v[i]^2 for i in 1:3) "[1]";
  end SumProduct;

  model CrossMatrix "cross(a, b), transpose(A), A a, A A' t and a scalar product"
    parameter Real A[2, 3] = [1, 2, 3; 4, 5, 6] "[1]";
    Real a[3] = {1, time, 2} "[1]";
    Real b[3] = {time, -1, 3} "[1]";
    Real c[3] = cross(a, b) "[1]";
    Real At[3, 2] = transpose(A) "[1]";
    Real y[2] = A*a "[1]";
    Real M[2, 2] = A*transpose(A)*time "[1]";
    Real s = a*b "[1]";
  end CrossMatrix;

  model SizeEnd "size() as a loop bound and a value, x[end], w[end - 1]"
    parameter Real w[4] = {1, 2, 3, 4} "rates [1/s]";
    parameter Integer n = size(w, 1) "4 [1]";
    Real x[4](each start = 1, each fixed = true) "x[i] = exp(-w[i] t) [1]";
    Real last = x[end] "exp(-4 t) [1]";
    Real wl = w[end - 1] "3 [1/s]";
    Real nt = n*time "4 t [s]";
    Real mt = size(x, 1)*time "4 t [s]";
  equation
    for i in 1:size(w, 1) loop
      der(x[i]) = -w[i]*x[i];
    end for;
  end SizeEnd;

  model ArrayConstructors "fill, zeros, ones, cat, identity; total = 19 t + 5"
    Real f[3] = fill(2*time, 3) "[1]";
    Real z[2] = zeros(2) "[1]";
    Real o[2] = ones(2)*time "[1]";
    Real c[4] = cat(1, {time, 2*time}, {3, 4*time}) "[1]";
    Real M[2, 2] = fill(time, 2, 2) + identity(2) "[1]";
    Real total = sum(f) + sum(z) + sum(o) + sum(c) + sum(M) "[1]";
  end ArrayConstructors;

  // -------------------------------------------------------------------------- language
  model EnumerationIf "parameter Gear g = Gear.mid selects x' = -2 x in an if: x = exp(-2 t)"
    parameter Gear g = Gear.mid "selected gear";
    Real x(start = 1, fixed = true) "state [1]";
  equation
    der(x) = if g == Gear.low then -x elseif g == Gear.mid then -2*x else -3*x;
  end EnumerationIf;

  model ComponentArrayEach "Leaf d[3](each x(start = 2), p = {1, 2, 3}): d[i].x = 2 exp(-i t)"
    Leaf d[3](each x(start = 2), p = {1, 2, 3}) "three leaves";
  end ComponentArrayEach;

  model ForEquations "chain y1' = -y1, yi' = y(i-1) - yi: yi = t^(i-1)/(i-1)! exp(-t)"
    parameter Integer n = 4 "chain length [1]";
    Real y[n](start = {1, 0, 0, 0}, each fixed = true) "[1]";
  equation
    der(y[1]) = -y[1];
    for i in 2:n loop
      der(y[i]) = y[i - 1] - y[i];
    end for;
  end ForEquations;

  model HeatCapacitor "C T' = port.Q"
    parameter Real C = 1 "heat capacity [J/K]";
    HeatPort port "port";
    Real T(start = 0, fixed = true) "temperature [K]";
  equation
    T = port.T;
    C*der(T) = port.Q;
  end HeatCapacitor;

  model Conductor "a.Q = G (a.T - b.T)"
    parameter Real G = 1 "conductance [W/K]";
    HeatPort a "port a";
    HeatPort b "port b";
  equation
    a.Q = G*(a.T - b.T);
    a.Q + b.Q = 0;
  end Conductor;

  model ForConnect "3 capacitors and 2 conductors connected in a for loop; T1(0) = 1"
    parameter Integer n = 3 "capacitors [1]";
    HeatCapacitor cap[n](C = {1, 2, 3}, T(start = {1, 0, 0})) "capacitors";
    Conductor g[n - 1](G = {2, 1}) "conductors";
  equation
    for i in 1:n - 1 loop
      connect(cap[i].port, g[i].a);
      connect(g[i].b, cap[i + 1].port);
    end for;
  end ForConnect;

  model DerOfProduct "der(x*y) = -x with y = 1 + t: x = (1 + t)^-2; der(2*z) = -z: z = exp(-t/2)"
    Real y = 1 + time "[1]";
    Real x(start = 1, fixed = true) "[1]";
    Real z(start = 1, fixed = true) "[1]";
  equation
    der(x*y) = -x;
    der(2*z) = -z;
  end DerOfProduct;

  block Integrator "y' = k u"
    parameter Real k = 1 "gain [1/s]";
    parameter Real y0 = 0 "start value [1]";
    RealInput u "input";
    RealOutput y(start = y0, fixed = true) "output";
  equation
    der(y) = k*u;
  end Integrator;

  block Gain "y = k u"
    parameter Real k = 1 "gain [1]";
    RealInput u "input";
    RealOutput y "output";
  equation
    y = k*u;
  end Gain;

  block Add "y = u1 + u2"
    RealInput u1 "input 1";
    RealInput u2 "input 2";
    RealOutput y "output";
  equation
    y = u1 + u2;
  end Add;

  block Constant "y = k"
    parameter Real k = 1 "value [1]";
    RealOutput y "output";
  equation
    y = k;
  end Constant;

  model BlockFeedback "y' = 2 (3 - 1.5 y) by connected blocks: y = 2 (1 - exp(-3 t))"
    Integrator integ(k = 2) "integrator";
    Gain fb(k = -1.5) "feedback gain";
    Add add "summing point";
    Constant c(k = 3) "set point";
  equation
    connect(c.y, add.u1);
    connect(fb.y, add.u2);
    connect(add.y, integ.u);
    connect(integ.y, fb.u);
  end BlockFeedback;

  model RecordParameter "parameter Props p(m = 2, c = 8): m x'' = -c x, x(0) = 1: x = cos(2 t)"
    parameter Props p(m = 2, c = 8) "data";
    Real x(start = 1, fixed = true) "position [m]";
    Real v(start = 0, fixed = true) "velocity [m/s]";
  equation
    der(x) = v;
    p.m*der(v) = -p.c*x;
  end RecordParameter;

  model RecordConstructor "parameter Props p = Props(m = 1, c = 9): x = cos(3 t)"
    parameter Props p = Props(m = 1, c = 9) "data";
    Real x(start = 1, fixed = true) "position [m]";
    Real v(start = 0, fixed = true) "velocity [m/s]";
  equation
    der(x) = v;
    p.m*der(v) = -p.c*x;
  end RecordConstructor;

  function horner "p(x) = c[1] + c[2] x + ... by Horner's scheme (a for loop running down)"
    input Real c[:] "coefficients, constant term first";
    input Real x "argument";
    output Real y "value";
  algorithm
    y := 0;
    for i in size(c, 1):-1:1 loop
      y := y*x + c[i];
    end for;
  end horner;

  model FunctionFor "y = horner(c, t) = 1 - 2 t + 0.5 t^2 + 0.25 t^3; s' = y"
    parameter Real c[4] = {1, -2, 0.5, 0.25} "coefficients [1]";
    Real y = horner(c, time) "[1]";
    Real s(start = 0, fixed = true) "integral of y [s]";
  equation
    der(s) = y;
  end FunctionFor;

  function newtonSqrt "sqrt(a) for a > 0 by Newton's iteration in a while loop"
    input Real a "argument";
    output Real r "square root";
  protected
    Integer k "iterations";
  algorithm
    r := max(a, 1);
    k := 0;
    while abs(r*r - a) > 1e-13*a and k < 100 loop
      r := 0.5*(r + a/r);
      k := k + 1;
    end while;
  end newtonSqrt;

  model FunctionWhile "y = newtonSqrt(1 + t) = sqrt(1 + t)"
    Real y = newtonSqrt(1 + time) "[1]";
  end FunctionWhile;

  function clamp "x clamped to [lo, hi]: two ifs without else"
    input Real x "argument";
    input Real lo "lower bound";
    input Real hi "upper bound";
    output Real y "clamped value";
  algorithm
    y := x;
    if y > hi then
      y := hi;
    end if;
    if y < lo then
      y := lo;
    end if;
  end clamp;

  model FunctionIfNoElse "y = clamp(sin(4 t), -0.3, 0.6)"
    Real y = clamp(sin(4*time), -0.3, 0.6) "[1]";
  end FunctionIfNoElse;

  model AlgorithmSection "algorithm: y := 2 x; z := 0; if y > 1 then z := y - 1; x = exp(-t)"
    Real x(start = 1, fixed = true) "state [1]";
    Real y "[1]";
    Real z "max(2 exp(-t) - 1, 0) [1]";
  equation
    der(x) = -x;
  algorithm
    y := 2*x;
    z := 0;
    if y > 1 then
      z := y - 1;
    end if;
  end AlgorithmSection;

  function interp1 "Linear interpolation in (xs, ys), xs ascending; clamped outside"
    input Real xs[:] "abscissae";
    input Real ys[size(xs, 1)] "ordinates";
    input Real x "argument";
    output Real y "interpolated value";
  protected
    Integer n = size(xs, 1) "points";
  algorithm
    if x <= xs[1] then
      y := ys[1];
    elseif x >= xs[n] then
      y := ys[n];
    else
      y := ys[1];
      for i in 1:n - 1 loop
        if x >= xs[i] and x < xs[i + 1] then
          y := ys[i] + (ys[i + 1] - ys[i])*(x - xs[i])/(xs[i + 1] - xs[i]);
        end if;
      end for;
    end if;
  end interp1;

  model TableInterpolation "y = interp1(xs, ys, 3 t - 0.5) over parameter arrays; area' = y"
    parameter Real xs[5] = {0, 0.5, 1.5, 2, 3} "abscissae [1]";
    parameter Real ys[5] = {1, 3, -1, 0, 2} "ordinates [1]";
    Real y = interp1(xs, ys, 3*time - 0.5) "[1]";
    Real area(start = 0, fixed = true) "integral of y [s]";
  equation
    der(area) = y;
  end TableInterpolation;

  model Resistor "p.v - n.v = R p.i"
    parameter Real R = 1 "resistance [Ohm]";
    Pin p "positive pin";
    Pin n "negative pin";
  equation
    p.v - n.v = R*p.i;
    p.i + n.i = 0;
  end Resistor;

  model Capacitor "C v' = p.i"
    parameter Real C = 1 "capacitance [F]";
    Pin p "positive pin";
    Pin n "negative pin";
    Real v(start = 0, fixed = true) "voltage [V]";
  equation
    v = p.v - n.v;
    C*der(v) = p.i;
    p.i + n.i = 0;
  end Capacitor;

  model VoltageSource "p.v - n.v = V"
    parameter Real V = 1 "voltage [V]";
    Pin p "positive pin";
    Pin n "negative pin";
  equation
    p.v - n.v = V;
    p.i + n.i = 0;
  end VoltageSource;

  model Ground "p.v = 0"
    Pin p "pin";
  equation
    p.v = 0;
  end Ground;

  model RCCircuit "10 V - 100 Ohm - (1 mF || 400 Ohm): vC = 8 (1 - exp(-t/0.08))"
    VoltageSource src(V = 10) "source";
    Resistor r(R = 100) "series resistor";
    Capacitor c(C = 1e-3) "capacitor";
    Resistor load(R = 400) "load parallel to the capacitor";
    Ground gnd "ground";
  equation
    connect(src.p, r.p);
    connect(r.n, c.p);
    connect(r.n, load.p);
    connect(c.n, src.n);
    connect(load.n, src.n);
    connect(src.n, gnd.p);
  end RCCircuit;

  model Pendulum "Cartesian pendulum: m x'' = -lambda x, m y'' = -lambda y - m g, x^2 + y^2 = L^2"
    parameter Real m = 1 "mass [kg]";
    parameter Real L = 0.8 "rod length [m]";
    parameter Real g = 9.81 "gravity [m/s2]";
    parameter Real theta0 = 0.1 "initial angle from the downward vertical [rad]";
    Real x(start = L*sin(theta0), fixed = true) "horizontal position [m]";
    Real y(start = -L*cos(theta0)) "vertical position, up [m]";
    Real vx(start = 0, fixed = true) "horizontal velocity [m/s]";
    Real vy(start = 0) "vertical velocity [m/s]";
    Real lambda(start = m*g/L) "rod force per length [N/m]";
    Real E "total energy [J]";
  equation
    der(x) = vx;
    der(y) = vy;
    m*der(vx) = -lambda*x;
    m*der(vy) = -lambda*y - m*g;
    x^2 + y^2 = L^2;
    E = m/2*(vx^2 + vy^2) + m*g*y;
  end Pendulum;

  model Mass "v = der(s), m v' = a.f + b.f"
    parameter Real m = 1 "mass [kg]";
    Flange a "left flange";
    Flange b "right flange";
    Real s "position [m]";
    Real v "velocity [m/s]";
  equation
    s = a.s;
    s = b.s;
    v = der(s);
    m*der(v) = a.f + b.f;
  end Mass;

  model SpringDamperRel "relative coordinates: s_rel = b.s - a.s, v_rel = der(s_rel)"
    parameter Real c = 50 "stiffness [N/m]";
    parameter Real d = 0.5 "damping [N.s/m]";
    parameter Real s0 = 1 "unstretched length [m]";
    Flange a "left flange";
    Flange b "right flange";
    Real s_rel "relative position [m]";
    Real v_rel "relative velocity [m/s]";
    Real f "tension [N]";
  equation
    s_rel = b.s - a.s;
    v_rel = der(s_rel);
    f = c*(s_rel - s0) + d*v_rel;
    b.f = f;
    a.f = -f;
  end SpringDamperRel;

  model ConstantForce "pushes the flange with F0"
    parameter Real F0 = 1 "force [N]";
    Flange flange "driven flange";
  equation
    flange.f = -F0;
  end ConstantForce;

  model TwoMass "F0 = 1 N on m1 = 1 kg; spring-damper (c = 50, d = 0.5, s0 = 1) to m2 = 2 kg"
    ConstantForce src(F0 = 1) "force";
    Mass m1(m = 1, s(start = 0, fixed = true), v(start = 0, fixed = true)) "first mass";
    Mass m2(m = 2, s(start = 1.2, fixed = true), v(start = 0.5, fixed = true)) "second mass";
    SpringDamperRel sd "spring-damper";
  equation
    connect(src.flange, m1.a);
    connect(m1.b, sd.a);
    connect(sd.b, m2.a);
  end TwoMass;
end Probes;
