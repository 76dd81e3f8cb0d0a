"""``der(expression)`` in a model written with an auxiliary variable (a source rewrite,
see source_rewrites).

rumoca 0.10.2 accepts ``der(v)`` of a variable only (``der(x*y)`` is refused). By
definition ``der(e)`` is the derivative of the value of ``e``, so each such call in an
equation section of a model is written ``der(_rcs_derK)`` with a protected variable
``Real _rcs_derK`` and the equation ``_rcs_derK = e``, both put in front of the section
(a ``protected`` element and an equation section of their own; the section keyword
follows them). The index reduction then treats ``_rcs_derK`` like any variable whose
derivative is used.

Left alone (rumoca then reports the call): ``der`` of a name (``der(x)``, ``der(a.b[2])``),
a call that reads an iterator of an enclosing ``for`` equation (the auxiliary variable
would live outside the loop), calls in functions and algorithm sections. An argument
that is not a scalar makes rumoca report a type error naming ``_rcs_derK``; the front
end turns that into a refusal of ``der()`` of a non-scalar expression. Lines keep their
numbers.
"""

from __future__ import annotations

import hashlib
import re

from .function_branches import _close, _strip_comments, class_boundary, tokens

#: der of a (dotted, possibly subscripted) name: rumoca's own case
_PLAIN = re.compile(r"^\s*[A-Za-z_]\w*(?:\s*\[[^\]]*\])?(?:\s*\.\s*[A-Za-z_]\w*"
                    r"(?:\s*\[[^\]]*\])?)*\s*$")
AUX = "_rcs_der"


def rewrite_der_expressions(text: str) -> tuple[str, int]:
    """``text`` with ``der(expression)`` in the equation sections of its models written
    with auxiliary variables; and how many calls were rewritten."""
    if "der" not in text or not re.search(r"\bder\s*\(", text):
        return text, 0
    toks = tokens(text)
    # names unique across files too (a class may extend one of another file)
    tag = hashlib.sha1(text.encode()).hexdigest()[:6]
    stack: list[str] = []  # enclosing class kinds
    section: tuple[str, int] | None = None  # ("equation"|"other", offset of its keyword)
    loops: list[str] = []  # iterators of the enclosing for-equations
    inserts: dict[int, list[str]] = {}  # offset of a section keyword -> its prefix
    edits: list[tuple[int, int, str]] = []
    count = 0
    k = 0
    while k < len(toks):
        t = toks[k].text
        prev = toks[k - 1].text if k else ""
        nxt = toks[k + 1].text if k + 1 < len(toks) else ""
        boundary = class_boundary(toks, k)
        if boundary == "end":
            if stack:
                stack.pop()
            section, loops = None, []
        elif boundary is not None:
            stack.append(boundary)
            section = None
        elif t == "equation":
            start = toks[k - 1].start if prev == "initial" else toks[k].start
            section = ("equation", start)
            loops = []
        elif t in ("algorithm", "public", "protected"):
            section = ("other", toks[k].start)
        elif t == "for" and section and section[0] == "equation" and re.match(r"[A-Za-z_]",
                                                                               nxt):
            loops.append(nxt)
        elif t == "end" and nxt == "for" and loops:
            loops.pop()
        elif (t == "der" and nxt == "(" and prev != "." and section and section[0] ==
              "equation" and stack and stack[-1] != "function"):
            open_at = toks[k + 1].start
            close = _close(text, open_at)
            if close is not None:
                arg = text[open_at + 1 : close - 1]
                names = {x.text for x in tokens(arg)}
                if not _PLAIN.match(_strip_comments(arg)) and not names & set(loops) and (
                        "der" not in names):
                    count += 1
                    aux = f"{AUX}_{tag}_{count}"
                    one = " ".join(_strip_comments(arg).split())
                    desc = one.replace('"', "'").replace("\\", "/")
                    inserts.setdefault(section[1], []).append(
                        f'protected Real {aux} "der({desc}) is der({aux})"; equation '
                        f"{aux} = {one}; ")
                    edits.append((toks[k].start, close,
                                  f"der({aux})" + "\n" * arg.count("\n")))
                    while k < len(toks) and toks[k].start < close:
                        k += 1
                    continue
        k += 1
    for at, pieces in inserts.items():
        edits.append((at, at, "".join(pieces)))
    for start, end, new in sorted(edits, key=lambda e: (e[0], e[1]), reverse=True):
        text = text[:start] + new + text[end:]
    return text, count
