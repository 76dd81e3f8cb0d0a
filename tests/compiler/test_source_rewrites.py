"""mod/rem/div written out for rumoca (railcosim.compiler.source_rewrites): the text rewrite,
and the overlay of a library root. Values of the rewritten calls: test_builtins."""

from __future__ import annotations

import re

import numpy as np
import pytest
from fmpy import simulate_fmu

from railcosim.compiler import build_fmu
from railcosim.compiler.source_rewrites import overlay_roots, restore_paths
from railcosim.compiler.source_rewrites import rewrite_quotients as rewrite


def _value(expr: str, **env: float) -> float:
    """Evaluate a rewritten Modelica expression (if/then/else, integer()) in Python."""
    py = expr.replace("integer(", "_floor(")
    # (if c then a else b) -> (a if c else b) for the one form the rewrite writes
    while "(if " in py:
        start = py.index("(if ")
        depth, j = 0, start
        while True:
            depth += {"(": 1, ")": -1}.get(py[j], 0)
            if depth == 0:
                break
            j += 1
        inner = py[start + 4 : j]
        cond, rest = inner.split(" then ", 1)
        a, b = rest.split(" else ", 1)
        py = f"{py[:start]}(({a}) if ({cond}) else ({b})){py[j + 1:]}"
    return eval(py, {"_floor": np.floor}, env)  # noqa: S307 - test expressions only


@pytest.mark.parametrize("x", [-7.5, -7.0, -1.2, -0.4, 0.0, 0.4, 3.0, 7.5, 8.9])
@pytest.mark.parametrize("y", [2.0, -2.0, 0.7])
def test_rewritten_calls_follow_the_definitions(x, y):
    """mod = x - floor(x/y) y, div truncates, rem = x - div y (Modelica 3.6, 3.7.2; NumPy's
    mod, trunc and fmod are the independent reference)."""
    for name, ref in (("mod", np.mod(x, y)), ("div", np.trunc(x / y)),
                      ("rem", np.fmod(x, y))):
        text, n = rewrite(f"{name}(x, y)")
        assert n == 1 and name not in text.replace("integer", "")
        got = _value(text, x=x, y=y)
        if name != "div" and abs(x / y - round(x / y)) < 1e-9:
            # x a multiple of y in decimal but not in binary (-7 and 0.7): NumPy's exact
            # remainder may be y - 5e-16 where the definition's rounded quotient gives 0
            assert min(abs(got - ref), abs(abs(got - ref) - abs(y))) < 1e-12, (name, text)
        else:
            assert got == pytest.approx(ref, abs=1e-12), (name, text)


def test_strings_comments_member_access_and_named_arguments_are_left_alone():
    src = ('s = "mod(a, b)"; // div(1, 2)\n/* rem(3, 4) */ x = Modelica.Math.mod(a, b);\n'
           "q = mod(x = 1, y = 2); 'mod'(a, b); z = mod(a);")
    assert rewrite(src) == (src, 0)


def test_nested_and_multi_line_calls_keep_the_line_numbers():
    src = "a = mod(div(i, j),\n  rem(k, // the divisor\n 3));\nb = 1;\n"
    text, n = rewrite(src)
    assert n == 3
    assert text.count("\n") == src.count("\n")
    assert text.splitlines()[-1] == "b = 1;"
    assert "mod" not in text and "div" not in text and "rem" not in text
    assert "the divisor" not in text  # the comment left the copies


def test_a_class_named_like_the_function_is_not_rewritten():
    text, n = rewrite("y = mod(a, b) + div(a, b);", skip=frozenset({"mod"}))
    assert n == 1 and "mod(a, b)" in text


LIB = """within ;
package QLib "a library on the library path that calls mod()"
  model Saw "y = mod(t, 0.25)"
    Real y = mod(time, 0.25);
  end Saw;
end QLib;
"""


def test_a_library_root_is_overlaid_and_its_paths_restored(tmp_path):
    root = tmp_path / "lib"
    (root / "QLib").mkdir(parents=True)
    (root / "QLib" / "package.mo").write_text(LIB)
    (root / "Other.mo").write_text("model Other\n  Real x = 1;\nend Other;\n")
    entry = root / "QLib" / "package.mo"
    ov = overlay_roots(entry, [root], tmp_path / "cache")
    assert ov.rewritten == 1 and ov.roots != [root]
    over = ov.roots[0]
    assert ov.entry == over / "QLib" / "package.mo" and "Real y = mod(" not in ov.entry.read_text()
    assert (over / "Other.mo").read_text() == (root / "Other.mo").read_text()
    assert restore_paths(f"{over}/QLib/package.mo:4", ov.back) == f"{root}/QLib/package.mo:4"
    # sources without a call: no overlay
    alone = tmp_path / "alone"
    alone.mkdir()
    (alone / "Other.mo").write_text("model Other\n  Real x = 1;\nend Other;\n")
    none = overlay_roots(alone / "Other.mo", [alone], tmp_path / "c3")
    assert none.roots == [alone] and none.back == {}


def test_a_model_from_the_library_path_with_mod_builds_and_runs(tmp_path, monkeypatch):
    root = tmp_path / "lib"
    (root / "QLib").mkdir(parents=True)
    (root / "QLib" / "package.mo").write_text(LIB)
    monkeypatch.setenv("MODELICAPATH", str(root))
    fmu = build_fmu("QLib.Saw", [], tmp_path / "out", frontend="rumoca", use_cache=False).fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.01, output=["y"])
    t = res["time"]
    away = np.abs(t * 4 - np.round(t * 4)) > 1e-6
    assert np.max(np.abs(res["y"] - np.mod(t, 0.25))[away]) < 1e-12


BRANCHY = """function f "a loop in a branch"
  input Real x;
  output Real y;
protected
  Integer k;
algorithm
  if x > 0 then
    y := 0;
    for i in 1:3 loop
      y := y + i*x;
    end for;
  else
    y := -x; // a comment
  end if;
end f;
model After "its line must not move"
  Real z = 1;
end After;
"""


def test_a_loop_in_a_branch_is_predicated_keeping_the_lines():
    from railcosim.compiler.function_branches import rewrite_function_branches

    text, n = rewrite_function_branches(BRANCHY)
    assert n == 1
    assert text.count("\n") == BRANCHY.count("\n")
    assert text.splitlines()[-3] == 'model After "its line must not move"'
    assert "protected Boolean _rcs_b1, _rcs_b2" in text
    assert "_rcs_b1 := (x > 0);" in text and "_rcs_b2 := not _rcs_b1;" in text
    assert "y := if _rcs_b2 then (-x) else y;" in text
    assert "for i in 1:3 loop y := if _rcs_b1 then (y + i*x) else y; end for;" in text


def test_functions_with_return_or_without_loops_in_branches_are_left_alone():
    from railcosim.compiler.function_branches import rewrite_function_branches

    with_return = BRANCHY.replace("    y := -x; // a comment\n", "    y := -x;\n    return;\n")
    assert rewrite_function_branches(with_return) == (with_return, 0)
    plain = BRANCHY.replace("    for i in 1:3 loop\n      y := y + i*x;\n    end for;\n", "")
    assert rewrite_function_branches(plain) == (plain, 0)


def test_call_bindings_get_a_zero_sum_only_where_the_call_is_the_whole_binding():
    from railcosim.compiler.function_branches import rewrite_call_bindings

    src = ('  Real y = f(c, time) "d";\n  parameter Real p = f(c);\n  Real w = f(c) + 1;\n'
           '  Real v(start = 1) = g(x, {1, 2});\n  String s = "Real q = f(c);";\n'
           '  Boolean b = h(c);\n  Real a[2] = k(c);\n')
    text, n = rewrite_call_bindings(src)
    assert n == 2
    assert '  Real y = 0 + f(c, time) "d";' in text and "Real v(start = 1) = 0 + g(" in text
    for kept in ("parameter Real p = f(c);", "Real w = f(c) + 1;", '"Real q = f(c);"',
                 "Boolean b = h(c);", "Real a[2] = k(c);"):
        assert kept in text


def test_a_rewrite_that_breaks_the_syntax_is_dropped(monkeypatch):
    from railcosim.compiler import source_rewrites

    monkeypatch.setattr(source_rewrites, "rewrite_call_bindings",
                        lambda t: (t.replace("end", "ned"), 1))
    src = "model M\n  Real x = mod(time, 2);\nend M;\n"
    text, n = source_rewrites.rewrite_source(src)
    assert n == 1 and "ned" not in text and "integer(" in text


def test_model_algorithms_are_rewritten_only_in_the_forms_that_keep_their_meaning():
    from railcosim.compiler.model_algorithms import rewrite_model_algorithms

    ok = "model M\n  Real a, b;\nalgorithm\n  a := 2*time;\n  b := a;\n  b := b + 1e-3;\nend M;\n"
    text, n = rewrite_model_algorithms(ok)
    assert n == 1 and text.count("\n") == ok.count("\n")
    assert "equation a = (2 * time); b = ((a) + 1e-3);" in text
    left = [
        # read before the section assigns it (its start value there)
        "model M\n  Real a, b;\nalgorithm\n  a := b + 1;\n  b := 2;\nend M;\n",
        # unassigned on a path
        "model M\n  Real a;\nalgorithm\n  if time > 1 then\n    a := 1;\n  end if;\nend M;\n",
        # when, loops, subscripted targets, initial algorithm, functions
        "model M\n  Real a;\nalgorithm\n  when time > 1 then\n    a := 1;\n  end when;\nend M;\n",
        "model M\n  Real a;\nalgorithm\n  a := 0;\n  for i in 1:3 loop\n    a := a + i;\n"
        "  end for;\nend M;\n",
        "model M\n  Real a[2];\nalgorithm\n  a[1] := 1;\n  a[2] := 2;\nend M;\n",
        "model M\n  Real a;\ninitial algorithm\n  a := 1;\nequation\n  der(a) = 0;\nend M;\n",
        "function f\n  input Real x;\n  output Real y;\nalgorithm\n  y := x;\n  y := y + 1;\n"
        "end f;\n",
    ]
    for src in left:
        assert rewrite_model_algorithms(src) == (src, 0), src


def test_comments_inside_rewritten_statements_do_not_swallow_code():
    """A guarded statement and an algorithm value are written on one line: a `//` comment
    in them would comment out the rest (found in the MSL's Sources.mo); comments go."""
    from railcosim.compiler.function_branches import rewrite_function_branches
    from railcosim.compiler.model_algorithms import rewrite_model_algorithms

    fn = BRANCHY.replace("    y := -x; // a comment\n",
                         "    if x < -1 then // far left\n      y := 1;\n    else\n"
                         "      y := -x;\n    end if;\n")
    text, n = rewrite_function_branches(fn)
    assert n == 1 and "far left" not in text and "if x < -1 then y := 1;" in text
    alg = "model M\n  Real a;\nalgorithm\n  a := 2 + // the offset\n    time;\nend M;\n"
    text, n = rewrite_model_algorithms(alg)
    assert n == 1 and "a = (2 + time);" in text


def test_classes_of_every_form_keep_function_algorithms_out_of_the_model_rewrite():
    """`operator function '+'`, `function extends f`, quoted names: a function's algorithm
    must never be taken for a model's (it was, before the class tracking knew them)."""
    from railcosim.compiler.model_algorithms import rewrite_model_algorithms

    src = ("operator record C\n  Real re;\n  encapsulated operator function '+'\n"
           "    input C a;\n    output C c;\n  algorithm\n    c := a;\n  end '+';\nend C;\n"
           "package P\n  redeclare function extends f\n  algorithm\n    y := 0;\n  end f;\n"
           "end P;\n")
    assert rewrite_model_algorithms(src) == (src, 0)


def test_der_of_an_expression_gets_an_auxiliary_variable_and_names_stay_alone():
    from railcosim.compiler.der_expressions import rewrite_der_expressions

    src = ("model M\n  Real x(start = 1, fixed = true), y;\nequation\n  y = 1 + time;\n"
           "  der(x*y) = -x;\n  der(a.b[2]) = 0;\n  for i in 1:2 loop\n"
           "    der(2*v[i]) = 0;\n  end for;\nend M;\n"
           "function f\n  input Real x;\n  output Real y;\nalgorithm\n  y := x;\nend f;\n")
    text, n = rewrite_der_expressions(src)
    assert n == 1 and text.count("\n") == src.count("\n")
    aux = re.search(r"protected Real (_rcs_der_\w+) ", text).group(1)
    assert f"equation {aux} = x*y; equation" in text and f"der({aux}) = -x;" in text
    assert "der(a.b[2]) = 0;" in text and "der(2*v[i]) = 0;" in text


def test_a_value_set_by_an_earlier_if_statement_is_not_reset_by_the_predication():
    """The guard reads ``y`` back; y gets a first value (0) only if no statement before
    assigned it: here an earlier if-statement (without loops) did, so it must stay."""
    from railcosim.compiler.function_branches import rewrite_function_branches

    src = BRANCHY.replace("algorithm\n  if x > 0 then\n    y := 0;\n",
                          "algorithm\n  if x > 5 then\n    y := 7;\n  else\n    y := 8;\n"
                          "  end if;\n  if x > 0 then\n")
    text, n = rewrite_function_branches(src)
    assert n == 1 and "y := 0;" not in text
