"""Two source rewrites for constructs rumoca 0.10.2 cannot export (see source_rewrites).

**Loops inside if-branches of functions.** rumoca turns an ``if`` statement of a function
into conditional assignments and refuses one whose branch holds a ``for`` or ``while``
loop (a table lookup ``if x <= xs[1] then ... else for i in ... end for; end if``). Such
a statement is rewritten by predication, which keeps its meaning:

* each branch condition is stored first in a Boolean local of its own (declared in the
  function's protected part): ``_rcs_b1 := c1; _rcs_b2 := not _rcs_b1 and (c2); ...``,
  so a branch cannot change which branch runs;
* every statement of a branch is guarded by its Boolean: an assignment or a call becomes
  ``if _rcs_bk then ... end if;``, a ``for`` loop keeps its range and guards its body,
  a ``while`` loop runs while ``_rcs_bk and (condition)``, a nested ``if`` is guarded as
  a whole (and rewritten itself when it holds loops).

Functions with ``return`` or ``break`` are left alone (the guard would have to cover the
rest of the function), and so is everything outside functions.

**A function call as the whole binding of a Real or Integer declaration** in a model
with states (``Real y = f(c, time)``, ``c`` an array parameter): rumoca counts the binding
as one equation per element of the array argument and calls the model overdetermined.
The binding is written ``0 + f(c, time)``, the same value, which rumoca counts right.

Both rewrites keep every line where it was (the guards go on the lines of the statements
they guard).
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, field

_TOKEN = re.compile(r"\d+(?:\.\d*)?(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?"
                    r"|[A-Za-z_][A-Za-z0-9_]*|:=|<=|>=|==|<>|\.[*/+^-]|\S")
#: ``target := value;`` with a (possibly subscripted) name as the target
_ASSIGN = re.compile(r"^(?P<target>[A-Za-z_][\w.]*\s*(?:\[[^\]]*\])?)\s*:=(?P<rhs>.*);$", re.S)
#: scalar Real/Integer/Boolean declarations of a function (no binding, no dimensions)
_SCALAR_DECL = re.compile(
    r"(?<![\w.])(?P<type>Real|Integer|Boolean)\s+(?P<names>[A-Za-z_]\w*(?:\s*\([^;]*?\))?"
    r"(?:\s*\"[^\"]*\")?(?:\s*,\s*[A-Za-z_]\w*(?:\s*\([^;]*?\))?(?:\s*\"[^\"]*\")?)*)\s*;")


@dataclass
class _Tok:
    text: str
    start: int
    end: int


def tokens(text: str) -> list[_Tok]:
    """Identifiers/keywords and single characters; strings, quoted identifiers and
    comments are tokens of their own (kept whole), whitespace is dropped."""
    out: list[_Tok] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c in " \t\r\n":
            i += 1
            continue
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(_Tok(text[i : j + 1], i, min(j + 1, n)))
            i = j + 1
            continue
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
            continue
        m = _TOKEN.match(text, i)
        assert m is not None
        out.append(_Tok(m.group(0), m.start(), m.end()))
        i = m.end()
    return out


_CLASS_WORDS = ("model", "block", "class", "function", "record", "connector", "package",
                "operator", "type")


def class_boundary(toks: list[_Tok], k: int) -> str | None:
    """What token ``k`` does to the nesting of classes: the kind of the class it opens
    (``model``, ``function``, ...), ``"end"`` where a class ends, else None.
    ``operator function f`` and ``operator record R`` count by their second word, a class
    extension ``function extends f`` is a class of its kind, and short definitions
    (``type X = Real``, ``model A = B(...)``) close at once (None)."""
    t = toks[k].text
    prev = toks[k - 1].text if k else ""
    nxt = toks[k + 1].text if k + 1 < len(toks) else ""
    if t in _CLASS_WORDS:
        if nxt in _CLASS_WORDS or prev in ("end", ".") or not re.match(r"[A-Za-z_']", nxt):
            return None
        return None if (toks[k + 2].text if k + 2 < len(toks) else "") == "=" else t
    if t == "end" and nxt not in ("if", "for", "while", "when") and (
            k + 2 < len(toks) and toks[k + 2].text in (";", ".")):
        return "end"
    return None


def class_scopes(toks: list[_Tok]) -> Iterator[tuple[int, list[str]]]:
    """(index, kinds of the enclosing classes, innermost last) of every token that is
    not a class boundary (see :func:`class_boundary`)."""
    stack: list[str] = []
    for k in range(len(toks)):
        boundary = class_boundary(toks, k)
        if boundary == "end":
            if stack:
                stack.pop()
        elif boundary is not None:
            stack.append(boundary)
        else:
            yield k, stack


# ----------------------------------------------------------------- statements
@dataclass
class _Stmt:
    kind: str  # simple | if | for | while
    start: int  # offsets into the text
    end: int
    #: if: [(condition text, body)] and the else body; for/while: header text, body
    branches: list[tuple[str, list[_Stmt]]] = field(default_factory=list)
    orelse: list[_Stmt] | None = None
    header: str = ""
    body: list[_Stmt] = field(default_factory=list)

    def has_loop(self) -> bool:
        if self.kind in ("for", "while"):
            return True
        parts = [b for _, b in self.branches] + [self.orelse or [], self.body]
        return any(s.has_loop() for p in parts for s in p)


class _Unparsable(Exception):
    pass


class _Parser:
    def __init__(self, text: str, toks: list[_Tok], pos: int) -> None:
        self.text, self.toks, self.pos = text, toks, pos

    def peek(self, k: int = 0) -> str:
        j = self.pos + k
        return self.toks[j].text if j < len(self.toks) else ""

    def block(self, stops: tuple[str, ...]) -> list[_Stmt]:
        out = []
        while self.peek() not in stops:
            if self.peek() == "" or (self.peek() == "end" and "end" not in stops):
                raise _Unparsable
            out.append(self.statement())
        return out

    def until(self, word: str) -> tuple[str, int]:
        """Tokens up to the keyword ``word`` at bracket depth 0: their text, and the
        index of ``word``."""
        depth, j = 0, self.pos
        while j < len(self.toks):
            t = self.toks[j].text
            if t in "([{":
                depth += 1
            elif t in ")]}":
                depth -= 1
            elif depth == 0 and t == word:
                start = self.toks[self.pos].start if j > self.pos else self.toks[j].start
                return self.text[start : self.toks[j - 1].end] if j > self.pos else "", j
            elif depth == 0 and t == ";":
                raise _Unparsable
            j += 1
        raise _Unparsable

    def expect_end(self, word: str) -> int:
        if self.peek() != "end" or self.peek(1) != word or self.peek(2) != ";":
            raise _Unparsable
        end = self.toks[self.pos + 2].end
        self.pos += 3
        return end

    def statement(self) -> _Stmt:
        start = self.toks[self.pos].start
        t = self.peek()
        if t in ("return", "break", "when"):
            raise _Unparsable
        if t == "if":
            self.pos += 1
            branches = []
            cond, j = self.until("then")
            self.pos = j + 1
            body = self.block(("elseif", "else", "end"))
            branches.append((cond, body))
            orelse = None
            while self.peek() == "elseif":
                self.pos += 1
                cond, j = self.until("then")
                self.pos = j + 1
                branches.append((cond, self.block(("elseif", "else", "end"))))
            if self.peek() == "else":
                self.pos += 1
                orelse = self.block(("end",))
            end = self.expect_end("if")
            return _Stmt("if", start, end, branches=branches, orelse=orelse)
        if t in ("for", "while"):
            self.pos += 1
            header, j = self.until("loop")
            self.pos = j + 1
            body = self.block(("end",))
            end = self.expect_end(t)
            return _Stmt(t, start, end, header=header, body=body)
        depth, j = 0, self.pos
        while j < len(self.toks):
            tt = self.toks[j].text
            if tt in "([{":
                depth += 1
            elif tt in ")]}":
                depth -= 1
            elif depth == 0 and tt == ";":
                self.pos = j + 1
                return _Stmt("simple", start, self.toks[j].end)
            elif depth == 0 and tt in ("end", "loop", "algorithm", "equation", "protected",
                                       "public"):  # (then/else: an if-expression)
                raise _Unparsable
            j += 1
        raise _Unparsable


def _lines(text: str) -> str:
    """The line breaks of ``text`` (what a replaced piece must keep)."""
    return "\n" * text.count("\n")


class _Emitter:
    """Writes the predicated form of an if-statement holding loops."""

    def __init__(self, text: str, fresh: list[str]) -> None:
        self.text, self.fresh = text, fresh
        #: variables assigned by a guarded assignment (they need a value before it)
        self.assigned: set[str] = set()

    def new_flag(self) -> str:
        name = f"_rcs_b{len(self.fresh) + 1}"
        self.fresh.append(name)
        return name

    def one_line(self, a: int, b: int) -> str:
        """The text of ``[a, b)`` on one line, without its comments."""
        return " ".join(_strip_comments(self.text[a:b]).split())

    def guarded(self, stmts: list[_Stmt], flag: str) -> str:
        out = []
        for s in stmts:
            piece = self.text[s.start : s.end]
            if s.kind == "if" and s.has_loop():
                inner = self.predicate(s, outer=flag)
                out.append(inner)
            elif s.kind == "for":
                head = " ".join(_strip_comments(s.header).split())
                out.append(f"for {head} loop {self.guarded(s.body, flag)} end for;")
            elif s.kind == "while":
                cond = " ".join(_strip_comments(s.header).split())
                run = f"{flag} and ({cond})" if flag else cond
                out.append(f"while {run} loop {self.guarded(s.body, '')} end while;")
            elif flag:
                stmt = self.one_line(s.start, s.end)
                m = _ASSIGN.match(stmt)
                if m:  # target := if flag then value else target (defined on every path)
                    tgt, rhs = m.group("target").strip(), m.group("rhs").strip()
                    self.assigned.add(tgt.split("[")[0].strip())
                    out.append(f"{tgt} := if {flag} then ({rhs}) else {tgt};" + _lines(piece))
                else:
                    out.append(f"if {flag} then {stmt} end if;" + _lines(piece))
            else:
                out.append(piece)
        return " ".join(out)

    def predicate(self, s: _Stmt, outer: str = "") -> str:
        """``if c1 then A elseif c2 then B else C end if`` as flags and guarded statements
        (``outer``: the flag of an enclosing branch, or '')."""
        flags, sets, seen = [], [], []
        for cond, _ in s.branches:
            f = self.new_flag()
            c = " ".join(_strip_comments(cond).split())
            parts = ([outer] if outer else []) + [f"not {g}" for g in seen] + [f"({c})"]
            sets.append(f"{f} := {' and '.join(parts)};")
            flags.append(f)
            seen.append(f)
        else_flag = None
        if s.orelse is not None:
            else_flag = self.new_flag()
            parts = ([outer] if outer else []) + [f"not {g}" for g in seen]
            sets.append(f"{else_flag} := {' and '.join(parts)};")
        out = [" ".join(sets)]
        for f, (_, body) in zip(flags, s.branches, strict=True):
            out.append(self.guarded(body, f))
        if else_flag is not None and s.orelse is not None:
            out.append(self.guarded(s.orelse, else_flag))
        text = " ".join(out)
        # the line breaks of the statement that are not in its guarded statements
        missing = self.text[s.start : s.end].count("\n") - text.count("\n")
        return text + "\n" * max(missing, 0)


def _functions(toks: list[_Tok]) -> list[tuple[int, int, int]]:
    """(token index of the name after ``function``, index of ``algorithm``, index of the
    token after the algorithm's statements) for each function with an algorithm."""
    out = []
    for k, t in enumerate(toks):
        if t.text != "function" or (k and toks[k - 1].text in ("end", ".")):
            continue
        if k + 1 >= len(toks):
            continue
        first = k + 2 if toks[k + 1].text == "extends" else k + 1  # function extends f
        if first >= len(toks):
            continue
        name = toks[first].text
        depth = 0
        for j in range(first + 1, len(toks)):
            tt = toks[j].text
            if tt in ("model", "block", "package", "connector", "record") and toks[
                    j - 1].text != "end":
                break  # another class begins: this function has no algorithm
            if tt == "function" and toks[j - 1].text != "end":
                depth += 1
            if tt == "end" and j + 1 < len(toks) and toks[j + 1].text == name and depth == 0:
                break
            if tt == "algorithm" and depth == 0:
                out.append((first, j, -1))
                break
    return out


def rewrite_function_branches(text: str) -> tuple[str, int]:
    """``text`` with the if-statements of functions whose branches hold loops
    predicated (see the module docstring); and how many were rewritten."""
    if "function" not in text or not re.search(r"\b(for|while)\b", text):
        return text, 0
    toks = tokens(text)
    edits: list[tuple[int, int, str]] = []  # (start, end, replacement)
    count = 0
    for _name_k, alg_k, _ in _functions(toks):
        p = _Parser(text, toks, alg_k + 1)
        try:
            stmts = p.block(("end", "annotation", "external", "protected", "public"))
        except _Unparsable:
            continue
        fresh: list[str] = []
        em = _Emitter(text, fresh)
        local: list[tuple[int, int, str]] = []
        scalars = _scalar_declarations(text[toks[_name_k].start : toks[alg_k].start])
        defined: set[str] = set()  # assigned (anywhere) by the statements before
        for s in stmts:
            if s.kind == "if" and s.has_loop():
                em.assigned = set()
                body = em.predicate(s)
                # a variable a guarded assignment reads back must have a value: outputs and
                # locals not assigned before get one first (0, false), so no path leaves
                # them undefined (the original assigns them on the paths that use them)
                init = " ".join(f"{v} := {scalars[v]};" for v in sorted(em.assigned)
                                if v in scalars and v not in defined)
                if any(v not in scalars and v not in defined for v in em.assigned):
                    local = []
                    break  # an array or a record assigned in a branch: left for rumoca
                local.append((s.start, s.end, f"{init} {body}" if init else body))
            defined |= _targets(s, text)
        if not local:
            continue
        decl = f"protected Boolean {', '.join(fresh)} \"branch flags (railcosim)\"; "
        a = toks[alg_k]
        edits.append((a.start, a.start, decl))
        edits.extend(local)
        count += len(local)
    for start, end, new in sorted(edits, reverse=True):
        text = text[:start] + new + text[end:]
    return text, count


def _targets(s: _Stmt, text: str) -> set[str]:
    """The variables statement ``s`` assigns, in any of its branches or loops."""
    out: set[str] = set()
    if s.kind == "simple":
        m = _ASSIGN.match(" ".join(_strip_comments(text[s.start : s.end]).split()))
        if m:
            out.add(m.group("target").split("[")[0].strip())
        else:  # (a, b) := f(x): every name in the parentheses
            head = text[s.start : s.end].split(":=", 1)[0]
            out.update(re.findall(r"[A-Za-z_]\w*", head))
    for body in [b for _, b in s.branches] + [s.orelse or [], s.body]:
        for sub in body:
            out |= _targets(sub, text)
    return out


def _scalar_declarations(decls: str) -> dict[str, str]:
    """Scalar Real/Integer/Boolean variables declared without a binding in ``decls`` (a
    function's declarations), with the value that gives them one (0 or false)."""
    out: dict[str, str] = {}
    for m in _SCALAR_DECL.finditer(decls):
        zero = "false" if m.group("type") == "Boolean" else "0"
        for part in re.split(r",(?![^()]*\))", m.group("names")):
            name = re.match(r"\s*([A-Za-z_]\w*)", part)
            if name:
                out[name.group(1)] = zero
    return out


# ------------------------------------------------------------ call bindings
_BINDING = re.compile(
    r"(?P<head>(?<![\w.])(?:Real|Integer)\s+[A-Za-z_]\w*\s*(?:\((?P<mod>[^()]*(?:\([^()]*\)"
    r"[^()]*)*)\))?\s*=\s*)(?P<call>[A-Za-z_][\w.]*\s*\()"
)


def rewrite_call_bindings(text: str) -> tuple[str, int]:
    """``Real y = f(...)`` (and Integer) with a call as the whole binding, outside
    parameter/constant declarations, written ``Real y = 0 + f(...)``."""
    if "(" not in text:
        return text, 0
    quoted = _quoted_spans(text)
    out, last, count = [], 0, 0
    for m in _BINDING.finditer(text):
        if _inside(quoted, m.start()):
            continue
        # the call must be the whole binding: after its closing parenthesis only a
        # description string, an annotation or the ';'
        j = _close(text, m.end("call") - 1)
        if j is None:
            continue
        rest = text[j:].lstrip()
        if not (rest.startswith(";") or rest.startswith('"') or rest.startswith("annotation")):
            continue
        line_start = text.rfind("\n", 0, m.start()) + 1
        before = text[line_start : m.start()]
        if re.search(r"\b(parameter|constant|input|function)\b", before) or "'" in before:
            continue
        out.append(text[last : m.start("call")])
        out.append("0 + ")
        last = m.start("call")
        count += 1
    out.append(text[last:])
    return "".join(out), count


def _close(text: str, open_paren: int) -> int | None:
    """Index after the parenthesis closing the one at ``open_paren``."""
    depth, j = 0, open_paren
    while j < len(text):
        c = text[j]
        if c in "\"'":
            k = j + 1
            while k < len(text) and text[k] != c:
                k += 2 if text[k] == "\\" else 1
            j = k + 1
            continue
        if c == "(":
            depth += 1
        elif c == ")":
            depth -= 1
            if depth == 0:
                return j + 1
        j += 1
    return None


def _quoted_spans(text: str) -> list[tuple[int, int]]:
    """(start, end) of every string, quoted identifier and comment of ``text``."""
    spans, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            spans.append((i, j + 1))
            i = j + 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            spans.append((i, j))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            spans.append((i, j))
            i = j
        else:
            i += 1
    return spans


def _inside(spans: list[tuple[int, int]], pos: int) -> bool:
    import bisect

    k = bisect.bisect_right(spans, (pos, float("inf"))) - 1
    return k >= 0 and spans[k][0] <= pos < spans[k][1]


def _strip_comments(text: str) -> str:
    """``text`` without its ``//`` and ``/* */`` comments (strings kept)."""
    out, last = [], 0
    for a, b in _quoted_spans(text):
        if text[a] in "/":
            out.append(text[last:a])
            out.append(" ")
            last = b
    out.append(text[last:])
    return "".join(out)
