"""Algorithm sections of models written as equations (a source rewrite, see
source_rewrites), for the forms rumoca 0.10.2 cannot export.

rumoca accepts an algorithm section of a model only when it assigns one variable in
straight-line form; two outputs (``y := 2*x; z := y + 1``) or a conditional
reassignment (``z := 0; if y > 1 then z := y - 1; end if``) are refused. An algorithm
section outside ``when`` is an atomic vector equation, ``(outputs) = f(inputs)``
(Modelica 3.6, 11.1), so one made of scalar assignments and if-statements is written as
the equations of its final values, by symbolic execution of the statements:

* ``v := e`` makes ``e`` (with the current value of every variable read in it) the value
  of ``v``;
* an if-statement gives each variable it assigns the value
  ``if c1 then <v after branch 1> elseif ... else <v after the else branch, or before>``,
  the conditions read with the values before the statement;
* the section becomes ``equation v = <final value of v>;`` for each assigned ``v``.

Relations in the values generate events as they would in the algorithm. The rewrite is
left out (rumoca then reports the section) for anything else: ``when``, loops, calls as
statements, subscripted or multiple targets, ``initial algorithm``, a variable read
before the section assigns it while the section assigns it later (its value there would
be its start or pre value), or a variable left unassigned on some path. Lines keep their
numbers.
"""

from __future__ import annotations

import re

from .function_branches import (
    _ASSIGN,
    _Parser,
    _Stmt,
    _strip_comments,
    _targets,
    _Unparsable,
    class_scopes,
    tokens,
)

_STOPS = ("equation", "algorithm", "initial", "public", "protected", "end", "annotation",
          "external")
_NAME = re.compile(r"^[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*$")


class _Abort(Exception):
    """This section is left for rumoca."""


def _substitute(expr: str, env: dict[str, str], later: set[str]) -> str:
    """``expr`` with each variable of ``env`` replaced by its value (parenthesized); a
    read of a variable in ``later`` (assigned further on, not yet) aborts."""
    toks = tokens(expr)
    out: list[str] = []
    k = 0
    while k < len(toks):
        t = toks[k].text
        if re.match(r"[A-Za-z_]", t):
            # a dotted name a.b.c
            j, name = k, t
            while j + 2 < len(toks) and toks[j + 1].text == "." and re.match(
                    r"[A-Za-z_]", toks[j + 2].text):
                name += "." + toks[j + 2].text
                j += 2
            nxt = toks[j + 1].text if j + 1 < len(toks) else ""
            prev = toks[k - 1].text if k else ""
            is_call = nxt == "("
            is_named_arg = nxt == "=" and prev in ("(", ",")
            if not is_call and not is_named_arg and prev != ".":
                if name in env:
                    out.append(env[name])
                    k = j + 1
                    continue
                if name in later:
                    raise _Abort
            out.append(name)
            k = j + 1
            continue
        out.append(t)
        k += 1
    return " ".join(out)


def _execute(stmts: list[_Stmt], text: str, env: dict[str, str], later: set[str],
             finals: dict[str, str] | None = None, once: frozenset[str] = frozenset()
             ) -> None:
    """Run ``stmts`` symbolically: ``env`` maps each variable assigned so far to the
    text read in its place. A variable assigned once, at the top level (``once``), is
    read by its own name after its assignment (its equation gives it that value), which
    keeps the equations short; its value goes to ``finals``."""
    for s in stmts:
        if s.kind == "simple":
            m = _ASSIGN.match(" ".join(_strip_comments(text[s.start : s.end]).split()))
            if not m or not _NAME.match(m.group("target").strip()):
                raise _Abort
            target = m.group("target").strip()
            value = f"({_substitute(m.group('rhs'), env, later)})"
            if finals is not None and target in once:
                finals[target] = value
                env[target] = target
            else:
                env[target] = value
            later.discard(target)
        elif s.kind == "if":
            before = dict(env)
            conds = [_substitute(c, before, later) for c, _ in s.branches]
            branch_envs = []
            for _, body in s.branches:
                e = dict(before)
                _execute(body, text, e, set(later))
                branch_envs.append(e)
            if s.orelse is not None:
                e = dict(before)
                _execute(s.orelse, text, e, set(later))
                branch_envs.append(e)
            names = sorted({v for e in branch_envs for v in e if e.get(v) != before.get(v)})
            for v in names:
                vals = []
                for e in branch_envs:
                    if v not in e:
                        raise _Abort  # unassigned on this path
                    vals.append(e[v])
                if s.orelse is None:
                    if v not in before:
                        raise _Abort
                    vals.append(before[v])
                expr = vals[-1]
                for c, val in zip(reversed(conds), reversed(vals[:-1]), strict=True):
                    expr = f"(if {c} then {val} else {expr})"
                env[v] = expr
                later.discard(v)
        else:
            raise _Abort


def _top_level_once(stmts: list[_Stmt], text: str) -> frozenset[str]:
    """Variables assigned exactly once in the section, by a top-level statement."""
    counts: dict[str, int] = {}

    def count(body: list[_Stmt], top: bool) -> None:
        for s in body:
            if s.kind == "simple":
                m = _ASSIGN.match(" ".join(_strip_comments(text[s.start : s.end]).split()))
                if m:
                    v = m.group("target").strip()
                    counts[v] = counts.get(v, 0) + (1 if top else 2)
            for _, b in s.branches:
                count(b, False)
            count(s.orelse or [], False)

    count(stmts, True)
    return frozenset(v for v, n in counts.items() if n == 1)


def rewrite_model_algorithms(text: str) -> tuple[str, int]:
    """``text`` with the algorithm sections of its models that consist of scalar
    assignments and if-statements written as equations; and how many were rewritten."""
    if "algorithm" not in text:
        return text, 0
    toks = tokens(text)
    edits: list[tuple[int, int, str]] = []
    resume = 0  # the tokens of a rewritten section are not looked at again
    for k, stack in class_scopes(toks):
        if k < resume:
            continue
        prev = toks[k - 1].text if k else ""
        if toks[k].text == "algorithm" and prev != "initial" and stack and (
                stack[-1] != "function"):
            p = _Parser(text, toks, k + 1)
            try:
                stmts = p.block(_STOPS)
                if not stmts:
                    raise _Abort
                env: dict[str, str] = {}
                finals: dict[str, str] = {}
                later = set().union(*(_targets(s, text) for s in stmts))
                _execute(stmts, text, env, later, finals, _top_level_once(stmts, text))
            except (_Unparsable, _Abort):
                continue
            start, end = toks[k].start, stmts[-1].end
            eqs = " ".join(f"{v} = {finals.get(v, val)};" for v, val in env.items())
            edits.append((start, end, f"equation {eqs}" + "\n" * text[start:end].count("\n")))
            resume = p.pos
    for start, end, new in sorted(edits, reverse=True):
        text = text[:start] + new + text[end:]
    return text, len(edits)
