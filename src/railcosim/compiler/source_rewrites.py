"""Source rewrites before rumoca reads the sources: constructs rumoca 0.10.2 cannot
export, written as equivalent Modelica it can.

1. ``mod``/``rem``/``div`` (below): exported with dangling expression references when
   their arguments are not literal constants (the equation that holds one is lost).
2. Loops inside if-branches of functions, predicated (``function_branches``).
3. A function call as the whole binding of a Real/Integer declaration, which rumoca
   counts once per element of an array argument (``function_branches``).
4. Algorithm sections of models made of scalar assignments and if-statements, written as
   the equations of their final values (``model_algorithms``).
5. ``der(expression)`` in models, through an auxiliary variable (``der_expressions``).

Each rewrite is textual but careful (strings, comments and quoted identifiers skipped;
anything unusual left for rumoca to report) and keeps every line where it was, so the
places in error messages stay right. A rewritten file that no longer parses is used as
it was (never a broken library). Files that need no rewrite are read where they are; the
others are written, rewritten, into an overlay of their root (:func:`overlay_roots`,
cached by the identity of every file of the root), whose paths :func:`restore_paths`
maps back in messages.

**mod, rem, div** are written by the definitions of the Modelica Language Specification
3.6, section 3.7.2 (``floor`` and ``integer`` are event-generating like the three
functions, so events stay where they were):

* ``mod(x, y) = x - floor(x/y)*y``
* ``div(x, y)`` = the algebraic quotient with its fractional part discarded
* ``rem(x, y) = x - div(x, y)*y``

``floor`` is written as ``integer()``, whose result is Integer: ``mod(i, j)`` of two
Integers stays an Integer (``i - integer(i/j)*j``), and of Reals a Real. A call needs two
positional arguments, and a name declared as a class of its own in the sources (a user
function ``mod``) is not touched.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from .der_expressions import rewrite_der_expressions
from .errors import BuildError
from .function_branches import rewrite_call_bindings, rewrite_function_branches
from .model_algorithms import rewrite_model_algorithms

NAMES = ("mod", "rem", "div")
_QUICK = re.compile(r"\b(?:mod|rem|div)\s*\(")
_DECLARED = re.compile(
    r"\b(?:function|model|block|class|package|type|record|connector|operator)\s+(mod|rem|div)\b"
)
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _skip(text: str, i: int) -> int:
    """Index after the string, comment or quoted identifier starting at ``i`` (else ``i``)."""
    c = text[i]
    if c == '"' or c == "'":
        j = i + 1
        while j < len(text):
            if text[j] == "\\":
                j += 2
                continue
            if text[j] == c:
                return j + 1
            j += 1
        return len(text)
    if text.startswith("//", i):
        j = text.find("\n", i)
        return len(text) if j < 0 else j
    if text.startswith("/*", i):
        j = text.find("*/", i + 2)
        return len(text) if j < 0 else j + 2
    return i


def _arguments(text: str, open_paren: int) -> tuple[list[str], int] | None:
    """The top-level comma-separated arguments of the call whose ``(`` is at
    ``open_paren``, and the index after its ``)``; None when unbalanced."""
    depth, j, start, args = 0, open_paren, open_paren + 1, []
    closing = {")": "(", "]": "[", "}": "{"}
    stack: list[str] = []
    while j < len(text):
        k = _skip(text, j)
        if k != j:
            j = k
            continue
        c = text[j]
        if c in "([{":
            stack.append(c)
            depth += 1
        elif c in ")]}":
            if not stack or stack.pop() != closing[c]:
                return None
            depth -= 1
            if depth == 0:
                args.append(text[start:j])
                return args, j + 1
        elif c == "," and depth == 1:
            args.append(text[start:j])
            start = j + 1
        j += 1
    return None


def _one_line(expr: str) -> str:
    """``expr`` without comments and line breaks (a copy that must not add lines)."""
    out, j = [], 0
    while j < len(expr):
        k = _skip(expr, j)
        if k != j:
            piece = expr[j:k]
            if piece[0] in "\"'":
                out.append(piece.replace("\n", " "))  # a string argument: kept, joined
            j = k
            continue
        out.append(" " if expr[j] in "\r\n" else expr[j])
        j += 1
    return "".join(out).strip()


def _is_named(arg: str) -> bool:
    """``name = value`` (a named argument), not ``a == b`` or a relation."""
    m = re.match(r"\s*[A-Za-z_][A-Za-z0-9_]*\s*=(?!=)", arg)
    return m is not None


def _quotient(x: str) -> str:
    """div of the quotient text ``x``: its integer part, rounded towards zero."""
    return f"(if {x} >= 0 then integer({x}) else -integer(-{x}))"


def _replacement(name: str, a: str, b: str) -> str:
    q = f"({a})/({b})"
    if name == "mod":
        return f"(({a}) - integer({q})*({b}))"
    if name == "div":
        return _quotient(q)
    return f"(({a}) - {_quotient(q)}*({b}))"


def rewrite_quotients(text: str, skip: frozenset[str] = frozenset()) -> tuple[str, int]:
    """``text`` with its calls of mod/rem/div (less those in ``skip``) written out; and
    the number of calls rewritten. Nested calls are rewritten from the inside out."""
    if not _QUICK.search(text):
        return text, 0
    out: list[str] = []
    count, i, n = 0, 0, len(text)
    while i < n:
        k = _skip(text, i)
        if k != i:
            out.append(text[i:k])
            i = k
            continue
        m = _IDENT.match(text, i)
        if m is None:
            out.append(text[i])
            i += 1
            continue
        word, end = m.group(0), m.end()
        p = i - 1
        while p >= 0 and text[p] in " \t\r\n":
            p -= 1
        prev = text[p] if p >= 0 else ""
        j = end
        while j < n and text[j] in " \t\r\n":
            j += 1
        if word in NAMES and word not in skip and prev != "." and j < n and text[j] == "(":
            parsed = _arguments(text, j)
            if parsed is not None and len(parsed[0]) == 2 and not any(
                    _is_named(a) for a in parsed[0]):
                (a_raw, b_raw), after = parsed
                a_in, na = rewrite_quotients(a_raw, skip)
                b_in, nb = rewrite_quotients(b_raw, skip)
                if a_in.strip() and b_in.strip():
                    # the copies of the arguments on one line; the line breaks of the call
                    # follow it, so the lines after it keep their numbers
                    out.append(_replacement(word, _one_line(a_in), _one_line(b_in)))
                    out.append("\n" * (a_in.count("\n") + b_in.count("\n")))
                    count += 1 + na + nb
                    i = after
                    continue
        out.append(word)
        i = end
    return "".join(out), count


def declared_names(texts: list[str]) -> frozenset[str]:
    """The names among mod/rem/div that the sources declare as classes of their own."""
    found: set[str] = set()
    for t in texts:
        found.update(_DECLARED.findall(t))
    return frozenset(found)


@dataclass
class Overlay:
    """The roots to hand to rumoca, and the map from overlay folders back to the
    originals (for messages and source maps)."""

    entry: Path
    roots: list[Path]
    back: dict[str, str] = field(default_factory=dict)
    rewritten: int = 0


def _mo_files(root: Path) -> list[Path]:
    return sorted(p for p in root.rglob("*") if p.suffix == ".mo" or p.name == "package.order")


def _rewriter_id() -> str:
    """The rewrites' own identity (part of the overlay cache key): a changed rewrite
    never reuses an overlay written by another."""
    h = hashlib.sha256()
    here = Path(__file__)
    for mod in (here, here.with_name("function_branches.py"),
                here.with_name("model_algorithms.py"), here.with_name("der_expressions.py")):
        h.update(mod.read_bytes())
    return h.hexdigest()[:16]


def _parses(text: str) -> bool:
    import rumoca

    return not [d for d in rumoca.validate_source(text) if d.rule == "syntax-error"]


def rewrite_source(text: str, skip: frozenset[str] = frozenset()) -> tuple[str, int]:
    """``text`` with the three rewrites applied, and how many places were rewritten. A
    rewrite whose result does not parse (where the original did) is dropped."""
    total = 0
    for step in (lambda t: rewrite_quotients(t, skip), rewrite_function_branches,
                 rewrite_call_bindings, rewrite_model_algorithms, rewrite_der_expressions):
        new, n = step(text)
        if n and (_parses(new) or not _parses(text)):
            text, total = new, total + n
    return text, total


def overlay_roots(entry: Path, roots: list[Path], cache: Path) -> Overlay:
    """``entry`` and ``roots`` with every root (and the entry file, when it is outside
    them) that holds something to rewrite replaced by an overlay under ``cache``: the
    same tree of .mo files, the rewritten ones written there and the others hard-linked
    (copied across file systems). Which files a root needs rewritten is cached by the
    identity (path, size, modification time, inode) of all its files: a file edited or
    replaced since gives a new overlay, never a stale one."""
    result = Overlay(entry, list(dict.fromkeys(roots)))
    units: list[tuple[Path, list[Path]]] = [(r, _mo_files(r)) for r in result.roots]
    if not any(entry.resolve().is_relative_to(r.resolve()) for r in roots):
        units.append((entry.parent, [entry]))
    base = cache / "source-rewrites"
    for root, files in units:
        digest = hashlib.sha256(f"{_rewriter_id()}|{root.resolve()}".encode())
        for f in files:
            st = f.stat()
            digest.update(f"{f}|{st.st_size}|{st.st_mtime_ns}|{st.st_ino}".encode())
        key = digest.hexdigest()[:24]
        target, marker = base / key, base / f"{key}.json"
        count = None
        if marker.is_file():
            try:
                count = int(json.loads(marker.read_text())["rewritten"])
            except (OSError, ValueError, KeyError):
                count = None
        if count is None or (count and not target.is_dir()):
            count = _build_overlay(root, files, target)
            base.mkdir(parents=True, exist_ok=True)
            tmp = marker.with_name(f"{marker.name}.{os.getpid()}.tmp")
            tmp.write_text(json.dumps({"root": str(root), "rewritten": count}))
            tmp.replace(marker)
        if not count:
            continue
        result.rewritten += count
        result.back[str(target)] = str(root)
        if root in result.roots:
            result.roots[result.roots.index(root)] = target
        if entry.resolve().is_relative_to(root.resolve()):
            result.entry = target / entry.resolve().relative_to(root.resolve())
    return result


def _build_overlay(root: Path, files: list[Path], target: Path) -> int:
    """Rewrite the files of ``root`` into ``target`` (none written when nothing needs a
    rewrite); the number of places rewritten."""
    texts = {f: f.read_text(encoding="utf-8", errors="replace") for f in files
             if f.suffix == ".mo"}
    skip = declared_names(list(texts.values()))
    new = {f: rewrite_source(t, skip) for f, t in texts.items()}
    new = {f: t for f, t in new.items() if t[1]}
    if not new:
        return 0
    tmp = target.with_name(f"{target.name}.{os.getpid()}.tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    for f in files:
        dst = tmp / f.relative_to(root)
        dst.parent.mkdir(parents=True, exist_ok=True)
        if f in new:
            dst.write_text(new[f][0], encoding="utf-8")
            continue
        # a hard link (or a copy): rumoca resolves symbolic links and would then read
        # the neighbours of the original file, not the overlay's
        try:
            os.link(f, dst)
        except OSError:
            shutil.copyfile(f, dst)
    try:
        tmp.rename(target)
    except OSError:  # another build made it meanwhile
        shutil.rmtree(tmp, ignore_errors=True)
    return sum(c for _, c in new.values())


_PLACE = re.compile(r"([^\s\[\]'\"]+\.mo):(\d+)")


def rewrite_error(message: str, back: dict[str, str], model_name: str) -> BuildError | None:
    """A rumoca error about a line a rewrite wrote, as a refusal of the construct the
    user wrote (else None): ``der()`` of a non-scalar expression (rumoca reports a
    dimension mismatch of the auxiliary variable)."""
    from .errors import UnsupportedModelicaError

    for m in _PLACE.finditer(message):
        path, line = m.group(1), int(m.group(2))
        if not any(path.startswith(over) for over in back):
            continue
        try:
            text = Path(path).read_text(encoding="utf-8").splitlines()[line - 1]
        except (OSError, IndexError):
            continue
        aux = re.search(r'protected Real (_rcs_der\w+) "der\((.*?)\) is der', text)
        if aux:
            where = restore_paths(f"{path}:{line}", back)
            return UnsupportedModelicaError(
                f"{where}: der({aux.group(2)}) of an expression that is not a scalar is not "
                f"supported by the embedded compiler (model '{model_name}'); write der() of "
                "each variable (rumoca 0.10.2 takes der() of variables only)")
    return None


def restore_paths(text: str, back: dict[str, str]) -> str:
    """``text`` with the overlay folders replaced by the original ones."""
    for over, orig in back.items():
        text = text.replace(over, orig)
    return text
