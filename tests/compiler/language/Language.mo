package Language "Test models: language constructs, supported or refused"
  function sumTo "while loop: 1 + 2 + ... + n"
    input Integer n;
    output Real s;
  protected
    Integer k;
  algorithm
    s := 0;
    k := 1;
    while k <= n loop
      s := s + k;
      k := k + 1;
    end while;
  end sumTo;
  function clampLow "if without else"
    input Real x;
    output Real y;
  algorithm
    y := x;
    if y < 0 then
      y := 0;
    end if;
  end clampLow;
  model WhileLoop
    parameter Integer n = 4;
    Real s = sumTo(n) "10";
    Real y = clampLow(sin(6.283185307179586*time)) "max(sin, 0)";
  end WhileLoop;
  model AlgorithmInModel
    Real x(start = 1, fixed = true);
    Real y;
    Real z;
  equation
    der(x) = -x;
  algorithm
    y := 2*x;
    z := y + 1;
  end AlgorithmInModel;
  partial model Source
    Real y;
  end Source;
  model SineSource
    extends Source;
  equation
    y = sin(time);
  end SineSource;
  model ConstSource
    extends Source;
  equation
    y = 2;
  end ConstSource;
  model Holder
    replaceable ConstSource s;
    Real out = s.y;
  end Holder;
  model Redeclare "component redeclare: the holder's ConstSource replaced by a SineSource"
    Holder h(redeclare SineSource s) "h.out = sin(time)";
  end Redeclare;
  model LoopBounds "loop bound from size()"
    parameter Real a[3] = {1, 2, 3};
    Real total;
  algorithm
    total := 0;
    for k in 1:size(a, 1) loop
      total := total + a[k]*time;
    end for;
  end LoopBounds;
  function squares "the squares 1 .. n^2 by an array constructor with an iterator"
    input Integer n;
    output Real y[n];
  algorithm
    y := {k^2 for k in 1:n};
  end squares;
  model Comprehension "array constructors with an iterator: parameters, equations, functions"
    parameter Integer n = 4;
    parameter Real w[n] = {1/k for k in 1:n} "weights 1/k";
    Real x[3] "x[k] = sin(k time)";
    Real total "sum of w[k] x[min(k, 3)]";
    Real q[n] "squares from a function";
    Real s(start = 0, fixed = true) "integral of the sum of the squares times time";
  equation
    x = {sin(k*time) for k in 1:3};
    total = sum({w[k]*x[min(k, 3)] for k in 1:n});
    q = squares(n);
    der(s) = sum(q)*time;
  end Comprehension;
  model TwoIterators "refused: an array constructor with two iterators"
    Real m[3, 2];
  equation
    m = {i*j*time for i in 1:2, j in 1:3};
  end TwoIterators;
  model Ranges "ranges as vectors and as subscripts"
    parameter Real a[5] = 1:5 "1 .. 5";
    parameter Real r[3] = 1:2:5 "a range with a step";
    parameter Real m[2, 3] = {{1, 2, 3}, {4, 5, 6}};
    Real x[5] "x[k] = a[k] time";
    Real y[3] "x[2:4]";
    Real z[2] "m[2, 1:2] time";
    Real w[2, 2] "m[1:2, {1, 3}] time (vector subscripts per dimension)";
    Real e "sum of a[4:5] plus r[3]";
  equation
    x = a*time;
    y = x[2:4];
    z = m[2, 1:2]*time;
    w = m[1:2, {1, 3}]*time;
    e = sum(a[4:5]) + r[3];
  end Ranges;
  model SubscriptZero "refused: subscript 0"
    Real x[2];
    Real y;
  equation
    x = {time, 2*time};
    y = x[0];
  end SubscriptZero;
  function checkedSqrt "sqrt with an assert on its argument"
    input Real u;
    output Real y;
  algorithm
    assert(u >= 0, "checkedSqrt: u must be non-negative");
    y := sqrt(u);
  end checkedSqrt;
  function unitVector "v/|v|, asserting |v| > 0"
    input Real v[:];
    output Real e[size(v, 1)];
  algorithm
    assert(sqrt(v*v) > 1e-12, "unitVector: v is the zero vector");
    e := v/sqrt(v*v);
  end unitVector;
  model FunctionAssertGuarded "a function assert inside the branch that is taken: never violated"
    parameter Real n[3] = {1, 2, 2} "direction";
    final parameter Real e[3] = unitVector(n) "unit vector of n (asserted at the binding)";
    Real x(start = 1, fixed = true);
    Real y "sqrt(x) while x > 0, else 0";
  equation
    der(x) = -1;
    y = if noEvent(x > 0) then checkedSqrt(x) else 0;
  end FunctionAssertGuarded;
  model FunctionAssertFails "a function assert violated when x = 1 - t becomes negative"
    Real x(start = 1, fixed = true);
    Real y;
  equation
    der(x) = -1;
    y = checkedSqrt(x);
  end FunctionAssertFails;
  model FunctionAssertInReinit "refused: a function assert in a reinit value"
    Real x(start = 1, fixed = true);
  equation
    der(x) = -1;
    when x < 0.5 then
      reinit(x, checkedSqrt(x));
    end when;
  end FunctionAssertInReinit;
  record Pair "two values"
    Real a;
    Real b;
  end Pair;
  function makePair "a record built in a function"
    input Real x;
    output Pair p;
  algorithm
    p := Pair(a = x, b = 2*x);
  end makePair;
  function pairSum "a record as a function input"
    input Pair p;
    output Real s;
  algorithm
    s := p.a + p.b;
  end pairSum;
  model RecordChoice "an if-expression between two record values, read by field"
    Real x(start = 1, fixed = true) "x = exp(-t)";
    Real a "makePair(x).a below 0.5, else makePair(2 x).a";
  equation
    der(x) = -x;
    a = pairSum(if x < 0.5 then makePair(x) else makePair(2*x));
  end RecordChoice;
  model RecordValues "record values from functions: field access, record inputs, record equations"
    parameter Pair k(a = 1, b = 2);
    Real x(start = 1, fixed = true) "x = exp(-k.a t)";
    Pair q "q = makePair(x) = (x, 2 x)";
    Real s "pairSum(k) + pairSum(makePair(x)) = 3 + 3 x";
  equation
    der(x) = -k.a*x;
    q = makePair(x);
    s = pairSum(k) + pairSum(makePair(x));
  end RecordValues;
  function scatter "element assignments in a function: y = (x, 3 x, 2 x)"
    input Real x;
    output Real y[3];
  algorithm
    y := zeros(3);
    y[1] := x;
    y[3] := 2*x;
    y[2] := y[1] + y[3];
  end scatter;
  function fillRows "element and row assignments of a matrix: {{0, x}, {3 x, 4 x}}"
    input Real x;
    output Real m[2, 2];
  algorithm
    m := zeros(2, 2);
    m[1, 2] := x;
    m[2, :] := {3*x, 4*x};
  end fillRows;
  model ElementAssignments "y[k] := v and m[2, :] := {...} in functions"
    Real x(start = 1, fixed = true) "x = exp(-t)";
    Real y[3] = scatter(x);
    Real m[2, 2] = fillRows(x);
  equation
    der(x) = -x;
  end ElementAssignments;
  function lookup "Linear interpolation in (xs, ys), clamped: a for loop inside an else-branch"
    input Real xs[:] "abscissae, ascending";
    input Real ys[size(xs, 1)] "ordinates";
    input Real x "argument";
    output Real y "value";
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
  end lookup;
  function halvings "How often x > 1 halves until it is at most 1 (a while loop in a branch); -1 for x <= 0"
    input Real x "argument";
    output Real k "halvings";
  protected
    Real r "remainder";
    Integer n "iterations (rumoca 0.10.2 needs a bounded while loop)";
  algorithm
    r := x;
    n := 0;
    if x > 0 then
      k := 0;
      while r > 1 and n < 60 loop
        r := r/2;
        k := k + 1;
        n := n + 1;
      end while;
    else
      k := -1;
    end if;
  end halvings;
  function poly "p(x) = c[1] + c[2] x + ... (Horner)"
    input Real c[:] "coefficients";
    input Real x "argument";
    output Real y "value";
  algorithm
    y := 0;
    for i in size(c, 1):-1:1 loop
      y := y*x + c[i];
    end for;
  end poly;
  model LoopsInBranches "functions with loops inside if-branches; a call binding with an array argument beside a state"
    parameter Real xs[5] = {0, 0.5, 1.5, 2, 3} "abscissae";
    parameter Real ys[5] = {1, 3, -1, 0, 2} "ordinates";
    parameter Real c[4] = {1, -2, 0.5, 0.25} "coefficients";
    Real y = lookup(xs, ys, 4*time - 0.5) "the table, clamped";
    Real k = halvings(20*time - 1) "halvings";
    Real p = poly(c, time) "1 - 2 t + 0.5 t^2 + 0.25 t^3";
    Real s(start = 0, fixed = true) "integral of p";
  equation
    der(s) = p;
  end LoopsInBranches;
  model Branchy "an algorithm section: reassignment in an if-statement, elseif, a value read back"
    Real x(start = 1, fixed = true) "x = exp(-t)";
    Real y "2 x";
    Real z "y - 1.5 above 1.5, else 0; plus 1";
    Integer k "1 above 1.5, 0 above 1, else -1";
    Integer n(start = 0, fixed = true) "changes of k";
  equation
    der(x) = -x;
    when change(k) then
      n = pre(n) + 1;
    end when;
  algorithm
    y := 2*x;
    z := 0;
    if y > 1.5 then
      z := y - 1.5;
      k := 1;
    elseif y > 1 then
      k := 0;
    else
      k := -1;
    end if;
    z := z + 1;
  end Branchy;
  function hermite "C1 interpolation in (xs, ys): cubic Hermite with centred slopes, held outside"
    input Real xs[:] "abscissae, ascending";
    input Real ys[size(xs, 1)] "ordinates";
    input Real x "argument";
    output Real y "value";
  protected
    Integer n = size(xs, 1) "points";
    Real m0 "slope at the left point";
    Real m1 "slope at the right point";
    Real h "interval";
    Real t "position in the interval";
  algorithm
    if x <= xs[1] then
      y := ys[1];
    elseif x >= xs[n] then
      y := ys[n];
    else
      y := ys[1];
      for i in 1:n - 1 loop
        if x >= xs[i] and x < xs[i + 1] then
          h := xs[i + 1] - xs[i];
          m0 := if i == 1 then 0 else (ys[i + 1] - ys[i - 1])/(xs[i + 1] - xs[i - 1]);
          m1 := if i == n - 1 then 0 else (ys[i + 2] - ys[i])/(xs[i + 2] - xs[i]);
          t := (x - xs[i])/h;
          y := (2*t^3 - 3*t^2 + 1)*ys[i] + (t^3 - 2*t^2 + t)*h*m0
               + (-2*t^3 + 3*t^2)*ys[i + 1] + (t^3 - t^2)*h*m1;
        end if;
      end for;
    end if;
  end hermite;
  model C1Table "a C1 table function over parameter arrays and der() of its value"
    parameter Real xs[5] = {0, 0.5, 1.5, 2, 3} "abscissae";
    parameter Real ys[5] = {1, 3, -1, 0, 2} "ordinates";
    Real y = hermite(xs, ys, 4*time - 0.5) "the table";
    Real slope "der(y)";
  equation
    slope = der(y);
  end C1Table;
  function factorial "n! by recursion"
    input Integer n "argument";
    output Integer f "n!";
  algorithm
    f := if n <= 1 then 1 else n*factorial(n - 1);
  end factorial;
  model Recursion "a recursion that ends on a parameter: y = 5! t"
    parameter Integer n = 5 "argument";
    Real y = factorial(n)*time "120 t";
  end Recursion;
  function countdown "a recursion on a Real that only the run decides"
    input Real x "argument";
    output Real y "0";
  algorithm
    y := if x > 0 then countdown(x - 1) else 0;
  end countdown;
  model EndlessRecursion "countdown(time): refused"
    Real y = countdown(time) "0";
  end EndlessRecursion;
end Language;
