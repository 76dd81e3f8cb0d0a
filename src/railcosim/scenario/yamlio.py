"""YAML reading with line numbers and duplicate-key detection.

PyYAML's SafeLoader silently keeps the last of two equal keys; here that is
an error. :func:`read_yaml` returns the data and a :class:`LineMap` that
maps a field path to the line where it is written.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from .errors import PathT, ScenarioError

__all__ = ["LineMap", "read_yaml"]


class LineMap:
    """Field path -> 1-based line; unknown paths fall back to their longest known prefix."""

    def __init__(self) -> None:
        self._lines: dict[PathT, int] = {(): 1}

    def add(self, path: PathT, line: int) -> None:
        self._lines.setdefault(path, line)

    def __call__(self, path: PathT) -> int | None:
        path = tuple(path)
        while path not in self._lines:
            path = path[:-1]
        return self._lines[path]

    def index(self, node: yaml.Node, path: PathT = ()) -> None:
        if isinstance(node, yaml.MappingNode):
            for key_node, value_node in node.value:
                key = key_node.value if isinstance(key_node, yaml.ScalarNode) else str(key_node)
                child = (*path, key)
                self.add(child, key_node.start_mark.line + 1)
                self.index(value_node, child)
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                child = (*path, i)
                self.add(child, item.start_mark.line + 1)
                self.index(item, child)


class _Loader(yaml.SafeLoader):
    """SafeLoader that rejects duplicate mapping keys."""


class _DuplicateKey(Exception):  # noqa: N818 - internal signal
    def __init__(self, key: Any, line: int, first: int) -> None:
        super().__init__(key)
        self.key, self.line, self.first = key, line, first


def _construct_mapping(loader: _Loader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        line = key_node.start_mark.line + 1
        if key in seen:
            raise _DuplicateKey(key, line, seen[key])
        seen[key] = line
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)

# YAML 1.1 (PyYAML) reads `1e-3` (no decimal point) as a string; YAML 1.2 and every
# engineer read it as a number. Resolve the YAML 1.2 float forms as floats.
_FLOAT_12 = re.compile(
    r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)(?:[eE][-+]?[0-9]+)?$"
    r"|^[-+]?\.(?:inf|Inf|INF)$|^\.(?:nan|NaN|NAN)$"
)
_Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:float"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))
# integers keep precedence (resolvers are tried in order): re-add int after float for digits
for _first in list("-+0123456789"):
    _Loader.yaml_implicit_resolvers[_first] = sorted(
        _Loader.yaml_implicit_resolvers.get(_first, []),
        key=lambda item: 0 if item[0] == "tag:yaml.org,2002:int" else 1,
    )


def read_yaml(path: Path, display: str, what: str = "scenario file") -> tuple[Any, LineMap]:
    """Parse one YAML document; errors name the file (``display``), line and column."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError.single(display, None, (), "file not found", what) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError.single(display, None, (), f"cannot read file: {exc}", what) from None
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        data = loader.construct_document(node) if node is not None else None
    except _DuplicateKey as exc:
        raise ScenarioError.single(
            display,
            exc.line,
            (),
            f"duplicate key '{exc.key}' (first given on line {exc.first})",
            what,
        ) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        col = f", column {mark.column + 1}" if mark is not None else ""
        problem = exc.problem or "syntax error"
        context = ""
        if exc.context:
            cm = exc.context_mark
            at = f" at line {cm.line + 1}, column {cm.column + 1}" if cm is not None else ""
            context = f" ({exc.context}{at})"
        raise ScenarioError.single(
            display, line, (), f"YAML syntax error{col}: {problem}{context}", what
        ) from None
    except yaml.YAMLError as exc:
        raise ScenarioError.single(display, None, (), f"YAML error: {exc}", what) from None
    finally:
        loader.dispose()
    lines = LineMap()
    if node is not None:
        lines.index(node)
    return data, lines
