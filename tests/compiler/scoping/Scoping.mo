within;
package Scoping "Modifier scopes, inner/outer, fixed start values, parameters without values"
  model Decay "x' = -q x, x(0) = 1"
    parameter Real q = 1 "rate";
    Real x(start = 1, fixed = true);
  equation
    der(x) = -q*x;
  end Decay;

  model Holder "A Decay whose own q is not the one used by the nested modifier below"
    parameter Real q = 2 "rate of the holder (unused by i)";
    Decay i;
  end Holder;

  model NestedModifier "m(i(q = q)) binds m.i.q to the q of THIS class (5), not Holder.q (2)"
    parameter Real q = 5;
    Holder m(i(q = q));
    output Real x = m.i.x;
  end NestedModifier;

  model SelfModifier "c(q = q): the most common idiom; c.q = the q of this class (3)"
    parameter Real q = 3;
    Decay c(q = q);
    output Real x = c.x;
  end SelfModifier;

  model Environment "outer parameter: the value of the inner declaration"
    outer parameter Real g;
    Real v(start = 0, fixed = true);
  equation
    der(v) = g;
  end Environment;

  model InnerOuter "v = g t with the inner g = 9.81"
    inner parameter Real g = 9.81;
    Environment e;
    output Real v = e.v;
  end InnerOuter;

  model MomentumState "der(p) with p = m*v: the fixed start of p (4) holds"
    parameter Real m = 2;
    Real v "velocity";
    Real p(start = 4, fixed = true) "momentum";
  equation
    p = m*v;
    der(p) = -p;
  end MomentumState;

  model AliasStart "fixed start on an algebraic alias y = 2 x determines x(0) = 1.5"
    Real x "state, free at start";
    Real y(start = 3, fixed = true) "alias of 2 x";
  equation
    der(x) = -x;
    y = 2*x;
  end AliasStart;

  model OverInitialized "x fixed = true and an initial equation for x: over-determined"
    Real x(start = 1, fixed = true);
  initial equation
    x = 2;
  equation
    der(x) = -x;
  end OverInitialized;

  model ConflictingStarts "x fixed and its alias y fixed: y = 2 x cannot hold for both starts"
    Real x(start = 1, fixed = true);
    Real y(start = 3, fixed = true);
  equation
    der(x) = -x;
    y = 2*x;
  end ConflictingStarts;

  model InconsistentInitial "x1 + x2 = 1 and 2 x1 + 2 x2 = 3: no solution"
    Real x1, x2;
  initial equation
    x1 + x2 = 1;
    2*x1 + 2*x2 = 3;
  equation
    der(x1) = -x1;
    der(x2) = -x2;
  end InconsistentInitial;

  model MissingValue "a parameter without any value"
    parameter Real k;
    Real x(start = 1, fixed = true);
  equation
    der(x) = -k*x;
  end MissingValue;

  model FreeParameter "parameter k(fixed = false) determined by an initial equation: k = 2 x(0)"
    parameter Real k(fixed = false, start = 1);
    Real x(start = 1, fixed = true);
  initial equation
    k = 2*x;
  equation
    der(x) = -k*x;
  end FreeParameter;

  model FoldedBranch "an if on a parameter that rumoca evaluates at build time (not tunable)"
    parameter Integer s = 1;
    input Real u(start = 2);
    output Real y;
  equation
    y = if s == 1 then u else 0;
  end FoldedBranch;

  model ParameterBranch "an if on a parameter that stays tunable"
    parameter Integer mode = 1;
    Real x(start = 1, fixed = true);
  equation
    der(x) = if mode == 1 then -x else x;
  end ParameterBranch;
  model FreeParameterWithoutEquation "parameter k(fixed = false) that no initial equation determines"
    parameter Real k(fixed = false) "determined by nothing: an error, not k = 0";
    Real x(start = 1, fixed = true) "state";
  equation
    der(x) = -k*x;
  end FreeParameterWithoutEquation;
  model TunableInconsistentInitial "x1 + x2 = 1 and c x1 + c x2 = 2 with c = 3: no solution"
    parameter Real c = 3 "tunable: singular or not is known only at run time";
    Real x1;
    Real x2;
  initial equation
    x1 + x2 = 1;
    c*x1 + c*x2 = 2;
  equation
    der(x1) = -x1;
    der(x2) = -x2;
  end TunableInconsistentInitial;
end Scoping;
