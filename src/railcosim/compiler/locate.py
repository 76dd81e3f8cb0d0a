"""Find where a name is used in the Modelica sources, for error messages (file:line)."""

from __future__ import annotations

import re
from pathlib import Path

_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')


def locate_name(files: list[Path], name: str) -> tuple[Path, int] | None:
    """First (file, line) where ``name`` occurs as a whole name outside comments and strings.

    Dotted names are tried in full, then by their last part. Block comments are not
    recognised (a hit inside one is possible; it only makes the line a worse hint).
    """
    candidates = [name]
    if "." in name:
        candidates.append(name.rsplit(".", 1)[1])
    for candidate in candidates:
        pattern = re.compile(rf"(?<![\w.]){re.escape(candidate)}(?![\w])")
        for file in files:
            try:
                text = file.read_text(encoding="utf-8")
            except (OSError, UnicodeDecodeError):
                continue
            for lineno, line in enumerate(text.splitlines(), start=1):
                code = _STRING.sub('""', line.split("//", 1)[0])
                if pattern.search(code):
                    return file, lineno
    return None


_HEAD = re.compile(
    r"\b(?:(?:partial|encapsulated|replaceable|redeclare|final|inner|outer|expandable|"
    r"impure|pure|operator)\s+)*"
    r"(model|block|class|package|connector|record|function|type)\s+([A-Za-z_]\w*)\s*(=)?"
)
_END = re.compile(r"\bend\s+([A-Za-z_]\w*)\s*;")


def _blank(text: str) -> str:
    """Comments and string literals replaced by spaces (offsets and line numbers kept)."""

    def spaces(m: re.Match) -> str:
        return re.sub(r"[^\n]", " ", m.group(0))

    return re.sub(r'"(?:[^"\\]|\\.)*"|/\*.*?\*/|//[^\n]*', spaces, text, flags=re.S)


def class_at(file: Path, line: int) -> str | None:
    """Qualified name of the innermost class whose definition contains ``line`` of ``file``.

    The name starts with the file's ``within`` clause. None when the file cannot be read
    or the line is outside every class.
    """
    try:
        text = _blank(file.read_text(encoding="utf-8", errors="replace"))
    except OSError:
        return None
    lines = text.split("\n")
    if not 1 <= line <= len(lines):
        return None
    offset = sum(len(x) + 1 for x in lines[: line - 1])
    within = re.search(r"^\s*within\s*([\w.]*)\s*;", text, re.M)
    prefix = [within.group(1)] if within and within.group(1) else []
    events = [(m.start(), 0, m) for m in _HEAD.finditer(text)]
    events += [(m.start(), 1, m) for m in _END.finditer(text)]
    stack: list[str] = []
    best: list[str] | None = None
    for pos, kind, m in sorted(events, key=lambda e: e[0]):
        if pos > offset + len(lines[line - 1]):
            break
        if kind == 0:
            if m.group(3):  # short class definition `model A = B(...)`: one line or so
                end = text.find(";", m.end())
                if pos <= offset + len(lines[line - 1]) and (end < 0 or end >= offset):
                    best = stack + [m.group(2)]
                continue
            stack.append(m.group(2))
        elif stack and stack[-1] == m.group(1):
            if m.end() < offset:
                stack.pop()
            else:
                break  # this `end` is on or after the line: the class contains it
    names = best if best is not None and len(best) > len(stack) else stack
    return ".".join(prefix + names) if names else None


def locate_model_algorithm(files: list[Path], class_name: str) -> tuple[Path, int] | None:
    """(file, line) of an ``algorithm`` section of the class ``class_name`` (for rumoca's
    refusals of model algorithms, which name no place); None if it has none there."""
    from .function_branches import class_scopes, tokens

    for file in files:
        try:
            text = file.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            continue
        if "algorithm" not in text:
            continue
        toks = tokens(text)
        for k, stack in class_scopes(toks):
            tok = toks[k]
            if tok.text == "algorithm" and stack and stack[-1] != "function":
                line = text.count("\n", 0, tok.start) + 1
                if class_at(file, line) == class_name:
                    return file, line
    return None
