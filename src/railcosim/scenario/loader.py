"""Loading scenario files and sweep files."""

from __future__ import annotations

import copy
import itertools
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .errors import (
    FieldProblem,
    PathT,
    Problem,
    ScenarioError,
    format_path,
    problems_from_validation_error,
    walk,
)
from .model import Scenario
from .yamlio import LineMap, read_yaml

__all__ = ["SweepCase", "SweepFile", "load_scenario", "load_sweep", "load_sweep_cases"]


def _validate(data: Any, *, file: str, base_dir: Path, lines: LineMap, source: Path) -> Scenario:
    if not isinstance(data, dict):
        got = "an empty file" if data is None else type(data).__name__
        raise ScenarioError.single(file, 1, (), f"expected a mapping of scenario fields, got {got}")
    try:
        scenario = Scenario.model_validate(data, context={"base_dir": base_dir})
    except ValidationError as exc:
        raise ScenarioError(
            file, problems_from_validation_error(exc, Scenario, file, lines)
        ) from None
    except FieldProblem as exc:
        raise ScenarioError(file, [Problem(file, lines(exc.path), exc.path, exc.message)]) from None
    scenario._source = source
    scenario._lines = lines
    return scenario


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario YAML file.

    Relative paths (system, fmus, track.route, outputs.dir) are resolved
    against the file's directory; the operating speed is computed. Files are
    not required to exist (see :meth:`Scenario.check_files`), except a route
    file whose curve sets the speed. Raises :class:`ScenarioError` naming the
    file, the line, the field path and what was expected.
    """
    display = str(path)
    path = Path(path)
    data, lines = read_yaml(path, display)
    if isinstance(data, dict) and ("vary" in data or "base" in data):
        key = "vary" if "vary" in data else "base"
        raise ScenarioError.single(
            display,
            lines((key,)),
            (key,),
            "this is a sweep file; load it with load_sweep "
            "(railcosim sweep), not as a single scenario",
        )
    scenario = _validate(
        data, file=display, base_dir=path.resolve().parent, lines=lines, source=path.resolve()
    )
    scenario._text = path.read_text(encoding="utf-8")
    _ = scenario.speed_mps  # route files: read now, so errors surface at load time
    return scenario


# --------------------------------------------------------------------------------------
# sweeps

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)")


def parse_field_path(text: str) -> PathT:
    """'track.segments[2].radius_m' -> ('track', 'segments', 2, 'radius_m')."""
    parts: list[str | int] = []
    for piece in text.split("."):
        m = _TOKEN.fullmatch(piece)
        if m is None:
            raise ValueError(
                f"expected a dotted field path like track.segments[2].radius_m, got {text!r}"
            )
        parts.append(m.group(1))
        parts.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    return tuple(parts)


class SweepFile(BaseModel):
    """A sweep: a base scenario and the fields to vary (cross product).

    ``base``: path of the base scenario YAML, relative to the sweep file.
    ``vary``: dotted field path -> list of values; the cases are the cross
    product, the first key outermost (varies slowest). A key may name
    several comma-separated paths varied together ("steering.mode, system")
    with a list of value lists ([[passive, a.ssd], [active, b.ssd]]); the
    case name uses the first value. Path-valued fields (system, fmus.*,
    track.route, outputs.dir) are relative to the sweep file.
    ``link``: target path -> source path (a varied field); the target gets the
    source's value in every case (e.g. keep two conicities equal).
    ``labels``: vary key -> short label used in case names (default: the
    last path component followed by '-'; '' gives the bare value).
    ``prefix``: optional prefix of every case name.
    """

    model_config = ConfigDict(extra="forbid", use_attribute_docstrings=True)

    base: Path
    """Base scenario file, relative to the sweep file."""
    vary: Annotated[dict[str, Annotated[list[Any], Field(min_length=1)]], Field(min_length=1)]
    """Field path -> values."""
    link: dict[str, str] = Field(default_factory=dict)
    """Field path -> vary key whose value it takes."""
    labels: dict[str, str] = Field(default_factory=dict)
    """Vary key -> label in case names."""
    prefix: str | None = None
    """Prefix of the case names (joined with '_')."""


@dataclass(frozen=True)
class SweepCase:
    """One case of a sweep: its name, the validated scenario and the varied values."""

    name: str
    scenario: Scenario
    values: dict[str, Any] = field(default_factory=dict)


def _format_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value).replace("-", "m")
    if isinstance(value, float):
        if math.isfinite(value) and value == int(value):
            return str(int(value)).replace("-", "m")
        return repr(value).replace(".", "p").replace("-", "m")
    if isinstance(value, str):
        return re.sub(r"[^A-Za-z0-9_.\-]+", "-", value)
    raise ValueError(f"expected a number, string or boolean, got {type(value).__name__}")


def _set(data: Any, path: PathT, value: Any) -> None:
    node = data
    for depth, key in enumerate(path):
        last = depth == len(path) - 1
        where = format_path(path[: depth + 1])
        if isinstance(key, int):
            if not isinstance(node, list):
                raise ValueError(
                    f"{format_path(path[:depth]) or 'top level'} is not a list in the base scenario"
                )
            if not 0 <= key < len(node):
                raise ValueError(
                    f"{where}: index out of range, the base scenario has "
                    f"{len(node)} entries in {format_path(path[:depth])}"
                )
        else:
            if not isinstance(node, dict):
                raise ValueError(
                    f"{format_path(path[:depth]) or 'top level'} is not a mapping "
                    "in the base scenario"
                )
            if not last and key not in node:
                node[key] = {}
        if last:
            node[key] = copy.deepcopy(value)
        else:
            node = node[key]


def _get(data: Any, path: PathT) -> Any:
    node = data
    for key in path:
        node = node[key]
    return node


def _resolve_sweep_path_value(path: PathT, value: Any, sweep_dir: Path) -> Any:
    """Path-typed fields given in a sweep are relative to the sweep file: make them absolute."""
    _, tp = walk(Scenario, path)
    if tp is Path and isinstance(value, str) and not Path(value).expanduser().is_absolute():
        return os.path.normpath(sweep_dir / Path(value).expanduser())
    return value


def load_sweep_cases(path: str | Path) -> list[SweepCase]:
    """Expand a sweep file into validated cases (see :class:`SweepFile`)."""
    display = str(path)
    path = Path(path)
    what = "sweep file"
    data, lines = read_yaml(path, display, what)
    if not isinstance(data, dict):
        raise ScenarioError.single(display, 1, (), "expected a mapping with base and vary", what)
    try:
        sweep = SweepFile.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(
            display, problems_from_validation_error(exc, SweepFile, display, lines), what
        ) from None
    sweep_dir = path.resolve().parent
    base_path = sweep.base if sweep.base.is_absolute() else sweep_dir / sweep.base
    base_display = str(base_path)
    load_scenario(base_path)  # the base alone must be valid
    base_data, base_lines = read_yaml(base_path, base_display)

    problems: list[Problem] = []

    def problem(where: PathT, message: str) -> None:
        problems.append(Problem(display, lines(where), where, message))

    # vary groups: key -> (field paths, rows of values)
    groups: dict[str, tuple[list[str], list[PathT], list[list[Any]]]] = {}
    for key, values in sweep.vary.items():
        names = [k.strip() for k in key.split(",")]
        try:
            paths = [parse_field_path(k) for k in names]
        except ValueError as exc:
            problem(("vary", key), str(exc))
            continue
        if len(paths) == 1:
            rows = [[v] for v in values]
        else:
            rows = []
            for i, v in enumerate(values):
                if not isinstance(v, list) or len(v) != len(paths):
                    problem(
                        ("vary", key, i),
                        f"expected a list of {len(paths)} values ({', '.join(names)}), got {v!r}",
                    )
                    break
                rows.append(v)
        groups[key] = (names, paths, rows)
    varied = {n: (key, j) for key, (names, _, _) in groups.items() for j, n in enumerate(names)}
    links: list[tuple[str, PathT, PathT]] = []
    for target, source in sweep.link.items():
        try:
            tpath = parse_field_path(target)
        except ValueError as exc:
            problem(("link", target), str(exc))
            continue
        if source not in varied:
            problem(
                ("link", target),
                f"expected one of the varied fields ({', '.join(varied)}), got {source!r}",
            )
        elif target in varied:
            problem(("link", target), "is also varied; a field is either varied or linked")
        else:
            links.append((target, tpath, parse_field_path(source)))
    for key in sweep.labels:
        if key not in sweep.vary:
            problem(("labels", key), f"expected one of the vary keys ({', '.join(sweep.vary)})")
    if problems:
        raise ScenarioError(display, problems, what)

    last_names = [
        str(next(p for p in reversed(ps[0]) if isinstance(p, str))) for _, ps, _ in groups.values()
    ]
    labels: dict[str, str] = {}
    for key, last in zip(groups, last_names, strict=True):
        if key in sweep.labels:
            labels[key] = sweep.labels[key]
        elif last_names.count(last) == 1:
            labels[key] = f"{last}-"
        else:
            labels[key] = re.sub(r"[^A-Za-z0-9_]+", "_", groups[key][0][0]).strip("_") + "-"

    cases: list[SweepCase] = []
    seen: dict[str, dict[str, Any]] = {}
    keys = list(groups)
    for combo in itertools.product(*(groups[k][2] for k in keys)):
        values: dict[str, Any] = {}
        tokens = []
        case_data = copy.deepcopy(base_data)
        for key, row in zip(keys, combo, strict=True):
            names, paths, _ = groups[key]
            try:
                tokens.append(labels[key] + _format_value(row[0]))
                for p, v in zip(paths, row, strict=True):
                    _set(case_data, p, _resolve_sweep_path_value(p, v, sweep_dir))
            except ValueError as exc:
                raise ScenarioError.single(
                    display, lines(("vary", key)), ("vary", key), str(exc), what
                ) from None
            values.update(zip(names, row, strict=True))
        for target, tpath, spath in links:
            try:
                _set(case_data, tpath, _get(case_data, spath))
            except ValueError as exc:
                raise ScenarioError.single(
                    display, lines(("link", target)), ("link", target), str(exc), what
                ) from None
            values[target] = _get(case_data, spath)
        name = "_".join(([sweep.prefix] if sweep.prefix else []) + tokens)
        if name in seen:
            raise ScenarioError.single(
                display,
                lines(("vary",)),
                ("vary",),
                f"two cases get the same name {name!r} ({seen[name]} and {values}); "
                "give distinct labels",
                what,
            )
        seen[name] = values
        case_data["name"] = name

        try:
            scenario = _validate(
                case_data,
                file=base_display,
                base_dir=base_path.resolve().parent,
                lines=base_lines,
                source=path.resolve(),
            )
        except ScenarioError as exc:
            # problems in varied fields point at the sweep file's vary line,
            # the others at the base file
            fixed = []
            for prob in exc.problems:
                hit = next(
                    (key for key in keys for p in groups[key][1] if prob.path[: len(p)] == p),
                    None,
                )
                if hit is not None:
                    fixed.append(
                        Problem(
                            display, lines(("vary", hit)), prob.path, prob.message, f"case {name}"
                        )
                    )
                else:
                    fixed.append(
                        Problem(prob.file, prob.line, prob.path, prob.message, f"case {name}")
                    )
            raise ScenarioError(display, fixed, what) from None
        cases.append(SweepCase(name, scenario, values))
    return cases


def load_sweep(path: str | Path) -> list[tuple[str, Scenario]]:
    """Expand a sweep file into (case name, Scenario) pairs in a stable order.

    The cross product of the ``vary`` lists, first key outermost; each case's
    ``name`` is its case name, e.g. ``r1000_d85_l0p15_active`` with labels
    r/d/l/'' (decimal point -> 'p', minus -> 'm').
    """
    return [(c.name, c.scenario) for c in load_sweep_cases(path)]
