within;
package Events "when/reinit with state events located by the runtime"
  constant Real Modelica_pi = 3.14159265358979323846;
  model BouncingBall "free fall from h0, restitution e at every impact"
    parameter Real e = 0.8 "coefficient of restitution";
    parameter Real g = 9.81 "gravity";
    parameter Real h0 = 1 "initial height";
    Real h(start = h0, fixed = true) "height";
    Real v(start = 0, fixed = true) "velocity, up";
  equation
    der(h) = v;
    der(v) = -g;
    when h < 0 then
      reinit(v, -e*pre(v));
    end when;
  end BouncingBall;

  model Sawtooth "x grows at rate r and is reset to 0 when it exceeds 1: x = mod(r t, 1)"
    parameter Real r = 1.3 "rate";
    Real x(start = 0, fixed = true);
  equation
    der(x) = r;
    when x > 1 then
      reinit(x, 0);
    end when;
  end Sawtooth;

  model TwoClauses "two reinits of one state from one relation, and one of another state"
    Real x(start = 0, fixed = true);
    Real y(start = 0, fixed = true);
  equation
    der(x) = 1;
    der(y) = 2;
    when x > 0.5 then
      reinit(x, x - 0.5);
      reinit(y, 10 + pre(y));
    end when;
  end TwoClauses;

  model CrossingCounter "Integer counter and discrete Real time stamp of upward crossings"
    parameter Real f = 1 "frequency";
    Real x(start = 0, fixed = true) "phase";
    Integer n(start = 0, fixed = true) "number of upward crossings of sin = 0.5";
    discrete Real t_last(start = -1, fixed = true) "time of the last crossing";
  equation
    der(x) = 2*Modelica_pi*f;
    when sin(x) > 0.5 then
      n = pre(n) + 1;
      t_last = time;
    end when;
  end CrossingCounter;

  model Thermostat "Boolean heating with when/elsewhen hysteresis"
    parameter Real k = 0.5 "cooling rate";
    parameter Real T_env = 10 "ambient";
    parameter Real Q = 8 "heating rate";
    parameter Real T_low = 19, T_high = 21 "switching band";
    Real T(start = 20, fixed = true) "temperature";
    Boolean heating(start = true, fixed = true);
  equation
    der(T) = -k*(T - T_env) + (if heating then Q else 0);
    when T > T_high then
      heating = false;
    elsewhen T < T_low then
      heating = true;
    end when;
  end Thermostat;

  model TimeEvents "relations on time: a switch at t = 0.35 and a time stamp at t = 0.7"
    Real x(start = 0, fixed = true);
    discrete Real t1(start = 0, fixed = true) "time of the event time > 0.7";
  equation
    der(x) = if time > 0.35 then 2 else 1;
    when time > 0.7 then
      t1 = time;
      reinit(x, 10);
    end when;
  end TimeEvents;

  model EdgeAndChange "edge() and change() of a Boolean defined by a relation"
    Real x(start = 0, fixed = true) "phase";
    Boolean b "sin(x) > 0.5: true for t in (1/12, 5/12) + k";
    Integer rises(start = 0, fixed = true);
    Integer changes(start = 0, fixed = true);
  equation
    der(x) = 2*Modelica_pi;
    b = sin(x) > 0.5;
    when edge(b) then
      rises = pre(rises) + 1;
    end when;
    when change(b) then
      changes = pre(changes) + 1;
    end when;
  end EdgeAndChange;

  model ChangeOfInteger "change() of integer(x): no event can locate it; refused"
    Real x(start = 0, fixed = true);
    Integer k;
    Integer n(start = 0, fixed = true);
  equation
    der(x) = 1;
    k = integer(x);
    when change(k) then
      n = pre(n) + 1;
    end when;
  end ChangeOfInteger;

  model Sampled "sample(0, 0.25): ticks at t = 0 (initial), 0.25, 0.5, ..."
    Real y(start = 0, fixed = true);
    discrete Real s(start = 0, fixed = true) "number of ticks so far";
  equation
    der(y) = s;
    when sample(0, 0.25) then
      s = pre(s) + 1;
    end when;
  end Sampled;

  model SampledOffset "sample(0.1, 0.3): first tick at 0.1; an Integer counter and a time stamp"
    Integer n(start = 0, fixed = true);
    discrete Real t_tick(start = -1, fixed = true);
  equation
    when sample(0.1, 0.3) then
      n = pre(n) + 1;
      t_tick = time;
    end when;
  end SampledOffset;
  model InitialClause "when initial(): applied once, at initialization"
    Real x(start = 0, fixed = true);
    Integer n(start = 0, fixed = true);
  equation
    der(x) = 1;
    when initial() then
      n = 5;
      reinit(x, 3);
    end when;
  end InitialClause;
  model Deadline "time event whose instant depends on a discrete variable (MSL Pulse style)"
    parameter Real period = 0.3 "period [s]";
    parameter Real width = 0.1 "pulse width [s]";
    Integer count(start = 0, fixed = true) "periods started [1]";
    discrete Real T_start(start = 0, fixed = true) "start of the current period [s]";
    Real y "pulse [1]";
    Real e(start = 0, fixed = true) "integral of the pulse [s]";
  equation
    when time >= (pre(count) + 1)*period then
      count = pre(count) + 1;
      T_start = time;
    end when;
    y = if time < T_start + width then 1 else 0;
    der(e) = y;
  end Deadline;
  model InitialDiscrete "initial equation pre(v) = expr of a discrete variable (MSL Timer)"
    Real x(start = 0, fixed = true) "state [1]";
    discrete Real tE "time x passed 0.5 [s]";
    Boolean u "x above 0.5";
  initial equation
    pre(tE) = 0.25;
  equation
    der(x) = 1;
    u = x > 0.5;
    when u then
      tE = time;
    end when;
  end InitialDiscrete;
  model InitialDiscreteFixed "fixed = true and an initial equation: over-determined"
    Real x(start = 0, fixed = true) "state [1]";
    discrete Real tE(start = 0, fixed = true) "time x passed 0.5 [s]";
  initial equation
    pre(tE) = 0.25;
  equation
    der(x) = 1;
    when x > 0.5 then
      tE = time;
    end when;
  end InitialDiscreteFixed;
  model SelfLatch "Boolean defined through its own pre() in a when-condition (StateGraph)"
    Real x(start = 0, fixed = true) "state [1]";
    Boolean a(start = false, fixed = true) "latch";
    discrete Real t1(start = 0, fixed = true) "time the latch was seen set [s]";
  equation
    der(x) = 1;
    a = pre(a) or x > 0.5;
    when pre(a) then
      t1 = time;
    end when;
  end SelfLatch;
  model ClockedSample "A Boolean sampled by a periodic clock (held between ticks)"
    Boolean u = time >= 0.1 "continuous-time input, steps at t = 0.1 s";
    Clock c = Clock(20, 1000) "periodic clock, 20 ms";
    Boolean y "u sampled by c (its left limit at each tick)";
  equation
    y = sample(u, c);
  end ClockedSample;
  model ClockedSum "A periodic clock partition: y accumulates the samples of u"
    Real x(start = 1, fixed = true) "x = exp(-t)";
    Real u = x + (if time >= 0.5 then 10 else 0) "steps by 10 at t = 0.5 s, a tick of c";
    Clock c = Clock(1, 4) "periodic clock, 0.25 s";
    Real us "sample(u, c): the left limit of u at each tick";
    Real y(start = 0) "y = previous(y) + 0.25 us";
    Real yh "hold(y): y between ticks";
  equation
    der(x) = -x;
    us = sample(u, c);
    y = previous(y) + 0.25*us;
    yh = hold(y);
  end ClockedSum;
  model ClockTransfers "subSample, superSample, shiftSample and interval() of a 0.1 s clock"
    Real x(start = 1, fixed = true) "x = exp(-t)";
    Clock c = Clock(1, 10) "periodic clock, 0.1 s";
    Real xs "sample(x, c)";
    Real a "subSample(xs, 3): ticks every 0.3 s";
    Real b "superSample(xs, 2): ticks every 0.05 s";
    Real d "shiftSample(xs, 1, 2): ticks at 0.05 + k 0.1 s";
    Real e(start = 0) "previous(e) + interval(xs)";
  equation
    der(x) = -x;
    xs = sample(x, c);
    a = subSample(xs, 3);
    b = superSample(xs, 2);
    d = shiftSample(xs, 1, 2);
    e = previous(e) + interval(xs);
  end ClockTransfers;
  model SampleTrigger "a Boolean defined by sample() (MSL DiscreteBlock) triggering a when"
    Boolean trig = sample(0.1, 0.25) "true at the ticks 0.1 + 0.25 k only";
    Integer n(start = 0, fixed = true) "ticks so far";
    discrete Real last(start = -1, fixed = true) "time of the last tick";
  equation
    when trig then
      n = pre(n) + 1;
      last = time;
    end when;
  end SampleTrigger;
  model ClockedWhen "when c then ...: equations of c's partition (the same tick's values)"
    Real x(start = 1, fixed = true) "x = exp(-t)";
    Clock c = Clock(1, 4) "periodic clock, 0.25 s";
    Real xs "sample(x, c)";
    Real y(start = 0) "2 xs of the same tick";
    Boolean big(start = true) "xs > 0.5 at the same tick";
  equation
    der(x) = -x;
    xs = sample(x, c);
    when c then
      y = 2*xs;
      big = xs > 0.5;
    end when;
  end ClockedWhen;
  model Hysteresis "a Boolean defined through its own pre() (the MSL Logical.Hysteresis form)"
    Real u = sin(3*time) "input";
    Boolean on(start = false, fixed = true) "on above 0.8, off below 0.2, else unchanged";
    Real y(start = 0, fixed = true) "time spent on";
  equation
    on = not pre(on) and u > 0.8 or pre(on) and u >= 0.2;
    der(y) = if on then 1 else 0;
  end Hysteresis;
  model Toggle "b = not pre(b): never settles (an error, not a wrong value)"
    Boolean b(start = false, fixed = true);
    Real x(start = 0, fixed = true);
  equation
    b = not pre(b);
    der(x) = if b then 1 else 0;
  end Toggle;
  model WhenTargets "one when-clause assigning several variables, from pre() and new values"
    Integer a(start = 0, fixed = true) "Fibonacci F(k) after k ticks";
    Integer b(start = 1, fixed = true) "F(k + 1)";
    Integer c(start = 0, fixed = true) "a + 10: the new a of the same clause";
  equation
    when sample(0.05, 0.25) then
      a = pre(b);
      b = pre(a) + pre(b);
      c = a + 10;
    end when;
  end WhenTargets;
  model SimultaneousWhens "two when-clauses firing at the same instant: b reads the new a"
    Integer a(start = 0, fixed = true) "ticks of sample(0.1, 1)";
    Integer b(start = 0, fixed = true) "a + 10 at t = 0.1 (once)";
  equation
    when sample(0.1, 1) then
      a = pre(a) + 1;
    end when;
    when time >= 0.1 then
      b = a + 10;
    end when;
  end SimultaneousWhens;
  model SampleFromStart "sample(t0 + 1/f, 1/f) with t0 = the start time (MSL Blocks.Math.Mean)"
    parameter Real f = 50 "frequency [1/s]";
    parameter Real t0(fixed = false) "start time [s]";
    Real x(start = 0, fixed = true) "time since the last tick [s]";
    discrete Real y_last(start = 0, fixed = true) "f x at the last tick";
    Integer n(start = 0, fixed = true) "ticks";
  initial equation
    t0 = time;
  equation
    der(x) = 1;
    when sample(t0 + 1/f, 1/f) then
      y_last = f*pre(x);
      n = pre(n) + 1;
      reinit(x, 0);
    end when;
  end SampleFromStart;
  model ClockedVector "a vector clock partition and subSample of a vector"
    Clock c = Clock(1, 4) "periodic clock, 0.25 s";
    Real x[2](each fixed = true, start = {1, 2}) "x = (1, 2) exp(-t)";
    Real xs[2] "sample(x, c)";
    Real y[2](each start = 0) "previous(y) + 0.25 xs";
    Real a[2] "subSample(y, 2)";
  equation
    der(x) = -x;
    xs = sample(x, c);
    y = previous(y) + 0.25*xs;
    a = subSample(y, 2);
  end ClockedVector;
  model EventClock "Clock(b): ticks where b = sin(10 t) > 0.5 becomes true"
    Real x(start = 0, fixed = true) "x = t";
    Boolean b = sin(10*time) > 0.5 "the clock condition";
    Clock c = Clock(b) "event clock";
    Real xs "sample(x, c): the tick times";
    Integer n(start = 0) "ticks";
  equation
    der(x) = 1;
    xs = sample(x, c);
    n = previous(n) + (if xs >= 0 then 1 else 0);
  end EventClock;
  model ThyristorLatch "a Boolean through its own pre() reading a when-updated timer (MSL thyristor firing)"
    Real s = sin(2*3.141592653589793*50*(time - 0.001)) "voltage, rises through 0 at 0.001 + k/50";
    Boolean u = s > 0 "positive half-wave";
    discrete Real entryTime(start = 0, fixed = true) "start of the half-wave";
    Real y = if u then time - entryTime else 0 "time since the rise";
    Boolean fire = y > 0.003 "firing pulse: 3 ms after the rise";
    Boolean off(start = true, fixed = true) "thyristor blocking";
  equation
    when u then
      entryTime = time;
    end when;
    off = s < 0 or pre(off) and not fire;
  end ThyristorLatch;
  model InitialValue "initial() as a value: true while the model initializes, false after"
    Real x(fixed = false) "x(0) = y during initialization = 5: x = 5 exp(-t)";
    Real y = if initial() then 5 else 2 "5 while initializing, 2 after";
    Boolean started(start = false, fixed = true) "set while initializing, held after";
    Boolean atStart = initial() and x > 1 "true only while initializing";
    Integer n(start = 0, fixed = true) "rises of atStart after the initialization: 0";
    Integer m(start = 0, fixed = true) "rises of not atStart: 1 (the end of the initialization)";
  initial equation
    x = y;
  equation
    der(x) = -x;
    started = initial() or pre(started);
    when atStart then
      n = pre(n) + 1;
    end when;
    when not atStart then
      m = pre(m) + 1;
    end when;
  end InitialValue;
  model TerminalValue "when terminal(): x recorded when the run ends"
    Real x(start = 1, fixed = true) "x = exp(-t)";
    discrete Real xEnd(start = -1, fixed = true) "x at the end of the run; -1 before";
    Real flag = if terminal() then 1 else 0 "0 during the run, 1 after fmi2Terminate";
  equation
    der(x) = -x;
    when terminal() then
      xEnd = x;
    end when;
  end TerminalValue;
end Events;
