"""Front end on rumoca: Modelica sources -> rumoca DAE JSON -> flat scalar DAE (CasADi SX).

rumoca (a Modelica compiler written in Rust, pinned to one version in pyproject.toml)
parses, resolves names and modifiers, flattens and classifies the variables. We use
only its DAE JSON export (``Model.to_json("dae")``): typed variable roles, residual
equations, for-equations over evaluated ranges, functions, relations and event
actions. The JSON schema is undocumented and changes between versions, so
:data:`SCHEMA_VERSION` pins it and :func:`validate` checks every node reference
before anything is converted. The embedded source map (the full text of every
loaded file) is used only to turn byte offsets into line numbers and then dropped.

The result is the same :class:`~railcosim.compiler.frontend.FlatModel` that the pymoca
front end produces, so the index-1 transformation, code generation and the C
runtime are shared. Relations (``<, <=, >, >=``) on time-varying operands become
event switches with indicators ``_zc<k> = lhs - rhs`` exactly as in the pymoca path.

What the runtime cannot do (when-equations, pre(), reinit, sample, discrete
variables, clocks, delays) is refused with a one-line message naming the
construct, the model and the source line.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import re
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from . import pymoca_workarounds as wa
from . import source_rewrites, tables
from .errors import BuildError, ModelicaSyntaxError, StructuralError, UnsupportedModelicaError
from .frontend import RELATIONS, Assertion, FlatModel, Reinit, Relation, Scalar
from .lookup import ANNOTATION as LOOKUP_ANNOTATION
from .lookup import Lookups, is_lookup_function

RUMOCA_VERSION = "0.10.2"
SCHEMA_VERSION = 43
#: top-level keys of ``storage`` that the converter reads or refuses
STORAGE_KEYS = (
    "value_types",
    "variables",
    "functions",
    "domains",
    "expressions",
    "continuous_equation_operations",
    "initialization_equation_operations",
    "initial_discrete_values",
    "initial_parameter_values",
    "discrete_real_equations",
    "discrete_value_owners",
    "model_event_transactions",
    "relations",
    "conditions",
    "roots",
    "structured_roots",
    "time_events",
    "event_actions",
    "clocks",
    "clock_ownerships",
    "previous_values",
    "terminals",
    "delays",
)
#: storage sections whose content the embedded runtime cannot execute
UNSUPPORTED_SECTIONS = {
    "model_event_transactions": "when-equations / reinit",
    "delays": "delay()",
}
#: calls of one function inside each other beyond which a recursion is refused
MAX_RECURSION = 32
#: external C functions of the MSL table blocks written as expressions (tables.py)
TABLE_PREFIXES = ("ModelicaStandardTables_CombiTimeTable_", "ModelicaStandardTables_CombiTable1D_")
RELATION_OPS = {"greater": ">", "greater_equal": ">=", "less": "<", "less_equal": "<="}
MATH1 = {
    "abs": ca.fabs,
    "sqrt": ca.sqrt,
    "sin": ca.sin,
    "cos": ca.cos,
    "tan": ca.tan,
    "asin": ca.asin,
    "acos": ca.acos,
    "atan": ca.atan,
    "sinh": ca.sinh,
    "cosh": ca.cosh,
    "tanh": ca.tanh,
    "exp": ca.exp,
    "log": ca.log,
    "log10": lambda x: ca.log(x) / np.log(10.0),
    "sign": ca.sign,
    "floor": ca.floor,
    "ceil": ca.ceil,
    "integer": ca.floor,
}
NUM1 = {
    "abs": abs,
    "sqrt": np.sqrt,
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "asin": np.arcsin,
    "acos": np.arccos,
    "atan": np.arctan,
    "sinh": np.sinh,
    "cosh": np.cosh,
    "tanh": np.tanh,
    "exp": np.exp,
    "log": np.log,
    "log10": np.log10,
    "sign": np.sign,
    "floor": np.floor,
    "ceil": np.ceil,
    "integer": np.floor,
}


def rumoca_version() -> str:
    """Version of the installed rumoca package ("missing" when not installed)."""
    try:
        import rumoca
    except ImportError:
        return "missing"
    return str(rumoca.version())


# --------------------------------------------------------------------------- loading


@contextmanager
def _cache_env(cache: Path) -> Iterator[Path]:
    """rumoca writes a parse cache under $XDG_CACHE_HOME/rumoca: point it into our cache
    (yielded: the folder used). rumoca would also read the libraries on $MODELICAPATH by
    itself: the front end hands it the roots (``library.py``, possibly overlaid, see
    ``source_rewrites``), so the variable is cleared while rumoca runs."""
    old = os.environ.get("XDG_CACHE_HOME")
    old_path = os.environ.pop("MODELICAPATH", None)
    try:
        cache.mkdir(parents=True, exist_ok=True)
    except OSError as exc:  # an unwritable cache only costs speed (as for the FMU cache)
        print(
            f"railcosim: warning: cannot use {cache} for rumoca's parse cache ({exc}); "
            "using a temporary folder",
            file=sys.stderr,
        )
        cache = Path(tempfile.mkdtemp(prefix="railcosim-rumoca-"))
    os.environ["XDG_CACHE_HOME"] = str(cache)
    try:
        yield cache
    finally:
        if old is None:
            os.environ.pop("XDG_CACHE_HOME", None)
        else:
            os.environ["XDG_CACHE_HOME"] = old
        if old_path is not None:
            os.environ["MODELICAPATH"] = old_path


def _entry_file(
    sources: list[Path], model_name: str, lib_roots: list[Path] | None = None
) -> tuple[Path, list[Path]]:
    """The file declaring the top-level class of ``model_name``, and the roots.

    ``lib_roots``: roots of the libraries from the library path (see ``library.py``);
    the model may live in one of them (``Modelica.Mechanics.Rotational.Examples.First``).
    """
    files = wa.source_files(sources)
    top = model_name.split(".")[0]
    roots = sorted({p.resolve() for p in sources if p.is_dir()})
    libs = list(lib_roots or [])
    for root in libs:
        for cand in (root / top / "package.mo", root / f"{top}.mo"):
            if cand.is_file() and not any(
                (f.name == "package.mo" and f.parent.name == top) or f.stem == top for f in files
            ):
                return cand, roots + libs
    roots = roots + libs
    if not files:
        raise BuildError(f"no Modelica (.mo) files found in {', '.join(map(str, sources))}")
    for f in files:
        if (f.name == "package.mo" and f.parent.name == top) or f.stem == top:
            return f, roots
    decl = re.compile(
        rf"^\s*(?:encapsulated\s+|partial\s+)*(?:package|model|block|class|connector|record|"
        rf"function|type)\s+{re.escape(top)}\b",
        re.M,
    )
    for f in files:
        if decl.search(f.read_text(encoding="utf-8", errors="replace")):
            return f, roots
    raise BuildError(
        f"model '{model_name}' not found in the Modelica sources "
        f"({', '.join(map(str, sources))}): no file declares the class '{top}'"
    )


def _diag_error(exc: Exception, model_name: str, sources: list[Path]) -> BuildError:
    diags = list(getattr(exc, "diagnostics", []) or [])
    import rumoca

    first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
    m = re.search(r"unbalanced model: (\d+) equations, (\d+) unknowns", str(exc))
    if m:
        n_eq, n_unk = int(m.group(1)), int(m.group(2))
        kind = "over" if n_eq > n_unk else "under"
        return StructuralError(
            f"model '{model_name}' is {kind}determined: {n_eq} equations for {n_unk} unknowns "
            f"(rumoca: {first})"
        )
    m = re.search(r"unresolved (component reference|function call): '([\w.]+)'", str(exc))
    if m:  # an undeclared name: say where it is used (file:line), as the pymoca path does
        from .frontend import _undeclared

        kind = "function" if m.group(1) == "function call" else "variable"
        return _undeclared(model_name, m.group(2), list(wa.source_files(sources)), kind)
    placed = _placed_error(first, model_name)
    if placed is not None:
        return placed
    if "unsupported model algorithm" in first:  # rumoca names no place: the model's own
        from .locate import locate_model_algorithm

        hit = locate_model_algorithm(list(wa.source_files(sources)), model_name)
        if hit is not None:
            what = first.split("unsupported model algorithm in canonical DAE:", 1)[-1].strip()
            return UnsupportedModelicaError(
                f"{hit[0]}:{hit[1]}: an algorithm section that rumoca 0.10.2 cannot export "
                f"({what}; only scalar assignments and if-statements are written as "
                f"equations) is not supported by the embedded compiler (class "
                f"'{model_name}', model '{model_name}')")
    errors = [d for d in diags if d.level == "error"] or diags
    if errors:
        d = errors[0]
        where = f"{d.file}:{d.line}:{d.column}" if d.file else f"model '{model_name}'"
        if isinstance(exc, rumoca.ParseError) and d.file and d.line:
            text = ""
            with contextlib.suppress(OSError, IndexError):
                text = Path(d.file).read_text(encoding="utf-8").splitlines()[d.line - 1]
            return ModelicaSyntaxError(d.file, d.line, d.column or 1, d.message, text)
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        return BuildError(f"{where}: {d.message}{more} [model '{model_name}', rumoca]")
    return BuildError(f"model '{model_name}': rumoca failed: {first}")


_LOCATION = re.compile(r"\[([^\]\n]+?):(\d+):(\d+)\]")
_PHASE = re.compile(r"^(?:\w+ failed: )?(?:[\w.]+ failed in (\w+): )?")


def _placed_error(first: str, model_name: str) -> BuildError | None:
    """rumoca's ``... failed in Typecheck: <what> [file:line:col]`` (modifier and type errors)
    as ``file:line:col: <what> (class 'C', model 'M')``, the class being the one whose
    definition holds the line."""
    from .locate import class_at

    m = _LOCATION.search(first)
    if m is None or not Path(m.group(1)).is_file():
        return None
    file, line, col = m.group(1), int(m.group(2)), int(m.group(3))
    what = (first[: m.start()] + first[m.end() :]).strip()
    phase = _PHASE.match(what)
    stage = phase.group(1) if phase and phase.group(1) else "rumoca"
    what = what[phase.end() :] if phase else what
    what = re.sub(r"`([^`]*)`", r"'\1'", what)
    cls = class_at(Path(file), line)
    in_class = f"class '{cls}', " if cls else ""
    return BuildError(
        f"{file}:{line}:{col}: {what} ({in_class}model '{model_name}'; rumoca {stage.lower()})"
    )


def _raise_syntax_error(sources: list[Path]) -> None:
    """After a failed compile: report the first syntax error of the sources, with its place."""
    import rumoca

    for f in wa.source_files(sources):
        diags = [d for d in rumoca.validate(str(f)) if d.rule == "syntax-error"]
        if not diags:
            continue
        # our own parser words syntax errors best (file:line:column, expected token)
        wa.parse_modelica(f.read_text(encoding="utf-8"), str(f))
        msg = diags[0].message
        m = _LOCATION.search(msg)
        line, col = (int(m.group(2)), int(m.group(3))) if m else (diags[0].line or 1, 1)
        what = re.search(r"×\s*(.+)", msg)
        text = ""
        with contextlib.suppress(OSError, IndexError):
            text = f.read_text(encoding="utf-8").splitlines()[line - 1]
        raise ModelicaSyntaxError(str(f), line, col, what.group(1) if what else "syntax", text)


_SESSIONS: dict[tuple[str, ...], Any] | None = None


def reuse_sessions(enabled: bool = True) -> None:
    """Keep one rumoca session per set of roots for the life of the process.

    rumoca parses and resolves every file of a root on a session's first ``load``
    (about 13 s for the MSL); a kept session answers further models of the same
    libraries in 2-4 s. Only for batch runs over unchanging sources (the conformance
    bench): a kept session does not see files edited after its first load.
    """
    global _SESSIONS
    _SESSIONS = {} if enabled else None


def _session(rumoca: Any, roots: list[Path]) -> Any:
    key = tuple(str(r) for r in roots)
    if _SESSIONS is None:
        return rumoca.Session(roots=list(key))
    if key not in _SESSIONS:
        _SESSIONS[key] = rumoca.Session(roots=list(key))
    return _SESSIONS[key]


def export_dae(
    sources: list[Path], model_name: str, cache: Path, lib_roots: list[Path] | None = None
) -> dict:
    """rumoca's DAE JSON of ``model_name`` (validated; source map replaced by line tables).

    ``lib_roots``: extra roots holding libraries from the library path (MODELICAPATH).
    """
    try:
        import rumoca
    except ImportError as exc:  # pragma: no cover - rumoca is a dependency
        raise BuildError("the rumoca front end needs the 'rumoca' package") from exc
    entry, roots = _entry_file(sources, model_name, lib_roots)

    def restored(err: BuildError) -> BuildError:
        if overlay.back:
            own = source_rewrites.rewrite_error(str(err), overlay.back, model_name)
            if own is not None:
                return own
            err.args = (source_rewrites.restore_paths(str(err), overlay.back),)
        return err

    with _cache_env(cache) as used:
        # constructs rumoca cannot export written as Modelica it can (source_rewrites.py)
        overlay = source_rewrites.overlay_roots(entry, roots, used)
        entry, roots = overlay.entry, overlay.roots
        try:
            session = _session(rumoca, roots)
            model = session.load(str(entry), model=model_name)
            text = model.to_json("dae")
        except rumoca.RumocaError as exc:
            _raise_syntax_error(sources)
            raise restored(_diag_error(exc, model_name, sources)) from None
        except BaseException as exc:  # rumoca panics surface as PanicException (BaseException)
            if isinstance(exc, (KeyboardInterrupt, SystemExit)):
                raise
            if _SESSIONS is not None:  # a panicked session is not reused
                _SESSIONS.pop(tuple(str(r) for r in roots), None)
            raise restored(_diag_error(exc, model_name, sources)) from None
    dae = json.loads(text)
    smap = dae.pop("source_map", {}) or {}
    dae["_files"] = {
        int(fid): (source_rewrites.restore_paths(path, overlay.back), _line_starts(content))
        for fid, path, content in smap.get("files", [])
    }
    validate(dae, model_name)
    return dae


def _place(dae: dict, span: dict | None) -> str | None:
    """``file:line`` of a source span of the export, or None."""
    import bisect

    if not span or span.get("source") is None:
        return None
    info = dae.get("_files", {}).get(int(span["source"]))
    if info is None:
        return None
    path, starts = info
    return f"{path}:{bisect.bisect_right(starts, int(span.get('start', 0)))}"


def _line_starts(text: str) -> list[int]:
    data = text.encode("utf-8")
    return [0] + [m.end() for m in re.finditer(rb"\n", data)]


# --------------------------------------------------------------------------- validation


def validate(dae: dict, model_name: str) -> None:
    """Check the schema version, the sections and every node reference of the export."""
    where = f"model '{model_name}': rumoca DAE export"
    if dae.get("schema_version") != SCHEMA_VERSION:
        raise BuildError(
            f"{where} has schema_version {dae.get('schema_version')!r}; this railcosim "
            f"understands {SCHEMA_VERSION} (rumoca=={RUMOCA_VERSION}); install that version"
        )
    st = dae.get("storage")
    if not isinstance(st, dict):
        raise BuildError(f"{where} has no 'storage' object")
    missing = [k for k in STORAGE_KEYS if k not in st]
    if missing:
        raise BuildError(f"{where} lacks the sections {', '.join(missing)}")
    nodes = st["expressions"]["nodes"]
    n = len(nodes)
    n_ops = len(st["expressions"]["operands"])
    n_subs = len(st["expressions"]["subscripts"])

    def check(ref: Any, what: str) -> None:
        if ref is not None and not (isinstance(ref, int) and 0 <= ref < n):
            for i, node in enumerate(nodes):
                if isinstance(node, dict) and "runtime_quotient_owner" in node:
                    fn = node["runtime_quotient_owner"].get("builtin", "mod")
                    prov = st["expressions"].get("provenance", [])
                    span = prov[i].get("span") if i < len(prov) and prov[i] else None
                    place = _place(dae, span) or f"model '{model_name}'"
                    raise UnsupportedModelicaError(
                        f"{place}: {fn}() of arguments that are not literal constants is not "
                        "supported by the "
                        f"embedded compiler (model '{model_name}'; rumoca {RUMOCA_VERSION} exports "
                        "it with dangling references); write it with floor() instead"
                    )
            raise BuildError(f"{where}: dangling expression reference {ref!r} in {what}")

    used_ops = used_subs = 0
    for i, node in enumerate(nodes):
        if not isinstance(node, dict) or len(node) != 1:
            raise BuildError(f"{where}: malformed expression node {i}")
        (kind, body), = node.items()
        if isinstance(body, dict):
            for key in ("lhs", "rhs", "operand", "base"):
                if key in body:
                    check(body[key], f"node {i} ({kind}.{key})")
            used_ops += int(body.get("operand_count", 0) or 0)
            used_subs += int(body.get("subscript_count", 0) or 0)
    if used_ops != n_ops or used_subs != n_subs:
        raise BuildError(
            f"{where}: operand/subscript tables do not match the nodes "
            f"({used_ops}/{n_ops} operands, {used_subs}/{n_subs} subscripts)"
        )
    for k, ref in enumerate(st["expressions"]["operands"]):
        check(ref, f"operand {k}")
    for k, sub in enumerate(st["expressions"]["subscripts"]):
        kind = sub.get("kind")
        if isinstance(kind, dict):
            for v in kind.values():
                if isinstance(v, int):
                    check(v, f"subscript {k}")
    for v in st["variables"]:
        for key in ("binding", "start", "min", "max", "nominal"):
            check(v["attributes"].get(key), f"attribute {key} of {v['name']}")
    for section in ("continuous_equation_operations", "initialization_equation_operations"):
        for op in st[section]:
            if "residual" in op:
                check(op["residual"]["residual"], section)
            elif "structured" in op:
                for b in op["structured"]["bodies"]:
                    check(b, section)
    for r in st["relations"]:
        check(r.get("relation", {}).get("expression"), "relations")


# --------------------------------------------------------------------------- conversion


class _Undefined(Exception):
    """A function value read before it was assigned."""


@dataclass
class _Ctx:
    binders: dict[tuple[int, int], int] = field(default_factory=dict)
    #: relations are event switches here (a for-equation), not plain comparisons (a
    #: function body, a value evaluated at an event)
    events: bool = False
    function: int | None = None
    fparams: list[Any] = field(default_factory=list)
    fvalues: list[Any] = field(default_factory=list)


@dataclass(frozen=True)
class _Record:
    """The value of a record expression (a record constructor or a function's record
    output): its field values in declaration order. Only field access reads it; using a
    record value in arithmetic or as an equation's value is refused."""

    type_name: str
    fields: tuple[Any, ...]


@dataclass(frozen=True)
class _AnyRise:
    """``when {a, b, ...}``: fires where any element becomes true (not where ``a or b``
    does: with ``a`` true, a rise of ``b`` fires too). ``parts`` are conditions of
    switches."""

    parts: tuple[Any, ...]

    def level(self) -> Any:
        """``a or b or ...`` (the condition's value, e.g. for the event's text)."""
        out = ca.SX(self.parts[0])
        for p in self.parts[1:]:
            out = ca.logic_or(out, ca.SX(p))
        return out


def _obj(v: Any) -> np.ndarray:
    a = np.empty((), dtype=object)
    a[()] = v
    return a


def _array_of(vals: list[Any]) -> np.ndarray:
    """The object array of an array constructor's elements (scalars or equal-shape arrays,
    which become its trailing dimensions)."""
    if any(isinstance(v, np.ndarray) for v in vals):
        return np.stack([np.asarray(v, dtype=object) for v in vals])
    arr = np.empty(len(vals), dtype=object)
    for k, v in enumerate(vals):
        arr[k] = v
    return arr


#: an equation of a clock partition: its residual rows, the new-value symbols it reads by
#: (variable, element), its place and its text
_PartitionEq = tuple[list[Any], dict[tuple[int, int], Any], str, str]


def _solve_for(r: Any, x: Any) -> Any:
    """The solution of ``0 = r`` for the symbol ``x`` if ``r`` is linear in it with a
    nonzero slope, else None."""
    slope = ca.jacobian(r, x)
    if ca.depends_on(slope, x) or (slope.is_constant() and float(slope) == 0.0):
        return None
    return ca.substitute(x - r / slope, x, ca.SX(0))


def _is_num(v: Any) -> bool:
    return isinstance(v, (bool, int, float, np.integer, np.floating, np.bool_))


def _is_const(v: Any) -> bool:
    if _is_num(v):
        return True
    if isinstance(v, np.ndarray):
        return all(_is_const(x) for x in v.flat)
    return False


def _to_float(v: Any) -> float:
    if isinstance(v, ca.SX):
        if not v.is_constant():
            raise TypeError
        return float(ca.evalf(v))
    return float(v)


class Converter:
    """rumoca DAE JSON -> :class:`FlatModel`."""

    def __init__(self, dae: dict, model_name: str) -> None:
        self.dae = dae
        self.name = model_name
        self.st = st = dae["storage"]
        self.nodes = st["expressions"]["nodes"]
        self.prov = st["expressions"].get("provenance", [])
        ops = st["expressions"]["operands"]
        subs = st["expressions"]["subscripts"]
        self.node_ops: list[list[int]] = []
        self.node_subs: list[list[dict]] = []
        io = isub = 0
        for node in self.nodes:
            (_, body), = node.items()
            k = int(body.get("operand_count", 0) or 0) if isinstance(body, dict) else 0
            m = int(body.get("subscript_count", 0) or 0) if isinstance(body, dict) else 0
            self.node_ops.append(ops[io : io + k])
            self.node_subs.append(subs[isub : isub + m])
            io += k
            isub += m
        self.vtypes = st["value_types"]
        self.variables = st["variables"]
        self.var_index = {v["name"]: k for k, v in enumerate(self.variables)}
        #: function -> how many of its calls are being evaluated (recursion)
        self.call_depth: dict[int, int] = {}
        #: parameters consumed at build time (subscripts, table settings): FMU constants
        self._folded: set[str] = set()
        self.functions = st["functions"]
        self.domains = st["domains"]
        self.memo: dict[int | tuple[str, int], Any] = {}
        self.relation_of_node = {
            r["relation"]["expression"]: k
            for k, r in enumerate(st["relations"])
            if "relation" in r
        }
        # relations on time that rumoca lists as time events only (`if time >= 0.5 then
        # ...` in an equation): the comparison node with the event's source span. They are
        # event switches too, so that the value before the instant is the left limit
        # (sample() at a coincident clock tick) and the integrator stops at the instant.
        # Only instants (`time >= 0.5`: the comparison is with a constant). A deadline
        # (`time < T_start + T_rising` with a discrete T_start, the MSL Trapezoid) stays a
        # comparison evaluated directly: as a switch it would be frozen at its start-point
        # value while the initialization determines T_start (MSL OpAmps examples failed
        # to initialize).
        spans = {json.dumps(ev.get("provenance", {}).get("span"), sort_keys=True)
                 for ev in st.get("time_events", []) if isinstance(ev, dict) and "instant" in ev}
        self.time_event_nodes = {
            i for i, node in enumerate(self.nodes)
            if "binary" in node and node["binary"].get("operator") in RELATION_OPS
            and i < len(self.prov) and isinstance(self.prov[i], dict)
            and json.dumps(self.prov[i].get("span"), sort_keys=True) in spans
        }
        self.relations: list[Relation] = []
        self.indicator_rows: list[Any] = []
        self.indicators: list[Scalar] = []
        self.switches: list[Scalar] = []
        self.switch_of_relation: dict[int, Any] = {}
        self.switch_of_text: dict[tuple[str, str], Any] = {}
        self.clock_switch: dict[int | str, Any] = {}
        self.extra_states: list[tuple[Scalar, Any]] = []
        self.extra_reinits: list[tuple[str, Any, Any]] = []
        self.clock_init_rows: list[tuple[Any, str]] = []  # initial equations of clocks
        self.varying: set[str] = set()
        self.in_equations = False
        self.in_reinit = False
        self.in_partition = False  # evaluating an equation of a clock partition
        self.cond_mode = False
        self.new_values: dict[int, Any] | None = None
        self.lookups = Lookups(model_name)
        self.lookup_fn: dict[int, bool] = {}
        # assert statements of the functions called: (condition, text, message, level)
        self.fn_asserts: list[tuple[Any, str, str, int]] = []
        # the part being evaluated when its function asserts cannot be checked as
        # continuous conditions (reinit and when values, initial equations), else None
        self.fn_assert_barrier: str | None = None
        # clock partitions: one new(v) symbol (array) per clocked variable, shared by all
        # their equations; clock-transfer node -> (placeholder(s), source, clock, name)
        self.tick_values: dict[int, Any] = {}
        self.transfers: dict[int, tuple[Any, int, int, str]] = {}

    # ------------------------------------------------------------------ places
    def line(self, span: dict | None) -> str:
        if not span:
            return self.name
        fid = span.get("source")
        info = self.dae["_files"].get(int(fid)) if fid is not None else None
        if info is None:
            return self.name
        path, starts = info
        import bisect

        line = bisect.bisect_right(starts, int(span.get("start", 0)))
        return f"{path}:{line}"

    def where_node(self, i: int) -> str:
        p = self.prov[i] if 0 <= i < len(self.prov) else None
        return self.line(p.get("span") if isinstance(p, dict) else None)

    def where_var(self, v: dict) -> str:
        decl = v.get("declaration") or {}
        return self.line(decl.get("span"))

    def refuse(self, what: str, where: str) -> UnsupportedModelicaError:
        return UnsupportedModelicaError(
            f"{where}: {what} is not supported by the embedded compiler (model '{self.name}')"
        )

    # ------------------------------------------------------------------ variables
    def dims(self, vt: int) -> list[int]:
        return [int(d) for d in self.vtypes[vt].get("dimensions", [])]

    def scalar_type(self, vt: int) -> str:
        return self.vtypes[vt].get("scalar", "real")

    def make_symbols(self) -> None:
        self.sym: list[Any] = []
        self.der: list[Any] = []
        # discrete variables defined by an equation outside when (b = x > 0.5): algebraic
        self.always: dict[int, int] = {}  # variable -> value node
        for owner in self.st["discrete_value_owners"]:
            br = owner.get("branches", [])
            if (len(owner.get("targets", [])) == 1 and len(br) == 1
                    and br[0].get("activation") == "always" and len(br[0].get("values", [])) == 1
                    and owner.get("structure") is None):
                self.always[owner["targets"][0]] = br[0]["values"][0]["value"]
        # Integer/Boolean arrays defined elementwise by a for-equation outside when
        # (`for i in 1:n loop moving[i] = ...; end for`): algebraic, element by element
        self.always_array: dict[int, tuple[int, int]] = {}  # variable -> (value, domain)
        for owner in self.st["discrete_value_owners"]:
            br = owner.get("branches", [])
            struct = owner.get("structure")
            if (len(owner.get("targets", [])) == 1 and len(br) == 1 and struct is not None
                    and br[0].get("activation") == "always" and len(br[0].get("values", [])) == 1
                    and struct.get("scalar_view") == "RowMajorProjection"
                    and isinstance(struct.get("domain"), int)):
                self.always_array[owner["targets"][0]] = (br[0]["values"][0]["value"],
                                                          struct["domain"])
        # A Boolean/Integer defined through the pre() of such variables (the MSL
        # Hysteresis: on = not pre(on) and u > 0.8 or pre(on) and u >= 0.2) is not an
        # algebraic equation (read as one it has two solutions in the band): it is a
        # held state, set to its value at every event until event iteration settles.
        clocked = {own.get("variable") for own in self.st.get("clock_ownerships", [])}
        self.pre_defined: dict[int, int] = {
            vi: node for vi, node in self.always.items()
            if vi not in clocked and self._reads_pre_of(node, self.always)
        }
        for vi in self.pre_defined:
            del self.always[vi]
        # A clocked Boolean/Integer variable (y = sample(u, c), y = previous(y) + 1) is
        # listed like one defined always (sample(u) lowered to pre(u)); it is an equation
        # of its clock partition instead: solved at the ticks, held between them.
        self.clocked_values: dict[int, int] = {}  # variable -> value node
        #: (clocked variable, element) -> its value after an event
        self.after_event: dict[tuple[int, int], Any] = {}
        for own in self.st.get("clock_ownerships", []):
            var = own.get("variable")
            if var in self.always:
                self.clocked_values[var] = self.always.pop(var)
        #: clocked variable -> its clock (index into 'clocks')
        self.clock_of: dict[int, int] = {
            own["variable"]: own["clock"] for own in self.st.get("clock_ownerships", [])
        }
        self.sw_pre: dict[str, Any] = {}  # switch name -> its value before the event
        for v in self.variables:
            dims = self.dims(v["value_type"])
            stype = self.scalar_type(v["value_type"])
            if stype == "string" and v["role"] in ("parameter", "constant"):
                self.sym.append(None)  # String parameters: no FMU variable; using one is refused
                self.der.append(None)
                continue
            if stype in ("string", "record"):
                raise self.refuse(f"a {stype} variable ('{v['name']}')", self.where_var(v))
            if dims:
                arr = np.empty(dims, dtype=object)
                for idx in itertools.product(*[range(d) for d in dims]):
                    sub = ",".join(str(i + 1) for i in idx)
                    arr[idx] = ca.SX.sym(f"{v['name']}[{sub}]")
                self.sym.append(arr)
            else:
                self.sym.append(ca.SX.sym(v["name"]))
            if v["role"] == "state":
                if dims:
                    d = np.empty(dims, dtype=object)
                    for idx in itertools.product(*[range(n) for n in dims]):
                        sub = ",".join(str(i + 1) for i in idx)
                        d[idx] = ca.SX.sym(f"der({v['name']}[{sub}])")
                    self.der.append(d)
                else:
                    self.der.append(ca.SX.sym(f"der({v['name']})"))
            else:
                self.der.append(None)
            if v["role"] not in ("parameter", "constant"):
                for s in self._elements(self.sym[-1]):
                    self.varying.add(s.name())
        self.time = ca.SX.sym("time")
        self.varying.add("time")

    def _elements(self, v: Any) -> list[Any]:
        out = list(v.flat) if isinstance(v, np.ndarray) else [v]
        for e in out:
            if isinstance(e, _Record):
                raise self.refuse(f"a record value of '{e.type_name}' used as a whole (an "
                                  "equation, a binding or an array element; only its fields "
                                  "can be used)", self.name)
        return out

    # ------------------------------------------------------------------ expressions
    def ev(self, i: int, ctx: _Ctx | None = None) -> Any:
        """Value of node ``i``: a number, an SX scalar or an object array of those."""
        if ctx is None:
            if i in self.memo:
                return self.memo[i]
            val = self._ev(i, None)
            self.memo[i] = val
            return val
        return self._ev(i, ctx)

    def _ev(self, i: int, ctx: _Ctx | None) -> Any:
        (kind, body), = self.nodes[i].items()
        if kind == "literal":
            (lk, lv), = body.items()
            if lk in ("real", "integer"):
                return lv
            if lk == "boolean":
                return bool(lv)
            if lk == "string":
                return str(lv)
            if lk == "enumeration":
                return lv if isinstance(lv, int) else self._refuse_node("enumeration literal", i)
            return self._refuse_node(f"literal of kind {lk}", i)
        if kind == "coordinate":
            return self._coordinate(body, i, ctx)
        if kind == "unary":
            x = self.ev(body["operand"], ctx)
            op = body["operator"]
            if op == "negate":
                return -x
            if op == "plus":
                return x
            if op == "not":
                return self._not(x)
            return self._refuse_node(f"unary operator '{op}'", i)
        if kind == "binary":
            if (ctx is None or ctx.events) and self.in_equations and (
                    i in self.relation_of_node or i in self.time_event_nodes):
                return self._relation(i, body, ctx)
            return self._binary(body["operator"], self.ev(body["lhs"], ctx),
                                self.ev(body["rhs"], ctx), i)
        if kind == "conditional":
            ops = self.node_ops[i]
            return self._conditional(ops, ctx)
        if kind == "array":
            return _array_of([self.ev(o, ctx) for o in self.node_ops[i]])
        if kind == "index":
            return self._index(i, body, ctx)
        if kind == "builtin":
            return self._builtin(body["builtin"], [self.ev(o, ctx) for o in self.node_ops[i]], i)
        if kind == "call":
            return self._call(i, body, ctx)
        if kind == "comprehension":
            return self._comprehension(i, body, ctx)
        if kind == "range":
            return self._range(i, body, ctx)
        if kind == "clock_transfer":
            return self._clock_transfer(i, body)
        if kind == "array_update":
            return self._array_update(i, body, ctx)
        if kind == "record":
            vt = self.vtypes[body["value_type"]]
            names = [f["name"] for f in vt.get("record_fields", [])]
            vals = tuple(self.ev(o, ctx) for o in self.node_ops[i])
            if len(vals) != len(names) or vt.get("dimensions"):
                return self._refuse_node(f"a record constructor of '{vt.get('record_name')}' "
                                         f"with {len(vals)} of {len(names)} fields", i)
            return _Record(str(vt.get("record_name")), vals)
        if kind == "field":
            base = self.ev(body["base"], ctx)
            if not isinstance(base, _Record) or not 0 <= body["field"] < len(base.fields):
                return self._refuse_node("a field access of a value that is not a record", i)
            return base.fields[body["field"]]
        if kind == "function_value":
            if ctx is None or ctx.function != body["function"]:
                return self._refuse_node("a function value outside its function", i)
            val = ctx.fvalues[body["value"]]
            if val is None:
                raise _Undefined(i)
            return val
        return self._refuse_node(f"expression '{kind}'", i)

    def _refuse_node(self, what: str, i: int) -> Any:
        raise self.refuse(what, self.where_node(i))

    def _coordinate(self, body: dict, i: int, ctx: _Ctx | None) -> Any:
        (ck, cv), = body.items() if isinstance(body, dict) else (("time", None),)
        if ck in ("parameter", "constant", "input", "state", "algebraic", "output"):
            if self.sym[cv] is None:
                name = self.variables[cv]["name"]
                return self._refuse_node(f"the String parameter '{name}' in an expression", i)
            return self.sym[cv]
        if ck in ("pre_state", "pre_algebraic") and self.in_reinit:
            return self.sym[cv]  # at the event, before the reinit: the current value
        if self.cond_mode and ck in ("discrete_value", "pre_discrete_value") and cv in self.always:
            expanding = self.__dict__.setdefault("_expanding", set())
            if cv in expanding:  # e.g. StateGraph: active = f(pre(active), ...)
                name = self.variables[cv]["name"]
                return self._refuse_node(
                    f"a when-condition on '{name}', which is defined through its own pre() "
                    "(a Boolean/Integer state machine)",
                    i,
                )
            expanding.add(cv)
            try:
                value = self.ev(self.always[cv])
            finally:
                expanding.discard(cv)
            sw_names = {x.name for x in self.switches}
            other = [x.name() for x in ca.symvar(ca.SX(value))
                     if x.name() in self.varying and x.name() not in sw_names]
            if other:
                name = self.variables[cv]["name"]
                return self._refuse_node(
                    f"edge/change/pre of '{name}' in a when-condition ('{name}' depends on "
                    f"{', '.join(sorted(other))} other than through relations)", i)
            return self._pre_of(value) if ck == "pre_discrete_value" else value
        if ck == "condition" and isinstance(cv, int) and (
                self.st["conditions"][cv]["node"] == "initial"):
            return self._initial_value()
        if ck == "terminal":
            return self._terminal_value()
        if ck == "condition" and isinstance(cv, int) and self.in_equations:
            node = self.st["conditions"][cv]["node"]
            if isinstance(node, dict) and next(iter(node)) in ("clock", "relation"):
                # b = sample(t0, T) or b = x > 0 as a value: the event switch (true at the
                # tick's event only: the tick counter moves on at that event)
                return self._event_cond(cv)
        if ck == "clock_interval" and isinstance(cv, int) and 0 <= cv < len(self.st["clocks"]):
            per = self._clock_lattice(cv)
            if per is not None:
                return per[0]  # interval(): the period of a periodic clock [s]
        if ck == "previous" and self.new_values is not None and self.in_partition:
            # previous(v) at a clock tick: v's held value from the tick before
            return self.sym[self.st["previous_values"][cv]["variable"]]
        if ck in ("discrete_real", "discrete_value") and self.new_values is not None:
            # the value after the update (solved for in a when-equation)
            return self._new_value_sym(cv)
        if ck in ("discrete_real", "discrete_value", "pre_discrete_real", "pre_discrete_value"):
            # discrete variables are held states (der = 0) updated at events; between
            # events and before the update at an event, pre(v) = v
            return self.sym[cv]
        if ck == "derivative":
            d = self.der[cv]
            if d is None:
                name = self.variables[cv]["name"]
                return self._refuse_node(f"der() of the non-state '{name}'", i)
            return d
        if ck == "time":
            return self.time
        if ck == "binder":
            key = (cv["domain"], cv["ordinal"])
            if ctx is None or key not in ctx.binders:
                return self._refuse_node("a for-iterator outside its loop", i)
            return ctx.binders[key]
        if ck == "function_parameter":
            if ctx is None or ctx.function != cv["function"]:
                return self._refuse_node("a function input outside its function", i)
            return ctx.fparams[cv["ordinal"]]
        names = {
            "pre_state": "pre()",
            "pre_algebraic": "pre()",
            "pre_discrete_real": "pre()",
            "pre_discrete_value": "pre()",
            "discrete_real": "discrete Real variables (when-equations)",
            "discrete_value": "discrete Integer/Boolean variables",
            "condition": "event conditions (when, edge, change)",
            "delay": "delay()",
            "previous": "previous()",
            "clock_interval": "interval()",
            "terminal": "terminal()",
        }
        return self._refuse_node(names.get(ck, f"variable reference of kind '{ck}'"), i)

    # arithmetic -----------------------------------------------------------------
    def _binary(self, op: str, a: Any, b: Any, i: int) -> Any:
        if isinstance(a, _Record) or isinstance(b, _Record):
            rec = a if isinstance(a, _Record) else b
            return self._refuse_node(f"a record value of '{rec.type_name}' in an expression "
                                     "(only its fields can be used)", i)
        if isinstance(a, str) or isinstance(b, str):
            if op == "add" and isinstance(a, str) and isinstance(b, str):
                return a + b
            return self._refuse_node("String operations", i)
        arr = isinstance(a, np.ndarray) or isinstance(b, np.ndarray)
        if arr:
            A = a if isinstance(a, np.ndarray) else _obj(a)
            B = b if isinstance(b, np.ndarray) else _obj(b)
        else:
            A, B = a, b
        if op in ("add", "elementwise_add"):
            return A + B
        if op in ("subtract", "elementwise_subtract"):
            return A - B
        if op == "multiply":
            if arr and A.ndim >= 1 and B.ndim >= 1:
                if A.ndim == 1 and B.ndim == 1:
                    return self._sum(A * B)
                return np.dot(A, B)
            return A * B
        if op == "elementwise_multiply":
            return A * B
        if op in ("divide", "elementwise_divide"):
            if not arr and _is_num(A) and _is_num(B):
                return A / B
            return A / B
        if op in ("power", "elementwise_power"):
            if arr:
                return np.vectorize(self._pow, otypes=[object])(A, B)
            return self._pow(A, B)
        if op in RELATION_OPS or op in ("equal", "not_equal"):
            if arr:
                return np.vectorize(lambda x, y: self._compare(op, x, y), otypes=[object])(A, B)
            return self._compare(op, A, B)
        if op in ("and", "or"):
            f = self._and if op == "and" else self._or
            if arr:
                return np.vectorize(f, otypes=[object])(A, B)
            return f(A, B)
        return self._refuse_node(f"binary operator '{op}'", i)

    @staticmethod
    def _pow(a: Any, b: Any) -> Any:
        if _is_num(a) and _is_num(b):
            return float(a) ** b if not (isinstance(b, int) and isinstance(a, int)) else a**b
        if _is_num(b) and float(b) == int(b) and abs(b) <= 16:
            return ca.constpow(ca.SX(a), int(b)) if b >= 0 else 1 / ca.constpow(ca.SX(a), -int(b))
        return ca.power(ca.SX(a), ca.SX(b))

    @staticmethod
    def _compare(op: str, a: Any, b: Any) -> Any:
        if _is_num(a) and _is_num(b):
            return {
                "greater": a > b,
                "greater_equal": a >= b,
                "less": a < b,
                "less_equal": a <= b,
                "equal": a == b,
                "not_equal": a != b,
            }[op]
        A, B = ca.SX(a), ca.SX(b)
        return {
            "greater": A > B,
            "greater_equal": A >= B,
            "less": A < B,
            "less_equal": A <= B,
            "equal": A == B,
            "not_equal": A != B,
        }[op]

    @staticmethod
    def _and(a: Any, b: Any) -> Any:
        if _is_num(a) and _is_num(b):
            return bool(a) and bool(b)
        if _is_num(a):
            return ca.SX(b) if a else False
        if _is_num(b):
            return ca.SX(a) if b else False
        return ca.logic_and(a, b)

    @staticmethod
    def _or(a: Any, b: Any) -> Any:
        if _is_num(a) and _is_num(b):
            return bool(a) or bool(b)
        if _is_num(a):
            return True if a else ca.SX(b)
        if _is_num(b):
            return True if b else ca.SX(a)
        return ca.logic_or(a, b)

    @staticmethod
    def _not(a: Any) -> Any:
        if isinstance(a, np.ndarray):
            return np.vectorize(Converter._not, otypes=[object])(a)
        if _is_num(a):
            return not bool(a)
        return ca.logic_not(a)

    @staticmethod
    def _sum(a: np.ndarray) -> Any:
        total: Any = 0
        for x in a.flat:
            total = total + x
        return total

    def _conditional(self, ops: list[int], ctx: _Ctx | None) -> Any:
        pairs = [(ops[k], ops[k + 1]) for k in range(0, len(ops) - 1, 2)]
        fa = self.fn_asserts
        first = len(fa)
        # conditions known at build time (a for-iterator, a parameter folded by rumoca):
        # only the branch taken is evaluated, as Modelica does (`if i == 1 then 0 else
        # y[i - 1]` must not read y[0] at i = 1)
        for cond_id, val_id in pairs:
            c = self.ev(cond_id, ctx)
            if not _is_num(c):
                break
            if c:
                return self.ev(val_id, ctx)
        else:
            return self.ev(ops[-1], ctx)
        del fa[first:]  # the scan's asserts: evaluated again below
        result = self.ev(ops[-1], ctx)
        # asserts of functions called in a branch hold only where that branch is taken:
        # (branch, first, end) ranges of fn_asserts; branch None = the else part
        recorded: list[tuple[int | None, int, int]] = [(None, first, len(fa))]
        conds: dict[int, Any] = {}
        for k in reversed(range(len(pairs))):
            cond_id, val_id = pairs[k]
            cstart = len(fa)
            c = self.ev(cond_id, ctx)
            if _is_num(c) and c:  # the later branches and the else part are never evaluated
                kept = fa[cstart:]
                del fa[first:]
                fa.extend(kept)
                recorded, conds = [(-1 - k, first, len(fa))], {}
                start = len(fa)
                result = self.ev(val_id, ctx)
                recorded.append((None, start, len(fa)))
                continue
            # asserts in the condition itself: reached when no earlier condition holds
            recorded.append((-1 - k, cstart, len(fa)))
            if _is_num(c):
                continue
            start = len(fa)
            v = self.ev(val_id, ctx)
            recorded.append((k, start, len(fa)))
            conds[k] = c
            result = self._if_else(c, v, result)
        for branch, start, end in recorded:
            if start == end:
                continue
            if branch is None:
                earlier, own = list(conds.values()), None
            elif branch < 0:
                earlier, own = [c for j, c in conds.items() if j < -1 - branch], None
            else:
                earlier, own = [c for j, c in conds.items() if j < branch], conds[branch]
            taken: Any = True if own is None else own
            for c in earlier:
                taken = self._and(taken, self._not(c))
            if _is_num(taken) and taken:
                continue
            for m in range(start, end):
                ok, text, msg, level = fa[m]
                fa[m] = (self._or(self._not(taken), ok), text, msg, level)
        return result

    def _if_else(self, c: Any, a: Any, b: Any) -> Any:
        if isinstance(a, _Record) or isinstance(b, _Record):
            if not (isinstance(a, _Record) and isinstance(b, _Record)
                    and a.type_name == b.type_name and len(a.fields) == len(b.fields)):
                raise self.refuse("an if-expression choosing between a record and another "
                                  "value", self.name)
            return _Record(a.type_name, tuple(self._if_else(c, fa, fb)
                                              for fa, fb in zip(a.fields, b.fields, strict=True)))
        if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
            A = a if isinstance(a, np.ndarray) else _obj(a)
            B = b if isinstance(b, np.ndarray) else _obj(b)
            return np.vectorize(lambda x, y: self._if_else(c, x, y), otypes=[object])(A, B)
        if isinstance(a, str) or isinstance(b, str):
            return a
        return ca.if_else(c, a, b)

    def _relation(self, i: int, body: dict, ctx: _Ctx | None = None) -> Any:
        lhs, rhs = self.ev(body["lhs"], ctx), self.ev(body["rhs"], ctx)
        if ctx is not None and ctx.binders:  # one relation node, a switch per element
            i = -1 - i
        op = body["operator"]
        if isinstance(lhs, np.ndarray) or isinstance(rhs, np.ndarray) or op not in RELATION_OPS:
            return self._binary(op, lhs, rhs, i)
        diff = ca.SX(lhs) - ca.SX(rhs)
        if not any(s.name() in self.varying for s in ca.symvar(diff)):
            return self._compare(op, lhs, rhs)
        if i >= 0 and i in self.switch_of_relation:
            return self.switch_of_relation[i]
        key = (op, str(diff))
        if key in self.switch_of_text:  # the same relation elsewhere: one switch
            if i >= 0:
                self.switch_of_relation[i] = self.switch_of_text[key]
            return self.switch_of_text[key]
        text = f"{self._text(body['lhs'])} {RELATION_OPS[op]} {self._text(body['rhs'])}"
        sw_sym = self._new_switch(text, diff, op)
        if i >= 0:
            self.switch_of_relation[i] = sw_sym
        self.switch_of_text[key] = sw_sym
        return sw_sym

    def _new_switch(self, text: str, diff: Any, op: str, initial_edge: bool = False,
                    phase: int = 0) -> Any:
        """An event switch for ``diff <op> 0`` with its indicator variable and equation."""
        k = len(self.relations) + 1
        ind, sw = f"_zc{k}", f"_sw{k}"
        ind_sym, sw_sym = ca.SX.sym(ind), ca.SX.sym(sw)
        self.indicators.append(
            Scalar(ind, "alg", sym=ind_sym, description=f"event indicator of {text}",
                   protected=True)
        )
        self.switches.append(
            Scalar(sw, "switch", sym=sw_sym, description=f"event switch of {text}",
                   protected=True)
        )
        self.indicator_rows.append(ind_sym - diff)
        self.relations.append(
            Relation(text, RELATIONS[RELATION_OPS[op]], ind, sw, initial_edge=initial_edge,
                     phase=phase)
        )
        return sw_sym

    def _initial_value(self) -> Any:
        """``initial()`` read as a value (``if initial() then ...``, ``b = ... or
        initial()``): true while the model initializes, false after. An event switch whose
        indicator the runtime sets (see ``Relation.phase``); the end of the
        initialization is an event at the start time, where Booleans that read it are
        updated."""
        if "initial_value" not in self.clock_switch:
            self.clock_switch["initial_value"] = self._new_switch(
                "initial()", ca.SX(1.0), "greater", phase=1)
        return self.clock_switch["initial_value"]

    def _terminal_value(self) -> Any:
        """``terminal()``: false until the run ends. fmi2Terminate flips it in a last
        event, where ``when terminal() then ...`` fires (the values read after
        fmi2Terminate are those after the clause)."""
        if "terminal" not in self.clock_switch:
            self.clock_switch["terminal"] = self._new_switch(
                "terminal()", ca.SX(-1.0), "greater", phase=2)
        return self.clock_switch["terminal"]

    def _clock_rational(self, c: int) -> tuple[int, int, int, int] | None:
        """(period num, den, phase num, den) of clock ``c`` if it is periodic, anchored at
        time 0 or at the start of the simulation (rumoca resolves subSample, superSample
        and shiftSample of such clocks to these), else None."""
        kind = self.st["clocks"][c].get("kind", {})
        per = kind.get("periodic") if isinstance(kind, dict) else None
        if not per or per.get("anchor") not in ("absolute", "simulation_start") \
                or "lattice" not in per:
            return None
        lat = per["lattice"]
        return (int(lat["period"]["num"]), int(lat["period"]["den"]),
                int(lat["phase"]["num"]), int(lat["phase"]["den"]))

    def _clock_lattice(self, c: int) -> tuple[float, float] | None:
        """(period, phase) [s] of clock ``c`` (see _clock_rational)."""
        r = self._clock_rational(c)
        return None if r is None else (r[0] / r[1], r[2] / r[3])

    def _clock_switch(self, c: int) -> Any:
        """sample(start, interval) and periodic clocks: a held tick counter ``k`` (start
        value 0), the event switch of ``time >= start + k*interval`` and the update
        ``k := k + 1`` at each tick (tick times without accumulated rounding)."""
        if c in self.clock_switch:
            return self.clock_switch[c]
        clock = self.st["clocks"][c]
        kind = clock.get("kind", {})
        where = self.line((clock.get("provenance") or {}).get("span"))
        if isinstance(kind, dict) and isinstance(kind.get("triggered"), int):
            # an event clock Clock(b): ticks where the Boolean b (defined by relations)
            # becomes true; its partition's updates fire on that edge
            sw = self._event_cond(kind["triggered"])
            if isinstance(sw, _AnyRise):
                raise self.refuse("an event clock on a condition vector", where)
            if _is_num(sw):
                raise self.refuse("an event clock with a constant condition", where)
            self.clock_switch[c] = sw
            return sw
        rational = self._clock_rational(c)
        if rational is None:
            raise self.refuse(f"clock {json.dumps(kind)[:60]} (only periodic clocks)", where)
        pn, pd, fn, fd = rational
        period, phase = pn / pd, fn / fd
        name = f"_sample{c + 1}_count"
        count = ca.SX.sym(name)
        sc = Scalar(name, "state", sym=count, start=0.0, fixed=True, protected=True,
                    description=f"ticks of sample({phase:g}, {period:g}) so far")
        d = ca.SX.sym(f"der({name})")
        self.extra_states.append((sc, d))
        # t_k = (phase + k*period) as one rounded division of exact integers, so that the
        # ticks of clocks with equal rational tick times are equal to the bit (subSample:
        # 3*(1/10) != 1*(3/10) in floating point)
        tick_time = (fn * pd + count * (pn * fd)) / (fd * pd)
        if kind["periodic"].get("anchor") == "simulation_start":
            # sample(t0 + phase, period) with t0 the start time (MSL Blocks.Math.Mean): a
            # held origin determined at initialization by origin = time
            oname = f"_sample{c + 1}_origin"
            origin = ca.SX.sym(oname)
            osc = Scalar(oname, "state", sym=origin, start=0.0, fixed=False, protected=True,
                         description="start time of the simulation (origin of the ticks)")
            self.extra_states.append((osc, ca.SX.sym(f"der({oname})")))
            self.clock_init_rows.append((origin - self.time,
                                         f"{oname} = time (start of the simulation)"))
            tick_time = origin + tick_time
        sw = self._new_switch(f"sample({phase:g}, {period:g})", self.time - tick_time,
                              "greater_equal", initial_edge=True)
        self.extra_reinits.append((name, sw, count + 1))
        self.clock_switch[c] = sw
        return sw

    def _text(self, i: int, depth: int = 0) -> str:
        """Short Modelica-like text of node ``i`` (for messages)."""
        (kind, body), = self.nodes[i].items()
        if depth > 6:
            return "..."
        if kind == "literal":
            return str(next(iter(body.values())))
        if kind == "coordinate":
            (ck, cv), = body.items() if isinstance(body, dict) else (("time", None),)
            if ck == "time":
                return "time"
            if ck == "derivative":
                return f"der({self.variables[cv]['name']})"
            if isinstance(cv, int) and 0 <= cv < len(self.variables):
                return self.variables[cv]["name"]
            if ck == "binder":
                return self.domains[cv["domain"]]["domain"]["binders"][cv["ordinal"]][
                    "display_name"
                ]
            return ck
        if kind == "binary":
            sym = {
                "add": "+", "subtract": "-", "multiply": "*", "divide": "/", "power": "^",
                **RELATION_OPS, "equal": "==", "not_equal": "<>", "and": "and", "or": "or",
            }.get(body["operator"], body["operator"])
            lhs, rhs = self._text(body["lhs"], depth + 1), self._text(body["rhs"], depth + 1)
            return f"({lhs} {sym} {rhs})"
        if kind == "unary":
            return f"-{self._text(body['operand'], depth + 1)}" if body["operator"] == "negate" \
                else f"{body['operator']} {self._text(body['operand'], depth + 1)}"
        if kind == "index":
            subs = []
            for s in self.node_subs[i]:
                k = s.get("kind")
                subs.append(self._text(k["index"], depth + 1) if isinstance(k, dict) and
                            "index" in k else ":")
            return f"{self._text(body['base'], depth + 1)}[{','.join(subs)}]"
        if kind == "builtin":
            args = ", ".join(self._text(o, depth + 1) for o in self.node_ops[i])
            return f"{body['builtin']}({args})"
        if kind == "call":
            fn = self.functions[body["function"]]["name"]
            args = ", ".join(self._text(o, depth + 1) for o in self.node_ops[i])
            return f"{fn}({args})"
        return kind

    def fold(self, v: Any) -> Any:
        """Substitute Integer/evaluable parameters by their values (build-time constants)."""
        if not isinstance(v, ca.SX) or v.is_constant():
            return v
        if not hasattr(self, "_structural"):
            self._structural: dict[str, tuple[Any, Any]] = {}
            for vi, var in enumerate(self.variables):
                a = var["attributes"]
                if var["role"] not in ("parameter", "constant") or a.get("binding") is None:
                    continue
                stype = self.scalar_type(var["value_type"])
                if not (a.get("evaluable") or stype in ("integer", "boolean", "enumeration")
                        or var["role"] == "constant"):
                    continue
                if self.sym[vi] is None:
                    continue  # String parameters have no symbol
                for k, e in enumerate(self._elements(self.sym[vi])):
                    self._structural[e.name()] = (a["binding"], k)
        for _ in range(20):
            syms = [s for s in ca.symvar(v) if s.name() in self._structural]
            if not syms:
                break
            vals = []
            for s in syms:
                node, k = self._structural[s.name()]
                value = self.ev(node)
                vals.append(ca.SX(self._elements(value)[k] if isinstance(value, np.ndarray)
                                  else value))
                self._folded.add(s.name())
            v = ca.substitute(v, ca.vertcat(*syms), ca.vertcat(*vals))
        return v

    def _index(self, i: int, body: dict, ctx: _Ctx | None) -> Any:
        base = self.ev(body["base"], ctx)
        if not isinstance(base, np.ndarray):
            return self._refuse_node("subscript of a scalar", i)
        index = self._subscripts(i, base, ctx)
        # subscripts apply per dimension (vector subscripts as an outer product, not
        # numpy's paired fancy indexing): one axis at a time, scalars drop their axis
        out, axis = base, 0
        try:
            for sub in index:
                if isinstance(sub, slice):
                    axis += 1
                elif isinstance(sub, list):
                    if any(j < 0 or j >= out.shape[axis] for j in sub):
                        raise IndexError
                    out = np.take(out, sub, axis=axis)
                    axis += 1
                else:
                    if sub < 0 or sub >= out.shape[axis]:
                        raise IndexError
                    out = np.take(out, sub, axis=axis)
        except IndexError:
            return self._refuse_node(f"subscript out of range (size {base.shape})", i)
        if isinstance(out, np.ndarray) and out.ndim == 0:
            return out[()]
        return out

    def _array_update(self, i: int, body: dict, ctx: _Ctx | None) -> np.ndarray:
        """``y[k] := v`` (and ``m[2, :] := {...}``) in a function: a copy of the array with
        the subscripted elements replaced (subscripts per dimension, as when reading)."""
        base = self.ev(body["base"], ctx)
        if not isinstance(base, np.ndarray):
            return self._refuse_node("an element assignment to a scalar", i)
        index = self._subscripts(i, base, ctx)
        axes = []
        for d, sub in enumerate(index):
            idx = range(base.shape[d]) if isinstance(sub, slice) else (
                sub if isinstance(sub, list) else [sub])
            if any(j < 0 or j >= base.shape[d] for j in idx):
                return self._refuse_node(f"subscript out of range (size {base.shape})", i)
            axes.append(list(idx))
        axes += [list(range(n)) for n in base.shape[len(index):]]
        shape = tuple(len(a) for a in axes)
        kept = tuple(len(a) for a, sub in zip(axes, index + [slice(None)] * len(axes),
                                              strict=False) if not isinstance(sub, int))
        value = self.ev(body["value"], ctx)
        if isinstance(value, np.ndarray):
            if value.shape != kept:
                return self._refuse_node(f"an element assignment of an array of size "
                                         f"{value.shape} to a part of size {kept}", i)
            value = value.reshape(shape)
        out = base.copy()
        out[np.ix_(*axes)] = value
        return out

    def _subscripts(self, i: int, base: np.ndarray, ctx: _Ctx | None) -> list[Any]:
        """The subscripts of node ``i`` on ``base``: per dimension a slice (``:``), a list
        of 0-based indices (a vector subscript) or one 0-based index."""
        index: list[Any] = []
        for s in self.node_subs[i]:
            k = s.get("kind")
            if k == "whole":
                index.append(slice(None))
            elif isinstance(k, dict) and ("index" in k or "slice" in k):
                # "slice": a range a:b or a:s:b (its node evaluates to the index vector)
                v = self.ev(k["index"] if "index" in k else k["slice"], ctx)
                values = list(v.flat) if isinstance(v, np.ndarray) else [v]
                ints = []
                for e in values:
                    try:
                        iv = _to_float(self.fold(e))
                    except TypeError:
                        return self._refuse_node(
                            "a subscript that is not known at build time", i
                        )
                    if iv != int(iv):
                        return self._refuse_node("a non-integer subscript", i)
                    ints.append(int(iv) - 1)
                if isinstance(v, np.ndarray):
                    if v.ndim != 1:
                        return self._refuse_node("a subscript that is a matrix", i)
                    index.append(ints)  # a vector subscript (e.g. a range a:b)
                else:
                    index.append(ints[0])
            else:
                kind = next(iter(k)) if isinstance(k, dict) and k else k
                return self._refuse_node(f"a subscript of kind '{kind}'", i)
        if len(index) > base.ndim:
            return self._refuse_node(f"{len(index)} subscripts of an array of size {base.shape}", i)
        return index

    def _builtin(self, name: str, args: list[Any], i: int) -> Any:
        if any(isinstance(a, _Record) for a in args):
            return self._refuse_node(f"a record value as the argument of '{name}'", i)
        if name in ("no_event",):
            return args[0]
        if name == "smooth":
            return args[1]
        if name == "homotopy":
            return args[0]
        if name in MATH1 and len(args) == 1:
            x = args[0]
            if isinstance(x, np.ndarray):
                return np.vectorize(lambda v: self._math1(name, v), otypes=[object])(x)
            return self._math1(name, x)
        if name in ("min", "max"):
            if len(args) == 1 and isinstance(args[0], np.ndarray):
                args = list(args[0].flat)
            f = ca.fmin if name == "min" else ca.fmax
            g = min if name == "min" else max
            out = args[0]
            for a in args[1:]:
                out = g(out, a) if _is_num(out) and _is_num(a) else f(out, a)
            return out
        if name == "atan2":
            a, b = args
            return float(np.arctan2(a, b)) if _is_num(a) and _is_num(b) else ca.atan2(a, b)
        if name in ("div", "rem", "mod"):
            a, b = args
            if _is_num(a) and _is_num(b):
                q = np.trunc(a / b) if name in ("div", "rem") else np.floor(a / b)
                if name == "div":
                    return int(q) if isinstance(a, int) and isinstance(b, int) else float(q)
                return a - q * b
            A, B = ca.SX(a), ca.SX(b)
            q = ca.floor(A / B) if name == "mod" else ca.sign(A / B) * ca.floor(ca.fabs(A / B))
            return q if name == "div" else A - q * B
        if name == "sum":
            x = args[0]
            return self._sum(x) if isinstance(x, np.ndarray) else x
        if name == "product":
            x = args[0]
            if not isinstance(x, np.ndarray):
                return x
            out: Any = 1
            for v in x.flat:
                out = out * v
            return out
        if name == "size":
            x = args[0]
            shape = x.shape if isinstance(x, np.ndarray) else ()
            if len(args) == 2:
                return int(shape[int(_to_float(args[1])) - 1])
            return np.array(list(shape), dtype=object)
        if name in ("zeros", "ones", "fill"):
            fill = 0 if name == "zeros" else (1 if name == "ones" else args[0])
            dims = [int(_to_float(d)) for d in (args if name != "fill" else args[1:])]
            out = np.empty(dims, dtype=object)
            for idx in itertools.product(*[range(d) for d in dims]):
                out[idx] = fill
            return out
        if name in ("promoted_cat1", "promoted_cat2", "cat"):
            axis = 0 if name == "promoted_cat1" else 1
            if name == "cat":
                axis, args = int(_to_float(args[0])) - 1, args[1:]
            parts = []
            for a in args:
                arr = np.asarray(a, dtype=object) if isinstance(a, np.ndarray) else _obj(a)
                if arr.ndim == 0:
                    arr = arr.reshape(1, 1)
                elif arr.ndim == 1:
                    arr = arr.reshape(-1, 1) if axis == 1 else arr.reshape(1, -1)
                parts.append(arr)
            return np.concatenate(parts, axis=axis)
        if name == "transpose":
            return np.asarray(args[0], dtype=object).T
        if name == "vector":
            return np.asarray(args[0], dtype=object).reshape(-1)
        if name == "cross":
            a, b = (np.asarray(x, dtype=object) for x in args)
            return np.array(
                [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]],
                dtype=object,
            )
        if name == "outer_product":
            a, b = (np.asarray(x, dtype=object).reshape(-1) for x in args)
            return np.array([[x * y for y in b] for x in a], dtype=object)
        if name == "skew":
            x = np.asarray(args[0], dtype=object).reshape(-1)
            if x.size != 3:
                return self._refuse_node(f"skew() of a vector of size {x.size}", i)
            return np.array([[0, -x[2], x[1]], [x[2], 0, -x[0]], [-x[1], x[0], 0]],
                            dtype=object)
        if name == "diagonal":
            v = np.asarray(args[0], dtype=object).reshape(-1)
            out = np.empty((len(v), len(v)), dtype=object)
            for r in range(len(v)):
                for c in range(len(v)):
                    out[r, c] = v[r] if r == c else 0
            return out
        if name == "identity":
            n = int(_to_float(args[0]))
            out = np.empty((n, n), dtype=object)
            for r in range(n):
                for c in range(n):
                    out[r, c] = 1 if r == c else 0
            return out
        return self._refuse_node(f"built-in function '{name}'", i)

    @staticmethod
    def _math1(name: str, x: Any) -> Any:
        if _is_num(x):
            v = NUM1[name](float(x))
            return int(v) if name == "integer" else float(v)
        return MATH1[name](x)

    # functions ---------------------------------------------------------------
    def _call(self, i: int, body: dict, ctx: _Ctx | None) -> Any:
        """Output ``body["output"]`` of a function call. The outputs of one call
        ``(a, b) = f(u)`` are nodes of their own: the first holds the arguments, the others
        name it as their ``owner``; the function body is evaluated once per call (memoized
        outside for-equations and function bodies)."""
        owner = body.get("owner", i)
        name = self.functions[body["function"]]["name"]
        if owner is None or owner == i:
            out = self._call_outputs(i, body, ctx)[body["output"]]
        else:
            (kind, obody), = self.nodes[owner].items()
            if kind != "call" or obody.get("function") != body["function"]:
                return self._refuse_node(f"an output of a call of '{name}' whose call node "
                                         "is not a call of that function", i)
            out = self._call_outputs(owner, obody, ctx)[body["output"]]
        if out is None:
            return self._refuse_node(f"function '{name}' leaving an output unassigned", i)
        return out

    def _call_outputs(self, i: int, body: dict, ctx: _Ctx | None) -> list[Any]:
        """The outputs of the call at node ``i``; an output the body leaves unassigned is
        refused where it is read."""
        key = ("outputs", i)
        if ctx is None and key in self.memo:
            return self.memo[key]
        outs = self._evaluate_call(i, body, ctx)
        if ctx is None:
            self.memo[key] = outs
        return outs

    def _evaluate_call(self, i: int, body: dict, ctx: _Ctx | None) -> list[Any]:
        fi = body["function"]
        fn = self.functions[fi]
        if fn.get("external") is not None:
            symbol = str((fn["external"] or {}).get("symbol", ""))
            if symbol.startswith(TABLE_PREFIXES):
                return [self._table_call(symbol, fn, i, ctx)]
            return self._refuse_node(f"external function '{fn['name']}'", i)
        args = [self.ev(o, ctx) for o in self.node_ops[i]]
        if fi not in self.lookup_fn:
            self.lookup_fn[fi] = is_lookup_function(self.dae, fn)
        if self.lookup_fn[fi] and not all(_is_num(a) for a in args[:2] + args[3:]):
            return [self._lookup_call(fn, args, i)]
        if len(args) != len(fn["parameters"]):
            return self._refuse_node(
                f"call of '{fn['name']}' with {len(args)} of {len(fn['parameters'])} inputs", i
            )
        depth = self.call_depth.get(fi, 0)
        if depth:
            # a recursive call: its branches end the recursion only if their conditions
            # are known at build time, so Integer arguments take their parameter values
            args = [self.fold(a) if isinstance(a, ca.SX) and self._integer_input(fn, k)
                    else a for k, a in enumerate(args)]
            args = [float(a) if isinstance(a, ca.SX) and a.is_constant() else a
                    for a in args]
        if depth >= MAX_RECURSION:
            return self._refuse_node(
                f"the recursive function '{fn['name']}' (deeper than {MAX_RECURSION} calls: "
                "its recursion does not end on values known at build time)", i)
        fctx = _Ctx(
            binders={} if ctx is None else dict(ctx.binders),
            function=fi,
            fparams=args,
            fvalues=[None] * (len(fn["outputs"]) + len(fn["locals"])),
        )
        self.call_depth[fi] = depth + 1
        try:
            self._statements(fn, fn["statements"], fctx, i)
        except _Undefined:
            return self._refuse_node(
                f"function '{fn['name']}' reading a variable before assigning it", i
            )
        finally:
            self.call_depth[fi] = depth
        return fctx.fvalues[: len(fn["outputs"])]

    # MSL table blocks (external C functions of ModelicaStandardTables) ------------
    def _table_call(self, symbol: str, fn: dict, i: int, ctx: _Ctx | None) -> Any:
        """A call of a ModelicaStandardTables function on a table object that rumoca
        evaluated at build time (``external_tables``): written as an expression (see
        ``tables.py``)."""
        ops = self.node_ops[i]
        kind, _, what = symbol[len("ModelicaStandardTables_"):].partition("_")
        if kind not in ("CombiTimeTable", "CombiTable1D") or not ops:
            return self._refuse_node(f"the table function '{fn['name']}' ({symbol})", i)
        table, prefix = self._table_object(ops[0], fn, i)
        xs = table.abscissa
        if what in ("minimumTime", "minimumAbscissa"):
            return xs[0]
        if what in ("maximumTime", "maximumAbscissa"):
            return xs[-1]
        if what == "nextTimeEvent":
            # the time events of the table are event switches of its value here (see
            # below): no time event is requested through nextTimeEvent (its value stays
            # Modelica.Constants.inf)
            return 1e60
        if what not in ("getValue", "getDerValue"):
            return self._refuse_node(f"the table function '{fn['name']}' ({symbol})", i)
        args = [self.ev(o, ctx) for o in ops[1:]]
        need = {("CombiTimeTable", "getValue"): 4, ("CombiTimeTable", "getDerValue"): 5,
                ("CombiTable1D", "getValue"): 2, ("CombiTable1D", "getDerValue"): 3}[
                    (kind, what)]
        if len(args) != need:
            return self._refuse_node(f"the table function '{fn['name']}' with "
                                     f"{len(args) + 1} arguments", i)
        icol = self.fold(ca.SX(args[0])) if not _is_num(args[0]) else args[0]
        if not _is_num(icol) and not (isinstance(icol, ca.SX) and icol.is_constant()):
            return self._refuse_node(f"a column of the table '{prefix or self.name}' that is "
                                     "not known at build time", i)
        icol = int(_to_float(icol))
        if not 1 <= icol <= len(table.columns):
            return self._refuse_node(f"output {icol} of the table '{prefix or self.name}', "
                                     f"which has {len(table.columns)}", i)
        x = ca.SX(args[1])
        u = ca.SX.sym(f"_table_argument_{i}")
        if kind == "CombiTimeTable":
            val = self._time_table_value(table, prefix, icol, u, x, i)
        else:
            val, ok = tables.value(table, icol, u)
            if ok is not None:
                self._table_range_assert(ca.substitute(ok, u, x), prefix, i)
        if what == "getDerValue":  # d/dt of the value: its slope times der(argument)
            val = ca.jacobian(val, u) * args[-1]
        return ca.substitute(val, u, x)

    def _time_table_value(self, table: tables.Table, prefix: str, icol: int, u: Any,
                          x: Any, i: int) -> Any:
        """CombiTimeTable's output ``icol`` at the scaled time ``u`` (a placeholder for the
        argument ``x``): 0 before startTime, then the table at ``u - shiftTime`` (both
        scaled by timeScale). Its jumps (and startTime) are event switches on ``x``."""
        start, shift = (self._table_setting(prefix, name, i) / self._table_setting(
            prefix, "timeScale", i) for name in ("startTime", "shiftTime"))
        tau = u - shift
        label = prefix or self.name
        events = frozenset(table.jumps()) if table.extrapolation != tables.PERIODIC else (
            frozenset())

        def switch(xk: float) -> Any:
            return self._new_switch(f"{label}: time event at the table abscissa {xk:g}",
                                    ca.substitute(tau - xk, u, x), "greater_equal")

        val, ok = tables.value(table, icol, tau, switch, events)
        if ok is not None:
            self._table_range_assert(ca.substitute(ok, u, x), prefix, i)
        started = self._new_switch(f"{label}: startTime", x - start, "greater_equal")
        return ca.if_else(started, val, 0.0)

    def _table_range_assert(self, ok: Any, prefix: str, i: int) -> None:
        where, label = self.where_node(i), prefix or self.name
        if self.fn_assert_barrier is not None:
            raise self.refuse(f"a table with NoExtrapolation ('{label}') read in "
                              f"{self.fn_assert_barrier}", where)
        self.fn_asserts.append((ok, f"the argument of table '{label}' inside its range "
                                f"({where})", f"{label}: extrapolation error (the table has "
                                "extrapolation = NoExtrapolation)", 0))

    def _table_setting(self, prefix: str, name: str, i: int) -> float:
        """A parameter of the table block ``prefix`` (startTime, shiftTime, timeScale):
        its value at build time (the parameter becomes a constant of the FMU)."""
        full = f"{prefix}.{name}" if prefix else name
        vi = self.var_index.get(full)
        if vi is None:
            raise self.refuse(f"a CombiTimeTable without the parameter '{full}'",
                              self.where_node(i))
        return self._build_time_number(vi, i)

    def _build_time_number(self, vi: int, i: int) -> float:
        var = self.variables[vi]
        node = var["attributes"].get("binding")
        if var["role"] not in ("parameter", "constant") or node is None:
            raise self.refuse(f"'{var['name']}' without a value known at build time",
                              self.where_node(i))
        val = ca.SX(self.ev(node))
        params = self._parameter_elements
        for _ in range(20):
            syms = [x for x in ca.symvar(val) if x.name() in params
                    and self.variables[params[x.name()][0]]["attributes"].get("binding")
                    is not None]
            if not syms:
                break
            vals = []
            for x in syms:
                k, e = params[x.name()]
                binding = self.ev(self.variables[k]["attributes"]["binding"])
                vals.append(ca.SX(self._elements(binding)[e]))
            val = ca.substitute(val, ca.vertcat(*syms), ca.vertcat(*vals))
            self._mark_folded(syms)
        if not val.is_constant():
            raise self.refuse(f"'{var['name']}' without a value known at build time",
                              self.where_node(i))
        self._mark_folded([self.sym[vi]])
        return float(val)

    @cached_property
    def _parameter_elements(self) -> dict[str, tuple[int, int]]:
        """Symbol name -> (variable, element) of every parameter and constant element."""
        return {e.name(): (k, n) for k, v in enumerate(self.variables)
                if v["role"] in ("parameter", "constant") and self.sym[k] is not None
                for n, e in enumerate(self._elements(self.sym[k]))}

    def _mark_folded(self, syms: list[Any]) -> None:
        """Parameters consumed at build time: constants of the FMU, not tunable."""
        self._folded.update(x.name() for x in syms)

    def _table_object(self, node: int, fn: dict, i: int) -> tuple[tables.Table, str]:
        """The table object a table function is called on: the parameter (``tableID``)
        whose value rumoca replaced by the id of an evaluated table; its block's name."""
        (kind, body), = self.nodes[node].items()
        vi = body.get("parameter") if kind == "coordinate" and isinstance(body, dict) else None
        var = self.variables[vi] if isinstance(vi, int) else None
        lit = None
        if var is not None and var["attributes"].get("binding") is not None:
            bnode = self.nodes[var["attributes"]["binding"]]
            lit = (bnode.get("literal") or {}).get("integer")
        found = [t for t in self.dae.get("external_tables", []) if t.get("id") == lit]
        if var is None or not found:
            raise self.refuse(f"the table function '{fn['name']}' on a table object that "
                              "was not evaluated at build time (tables read from files "
                              "are not supported)", self.where_node(i))
        t = found[0]
        table = tables.Table(tuple(tuple(float(v) for v in row) for row in t["data"]),
                             tuple(int(c) for c in t.get("columns", [])),
                             int(t.get("smoothness", 1)), int(t.get("extrapolation", 1)))
        prefix = var["name"].rpartition(".")[0]
        problem = table.problem()
        if problem is not None:
            raise self.refuse(f"{problem} (table '{prefix or self.name}')", self.where_node(i))
        # the table's settings were consumed at build time: not tunable in the FMU
        for name in ("table", "columns", "smoothness", "extrapolation", "startTime",
                     "shiftTime", "timeScale", "timeEvents", "tableOnFile"):
            k = self.var_index.get(f"{prefix}.{name}" if prefix else name)
            if k is not None:
                self._mark_consumed(k)
        return table, prefix

    def _mark_consumed(self, vi: int) -> None:
        """Parameter ``vi`` and every parameter its binding reads (transitively) were
        consumed at build time: constants of the FMU (setting them would change nothing)."""
        params = self._parameter_elements
        seen: set[int] = set()
        todo = [vi]
        while todo:
            k = todo.pop()
            if k in seen or self.sym[k] is None:
                continue
            seen.add(k)
            self._mark_folded(self._elements(self.sym[k]))
            node = self.variables[k]["attributes"].get("binding")
            if node is None:
                continue
            with contextlib.suppress(UnsupportedModelicaError):
                for e in self._elements(self.ev(node)):
                    if isinstance(e, ca.SX):
                        todo.extend(params[x.name()][0] for x in ca.symvar(e)
                                    if x.name() in params)

    def _integer_input(self, fn: dict, k: int) -> bool:
        """Is input ``k`` of function ``fn`` a scalar Integer (or Boolean, enumeration)?"""
        params = fn.get("parameters", [])
        if k >= len(params):
            return False
        vt = params[k].get("value_type")
        return (isinstance(vt, int) and not self.dims(vt)
                and self.scalar_type(vt) in ("integer", "boolean", "enumeration"))

    def _lookup_call(self, fn: dict, args: list[Any], i: int) -> Any:
        """A call of a function annotated __RailCoSim_uniformBSpline: an O(1) lookup."""
        shapes = [np.ndim(a) if isinstance(a, np.ndarray) else 0 for a in args]
        if len(fn["outputs"]) != 1 or len(args) != 4 or shapes != [0, 0, 1, 0]:
            return self._refuse_node(
                f"table lookup '{fn['name']}' (annotation {LOOKUP_ANNOTATION}) with "
                f"{len(args)} inputs of ranks {shapes} and {len(fn['outputs'])} outputs; "
                "expected (x0, h, c[:], x) -> y",
                i,
            )
        return self.lookups.add(fn["name"], args, self.where_node(i))

    def _statements(self, fn: dict, stmts: list[dict], ctx: _Ctx, call: int) -> None:
        for stmt in stmts:
            (kind, body), = stmt.items()
            if kind == "assignment":
                ctx.fvalues[body["target"]] = self.ev(body["rhs"], ctx)
            elif kind == "assignment_group":
                vals = [(a["target"], self.ev(a["rhs"], ctx)) for a in body["assignments"]]
                for t, v in vals:
                    ctx.fvalues[t] = v
            elif kind == "assertion":
                self._function_assert(fn, body, ctx)
            elif kind == "for":
                binders = self.domains[body["domain"]]["domain"]["binders"]
                for combo in self._binder_values(body["domain"]):
                    for (ordinal, _), value in zip(enumerate(binders), combo, strict=True):
                        ctx.binders[(body["domain"], ordinal)] = value
                    self._statements(fn, body["statements"], ctx, call)
            else:
                raise self.refuse(
                    f"statement '{kind}' in function '{fn['name']}'", self.where_node(call)
                )

    def _function_assert(self, fn: dict, body: dict, ctx: _Ctx) -> None:
        """``assert(condition, message, level)`` in a function: a condition that is true at
        build time is dropped, any other becomes a checked condition of the model, like a
        model's assert, with the function's inputs substituted (so it is checked wherever
        the call is evaluated, guarded by the if-branches that contain the call)."""
        ok = self.ev(body["condition"], ctx)
        where = self.line((body.get("provenance") or {}).get("span"))
        if isinstance(ok, (np.ndarray, str)):
            raise self.refuse(f"an assert condition that is not a Boolean scalar in function "
                              f"'{fn['name']}'", where)
        if _is_num(ok) and ok:
            return
        if self.fn_assert_barrier is not None:
            raise self.refuse(f"an assert in function '{fn['name']}' called from "
                              f"{self.fn_assert_barrier}", where)
        level = 1 if body.get("level") == "warning" else 0
        try:
            msg = self._message(body["message"], ctx)
        except UnsupportedModelicaError:
            msg = "assertion"
        text = f"{self._text(body['condition'])} (in function '{fn['name']}', {where})"
        self.fn_asserts.append((float(ok) if _is_num(ok) else ok, text, msg, level))

    @contextmanager
    def _no_function_asserts(self, place: str) -> Iterator[None]:
        saved = self.fn_assert_barrier
        self.fn_assert_barrier = place
        try:
            yield
        finally:
            self.fn_assert_barrier = saved

    def _comprehension(self, i: int, body: dict, ctx: _Ctx | None) -> np.ndarray:
        """``{e for k in lo:hi}``: the array of ``e`` at each value of the iterator (bounds
        known at build time). Several iterators are refused: their dimension order would
        have to be right, and no model of ours or of the MSL examples needs them."""
        domain = body["domain"]
        binders = self.domains[domain]["domain"]["binders"]
        if len(binders) != 1:
            names = ", ".join(str(b.get("display_name")) for b in binders)
            return self._refuse_node(
                f"an array constructor with {len(binders)} iterators ({names})", i
            )
        inner = _Ctx(
            binders=dict(ctx.binders) if ctx else {},
            function=ctx.function if ctx else None,
            fparams=ctx.fparams if ctx else [],
            fvalues=ctx.fvalues if ctx else [],
        )
        vals = []
        for (value,) in self._binder_values(domain, i):
            inner.binders[(domain, 0)] = value
            vals.append(self.ev(body["body"], inner))
        return _array_of(vals)

    def _range(self, i: int, body: dict, ctx: _Ctx | None) -> np.ndarray:
        """``a:b`` or ``a:s:b`` with bounds known at build time: the vector ``a, a + s, ..``
        up to ``b`` (Modelica 3.6 sec. 10.4.1.1; Real ranges ``a + k s`` for
        ``k = 0 .. floor((b - a)/s)``); an empty range is a vector of size 0."""
        parts = []
        for key in ("start_expression", "explicit_step_expression", "stop_expression"):
            node = body.get(key)
            if node is None:
                parts.append(None)
                continue
            try:
                parts.append(_to_float(self.fold(self.ev(node, ctx))))
            except TypeError:
                return self._refuse_node("a range whose bounds are not known at build time", i)
        start, step, stop = parts
        step = 1.0 if step is None else step
        if step == 0.0:
            return self._refuse_node("a range with step 0", i)
        n = int(np.floor((stop - start) / step + 1e-9 * max(1.0, abs(stop - start)))) + 1
        integer = all(float(v).is_integer() for v in (start, step))
        arr = np.empty(max(n, 0), dtype=object)
        for k in range(max(n, 0)):
            v = start + k * step
            arr[k] = int(v) if integer else v
        return arr

    def _binder_values(self, domain: int, node: int | None = None) -> list[tuple[int, ...]]:
        binders = self.domains[domain]["domain"]["binders"]
        ranges = []
        for b in binders:
            bounds = (b.get("lower"), b.get("upper"), b.get("step", 1) or 1)
            if not all(isinstance(v, int) and not isinstance(v, bool) for v in bounds):
                what = (
                    f"the range of the iterator '{b.get('display_name')}' "
                    "(bounds not known at build time)"
                )
                if node is not None:
                    return self._refuse_node(what, node)
                prov = self.domains[domain].get("provenance") or {}
                raise self.refuse(what, self.line(prov.get("span")))
            lo, hi, step = bounds
            ranges.append(range(lo, hi + 1, step) if step > 0 else range(lo, hi - 1, step))
        return list(itertools.product(*ranges))

    # ------------------------------------------------------------------ equations
    def residuals(self, section: str) -> tuple[list[Any], list[str]]:
        rows: list[Any] = []
        texts: list[str] = []
        for op in self.st[section]:
            if "residual" in op:
                rid = op["residual"]["residual"]
                vals = self._elements(self.ev(rid))
                text = self._eq_text(rid)
                rows.extend(vals)
                texts.extend([text] * len(vals))
            elif "structured" in op:
                s = op["structured"]
                for ctx in self._binder_contexts(s["domain"]):
                    for body in s["bodies"]:
                        val = self.ev(body, ctx)
                        view = s.get("scalar_view", "BinderSubstitution")
                        if view == "RowMajorProjection" and isinstance(val, np.ndarray):
                            # an array equation: the element at the binder values
                            val = val[tuple(int(b) - 1 for b in ctx.binders.values())]
                        elif view not in ("BinderSubstitution", "RowMajorProjection"):
                            raise self.refuse(f"an array equation of view '{view}'",
                                              self.where_node(body))
                        vals = self._elements(val)
                        text = self._eq_text(body) + " for " + ", ".join(
                            f"{k}" for k in ctx.binders.values()
                        )
                        rows.extend(vals)
                        texts.extend([text] * len(vals))
            else:
                (kind,) = op.keys()
                raise self.refuse(f"equation of kind '{kind}'", self.name)
        return rows, texts

    def _binder_contexts(self, domain: int) -> Iterator[_Ctx]:
        """A for-equation context (relations are event switches) for every combination of
        the iterator values of ``domain`` and its enclosing domains, outermost first."""
        chain: list[int] = []
        d: int | None = domain
        while d is not None:
            chain.append(d)
            d = self.domains[d].get("parent")
        chain.reverse()
        for combo in itertools.product(*[self._binder_values(d) for d in chain]):
            ctx = _Ctx(events=True)
            for d, values in zip(chain, combo, strict=True):
                for ordinal, value in enumerate(values):
                    ctx.binders[(d, ordinal)] = value
            yield ctx

    def _array_rows(self, vi: int, node: int, domain: int) -> tuple[list[Any], list[str]]:
        """``v[i] = expr(i)`` for every value of the domain's binders (an Integer/Boolean
        array defined by a for-equation): one row per element."""
        v = self.variables[vi]
        sym = self.sym[vi]
        if not isinstance(sym, np.ndarray):
            raise self.refuse(f"a for-equation defining the scalar '{v['name']}'",
                              self.where_var(v))
        rows, texts, seen = [], [], set()
        for ctx in self._binder_contexts(domain):
            idx = tuple(int(b) - 1 for b in ctx.binders.values())
            if len(idx) != sym.ndim or any(not 0 <= k < n for k, n in zip(idx, sym.shape,
                                                                           strict=True)):
                raise self.refuse(f"a for-equation of '{v['name']}' whose loop does not "
                                  "run over its elements", self.where_var(v))
            val = self.ev(node, ctx)
            if isinstance(val, np.ndarray):
                val = val[idx]
            rows.append(sym[idx] - ca.SX(val))
            seen.add(idx)
            texts.append(f"{v['name']}[{', '.join(str(k + 1) for k in idx)}] = "
                         f"{self._text(node)}  [{self.where_var(v)}]")
        if len(seen) != sym.size:
            raise self.refuse(f"a for-equation that defines {len(seen)} of the {sym.size} "
                              f"elements of '{v['name']}'", self.where_var(v))
        return rows, texts

    def _eq_text(self, rid: int) -> str:
        (kind, body), = self.nodes[rid].items()
        if kind == "binary" and body["operator"] == "subtract":
            lhs, rhs = self._text(body["lhs"]), self._text(body["rhs"])
            return f"{lhs} = {rhs}  [{self.where_node(rid)}]"
        return f"0 = {self._text(rid)}  [{self.where_node(rid)}]"

    # ------------------------------------------------------------------ the model
    def convert(self) -> FlatModel:
        st = self.st
        # time events (relations on time) are also in 'relations': the runtime locates
        # them like state events (their indicator is linear in time, so exactly)
        for ev in st.get("time_events", []):
            if not (isinstance(ev, dict) and ("instant" in ev or "deadline" in ev)):
                raise self.refuse(f"time event {next(iter(ev)) if isinstance(ev, dict) else ev}",
                                  self.line(_first_span(ev)))
        for key, what in UNSUPPORTED_SECTIONS.items():
            if st.get(key):
                where = self._section_where(st[key])
                raise self.refuse(what, where)
        self.make_symbols()

        states: list[Scalar] = []
        derivs: list[Any] = []
        algs: list[Scalar] = []
        inputs: list[Scalar] = []
        params: list[Scalar] = []
        calc: list[Scalar] = []
        extra_init: list[Any] = []
        held_rows: list[Any] = []
        always_rows: list[tuple[Any, int, dict]] = []
        held_texts: list[str] = []
        extra_init_text: list[str] = []
        free_params: list[tuple[Scalar, Any]] = []
        for vi, v in enumerate(self.variables):
            if self.sym[vi] is None:
                continue
            role = v["role"]
            a = v["attributes"]
            stype = {"real": "Real", "integer": "Integer", "boolean": "Boolean",
                     "enumeration": "Integer"}[self.scalar_type(v["value_type"])]
            elems = self._elements(self.sym[vi])
            n = len(elems)
            start = self._attr(a.get("start"), n)
            explicit_start = self._explicit(a.get("start"), v)
            mins, maxs, noms = (self._attr(a.get(k), n) for k in ("min", "max", "nominal"))
            fixed = a.get("fixed")
            fixed_l = (fixed * n if isinstance(fixed, list) and len(fixed) == 1 else fixed) \
                if fixed is not None else None
            for k, s in enumerate(elems):
                sc = Scalar(
                    name=s.name(),
                    kind="",
                    type=stype,
                    sym=s,
                    unit=a.get("unit") or None,
                    description=a.get("description") or "",
                    start=start[k],
                    fixed=bool(fixed_l[k]) if fixed_l is not None and k < len(fixed_l) else None,
                    min=mins[k] if isinstance(mins[k], float) else None,
                    max=maxs[k] if isinstance(maxs[k], float) else None,
                    nominal=noms[k] if isinstance(noms[k], float) and noms[k] > 0 else None,
                    output=a.get("causality") == "output",
                )
                if role == "state":
                    sc.kind = "state"
                    if sc.fixed is None:
                        sc.fixed = False
                    states.append(sc)
                    derivs.append(self._elements(self.der[vi])[k])
                elif role in ("algebraic", "output"):
                    sc.kind = "alg"
                    algs.append(sc)
                    if sc.fixed and explicit_start:
                        # fixed = true on an algebraic variable: an initial equation var = start
                        extra_init.append(s - ca.SX(sc.start if sc.start is not None else 0.0))
                        extra_init_text.append(
                            f"{sc.name} = start value (fixed = true)  [{self.where_var(v)}]"
                        )
                elif role == "discrete_value" and (vi in self.always or vi in self.always_array):
                    # an Integer/Boolean defined outside when: algebraic (arrays: their rows
                    # come from _array_rows)
                    sc.kind = "alg"
                    if stype != "Real":
                        sc.description = (sc.description + f" ({stype})").strip()
                        sc.type = "Real"
                    algs.append(sc)
                    if vi in self.always:
                        always_rows.append((s, self.always[vi], v))
                elif role in ("discrete_real", "discrete_value"):
                    # a held state: der(v) = 0, changed only by its when-clauses
                    sc.kind = "state"
                    sc.fixed = True if sc.fixed is None else sc.fixed
                    if stype != "Real":
                        sc.description = (sc.description + f" ({stype}, discrete)").strip()
                        sc.type = "Real"
                    if sc.start is None:
                        sc.start = 0.0
                    d = ca.SX.sym(f"der({sc.name})")
                    states.append(sc)
                    derivs.append(d)
                    held_rows.append(d)
                    held_texts.append(f"der({sc.name}) = 0 (discrete)  [{self.where_var(v)}]")
                elif role == "input":
                    sc.kind = "input"
                    inputs.append(sc)
                elif role in ("parameter", "constant"):
                    sc.kind = "param"
                    binding = a.get("binding")
                    if binding is not None:
                        sc.value = self._elements(self.ev(binding))[k] if isinstance(
                            self.ev(binding), np.ndarray) else self.ev(binding)
                        if isinstance(sc.value, (bool, np.bool_)):
                            sc.value = float(sc.value)
                    elif fixed_l is not None and not fixed_l[min(k, len(fixed_l) - 1)]:
                        free_params.append((sc, v))
                        continue
                    elif explicit_start:
                        sc.value = sc.start
                    else:
                        sc.value = None  # checked below: an error when used
                    sc._where = self.where_var(v)  # type: ignore[attr-defined]
                    # rumoca evaluates such parameters at build time (it folds if-branches on
                    # them): exported as constants, so that setting one cannot be ignored
                    sc.structural = bool(a.get("evaluable")) or a.get("is_tunable") is False
                    if _is_num(sc.value):
                        sc.value = float(sc.value)
                    (params if sc.value is None or isinstance(sc.value, float) else calc).append(sc)
                else:
                    raise self.refuse(f"a variable of role '{role}' ('{v['name']}')",
                                      self.where_var(v))

        self.in_equations = True
        rows, texts = self.residuals("continuous_equation_operations")
        rows += held_rows
        texts += held_texts
        for sym, node, v in always_rows:
            rows.append(sym - ca.SX(self.ev(node)))
            texts.append(f"{v['name']} = {self._text(node)}  [{self.where_var(v)}]")
        for vi, (node, domain) in self.always_array.items():
            r, t = self._array_rows(vi, node, domain)
            rows += r
            texts += t
        with self._no_function_asserts("a when-equation or reinit"):
            reinits = self._reinits(states) + self._discrete_updates(states)
            reinits += self._pre_defined_updates(states)
        for sc, d in self.extra_states:
            states.append(sc)
            derivs.append(d)
            rows.append(d)
            texts.append(f"der({sc.name}) = 0 (sample clock)")
        index = {x.name: k for k, x in enumerate(states)}
        for name, sw, value in self.extra_reinits:
            reinits.append(Reinit(index[name], sw, value, f"{name} := {name} + 1"))
        rows += self.indicator_rows
        texts += [f"{r.indicator} = {r.text} (event indicator)" for r in self.relations]
        self.in_equations = False
        # initial equations of discrete variables (`pre(v) = expr` or `v = expr`): the held
        # state's value at initialization instead of its start value
        for entry in st.get("initial_discrete_values", []) or []:
            var = self.variables[entry["target"]]
            where = self.line(_first_span(entry))
            held = [x for x in states if x.name == var["name"]]
            if var["role"] not in ("discrete_real", "discrete_value") or len(held) != 1:
                raise self.refuse(
                    f"an initial equation of '{var['name']}' (only scalar discrete variables)",
                    where,
                )
            fixed = (var.get("attributes") or {}).get("fixed")
            if fixed is True or fixed == [True]:
                raise BuildError(
                    f"{where}: model '{self.name}': the initialization is over-determined: "
                    f"'{var['name']}' has fixed = true and an initial equation"
                )
            with self._no_function_asserts("an initial equation"):
                value = self.ev(entry["value"])
            if isinstance(value, (np.ndarray, str)):
                raise self.refuse(f"an initial equation of '{var['name']}' with an array value",
                                  where)
            held[0].fixed = False
            extra_init.append(held[0].sym - ca.SX(value))
            extra_init_text.append(f"{var['name']} = {self._text(entry['value'])}  [{where}]")
        with self._no_function_asserts("an initial equation"):
            irows, itexts = self.residuals("initialization_equation_operations")
        irows += extra_init + [r for r, _ in self.clock_init_rows]
        itexts += extra_init_text + [t for _, t in self.clock_init_rows]
        asserts, assert_rows = self._asserts()
        for a_name, row in assert_rows:
            sym = ca.SX.sym(a_name)
            algs.append(Scalar(a_name, "alg", sym=sym, description="assert condition",
                               protected=True))
            rows.append(sym - row)
            texts.append(f"{a_name} = assert condition")
        algs.extend(self.indicators)

        # parameters fixed = false: unknowns of the initialization, constant afterwards
        for sc, v in free_params:
            sc.kind = "state"
            sc.fixed = False
            sc.start = sc.start if sc.start is not None else 0.0
            sc.free_parameter = self.where_var(v)  # type: ignore[attr-defined]  # checked in codegen
            d = ca.SX.sym(f"der({sc.name})")
            states.append(sc)
            derivs.append(d)
            rows.append(d)
            texts.append(f"der({sc.name}) = 0 (parameter with fixed = false)  "
                         f"[{self.where_var(v)}]")

        res = ca.vertcat(*[ca.SX(r) for r in rows]) if rows else ca.SX(0, 1)
        ires = ca.vertcat(*[ca.SX(r) for r in irows]) if irows else ca.SX(0, 1)
        self._check_parameters(params, calc, [res, ires], states)
        params = [p for p in params if p.value is not None]
        for p in params:  # consumed at build time (a subscript): a constant, not tunable
            if p.name in self._folded:
                p.structural = True
        return FlatModel(
            name=self.name,
            description="",
            states=states,
            derivatives=derivs,
            algebraics=algs,
            inputs=inputs,
            parameters=params,
            calculated=calc,
            switches=self.switches,
            relations=self.relations,
            time=self.time,
            residual=res,
            residual_text=texts,
            initial_residual=ires,
            initial_text=itexts,
            source_files=[p for p, _ in self.dae["_files"].values()],
            asserts=asserts,
            reinits=reinits,
            switch_pre=[self.sw_pre.get(x.name) for x in self.switches],
            lookups=self.lookups if self.lookups.calls else None,
        )

    def _section_where(self, items: list) -> str:
        text = json.dumps(items[0])
        m = re.search(r'"source":\s*(-?\d+),\s*"start":\s*(\d+)', text)
        if m:
            return self.line({"source": int(m.group(1)), "start": int(m.group(2))})
        return self.name

    def _explicit(self, start: int | None, v: dict) -> bool:
        """Whether the start value was written in the source (not rumoca's default)."""
        if start is None:
            return False
        p = self.prov[start] if start < len(self.prov) else None
        decl = (v.get("declaration") or {}).get("span")
        span = p.get("span") if isinstance(p, dict) else None
        return not (span and decl and span == decl)

    def _attr(self, node: int | None, n: int) -> list[Any]:
        if node is None:
            return [None] * n
        val = self.ev(node)
        vals = self._elements(val) if isinstance(val, np.ndarray) else [val] * n
        if len(vals) != n:
            return [None] * n
        out: list[Any] = []
        for x in vals:
            if isinstance(x, str):
                out.append(None)
            elif _is_num(x):
                out.append(float(x))
            elif isinstance(x, ca.SX) and x.is_constant():
                out.append(float(ca.evalf(x)))
            else:
                out.append(x)
        return out

    def _check_parameters(self, params: list[Scalar], calc: list[Scalar], eqs: list[Any],
                          states: list[Scalar]) -> None:
        unbound = [p for p in params if p.value is None]
        if not unbound:
            return
        users = [*eqs, *[ca.SX(c.value) for c in calc]]
        users += [ca.SX(s.start) for s in states if s.start is not None and
                  not isinstance(s.start, float)]
        used = ca.vertcat(*[u for u in users if u.numel()]) if users else ca.SX(0, 1)
        for p in unbound:
            if used.numel() and ca.depends_on(used, p.sym):
                raise BuildError(
                    f"{p._where}: parameter '{p.name}' has no value (no binding, no start "  # type: ignore[attr-defined]
                    f"value) in model '{self.name}'; give it one, or declare it "
                    "fixed = false and determine it by an initial equation"
                )

    def _cond(self, c: int) -> Any:
        node = self.st["conditions"][c]["node"]
        if node == "always":
            return True
        if not isinstance(node, dict):
            raise self.refuse(f"{node}() in an assert condition", self.name)
        (k, v), = node.items()
        if k == "relation":
            rel = self.st["relations"][v]["relation"]["expression"]
            return self.ev(rel)
        if k == "discrete":
            return self.ev(v)
        if k == "not":
            return self._not(self._cond(v))
        if k in ("and", "or"):
            f = self._and if k == "and" else self._or
            return f(self._cond(v["lhs"]), self._cond(v["rhs"]))
        raise self.refuse(f"event condition '{k}'", self.name)

    def _event_cond(self, c: int) -> Any:
        """Condition ``c`` with its relations as event switches (located crossings)."""
        node = self.st["conditions"][c]["node"]
        if node == "always":
            return True
        if node == "initial":
            # true from initialization on: a switch on the constant indicator 1 > 0 that
            # counts as false before initialization, so its clauses fire exactly once
            if "initial" not in self.clock_switch:
                self.clock_switch["initial"] = self._new_switch(
                    "initial()", ca.SX(1.0), "greater", initial_edge=True
                )
            return self.clock_switch["initial"]
        if node == "terminal":
            return self._terminal_value()
        if not isinstance(node, dict):
            raise self.refuse(f"the when-condition '{node}'", self.name)
        (k, v), = node.items()
        if k == "clock":
            return self._clock_switch(v)
        if k == "relation":
            rel = self.st["relations"][v]["relation"]["expression"]
            (kind, body), = self.nodes[rel].items()
            if kind == "binary" and body["operator"] in RELATION_OPS:
                return self._relation(rel, body)
            return self.ev(rel)
        if k == "discrete":
            return self._discrete_cond(v)
        if k == "any_rise":
            parts = []
            for side in (v["lhs"], v["rhs"]):
                c = self._event_cond(side)
                parts.extend(c.parts if isinstance(c, _AnyRise) else [c])
            parts = [p for p in parts if not (_is_num(p) and not p)]  # false never rises
            if any(_is_num(p) for p in parts):
                raise self.refuse("a when-condition vector with a constant true element",
                                  self.name)
            return _AnyRise(tuple(parts)) if len(parts) > 1 else parts[0]
        if k == "not":
            return self._not(self._event_cond(v))
        if k in ("and", "or"):
            f = self._and if k == "and" else self._or
            return f(self._event_cond(v["lhs"]), self._event_cond(v["rhs"]))
        raise self.refuse(f"event condition '{k}' (initial(), edge, sample)", self.name)

    def _activation(self, act: dict | str, where: str) -> Any:
        if not isinstance(act, dict):
            raise self.refuse(f"a Boolean/Integer variable defined by an equation outside "
                              f"when (activation '{act!s}', e.g. b = x > 0)", where)
        (k, body), = act.items()
        if k != "when":
            raise self.refuse(f"a discrete update activated by '{k}'", where)
        trig = self._event_cond(body["trigger"])
        if body.get("guard") is not None and body["guard"] != body["trigger"]:
            if isinstance(trig, _AnyRise):
                raise self.refuse("a guarded when-condition vector", where)
            trig = self._and(trig, self._event_cond(body["guard"]))
        if _is_num(trig):
            raise self.refuse("a when-condition that is constant (initial(), terminal())", where)
        return trig

    def _update_value(self, node: int, arrays: bool = False) -> Any:
        self.in_reinit = True
        try:
            value = self.ev(node, _Ctx())
        finally:
            self.in_reinit = False
        if isinstance(value, str) or (isinstance(value, np.ndarray) and not arrays):
            raise self.refuse("a when-equation with an array or String value",
                              self.where_node(node))
        return value

    def _discrete_updates(self, states: list[Scalar]) -> list[Reinit]:
        """when-equations of discrete variables as updates of their held states."""
        out: list[Reinit] = []
        index = {s.name: k for k, s in enumerate(states)}
        partitions: dict[int, list[_PartitionEq]] = {}  # clock -> its equations
        #: when-equations of discrete Reals: (variable, condition, value, text, the new
        #: values of other variables it reads, place)
        real_clauses: list[tuple[int, Any, Any, str, dict[int, Any], str]] = []
        for eq in self.st["discrete_real_equations"]:
            where = self.where_node(eq["residual"])
            if (eq.get("activation") == "always" and self.clock_of) or \
                    self._activation_clock(eq.get("activation")) is not None:
                # an equation of a clock partition (also `when clock then v = ...`)
                clock, r, new = self._partition_equation(eq["residual"], where)
                partitions.setdefault(clock, []).append(
                    (r, new, where, self._eq_text(eq["residual"])))
                continue
            cond = self._activation(eq.get("activation"), where)
            self.new_values = {}
            try:
                r = ca.SX(self._update_value(eq["residual"]))
                new = dict(self.new_values)
            finally:
                self.new_values = None
            vi = self._when_target(eq["residual"], new)
            if vi is None:
                raise self.refuse("a when-equation that is not 'v = expression'", where)
            value = _solve_for(r, new[vi])
            if value is None:
                raise self.refuse("a when-equation that is not 'v = expression'", where)
            text = f"when ... then {self._eq_text(eq['residual'])}"
            reads = {t: sym for t, sym in new.items() if t != vi}
            real_clauses.append((vi, cond, value, text, reads, where))
        out.extend(self._resolve_real_clauses(real_clauses, index))
        for vi, node in self.clocked_values.items():
            where = self.where_node(node)
            clock, r, new = self._partition_equation(node, where, target=vi)
            text = f"{self.variables[vi]['name']} = {self._text(node)}  [{where}]"
            partitions.setdefault(clock, []).append((r, new, where, text))
        owners = []
        for owner in self.st["discrete_value_owners"]:
            if len(owner.get("targets", [])) == 1 and (
                    owner["targets"][0] in self.always
                    or owner["targets"][0] in self.always_array
                    or owner["targets"][0] in self.clocked_values
                    or owner["targets"][0] in self.pre_defined):
                continue
            br = owner.get("branches", [])
            if (len(owner.get("targets", [])) == 1 and owner.get("structure") is None
                    and len(br) == 1 and len(br[0].get("values", [])) == 1
                    and self._activation_clock(br[0].get("activation")) is not None):
                # `when clock then b = expr`: a Boolean/Integer equation of the partition
                vi, node = owner["targets"][0], br[0]["values"][0]["value"]
                where = self.where_node(node)
                clock, r, new = self._partition_equation(node, where, target=vi)
                text = f"{self.variables[vi]['name']} = {self._text(node)}  [{where}]"
                partitions.setdefault(clock, []).append((r, new, where, text))
                continue
            owners.append(owner)
        out.extend(self._clock_partitions(partitions, index))
        out.extend(self._when_updates(owners, index))
        return out

    def _when_updates(self, owners: list[dict], index: dict[str, int]) -> list[Reinit]:
        """when/elsewhen equations of discrete Integer/Boolean (and Real) variables.

        A variable read without pre() in a when-value is its value after the event (the
        equations active at an event are solved together: `when sample(..) then a =
        pre(a) + 1` and `when time >= t0 then b = a + 10` at the same instant give b the
        new a): its new value is the value of its clause that fires at this event (the
        first branch that fires, for elsewhen), else the value before the event. These
        are substituted in dependency order (a cycle is refused); pre(v) is always the
        value before the event."""
        news: dict[int, Any] = {}
        clauses: list[tuple[int, Any, Any, str, int]] = []  # target, cond, value, text, node
        for owner in owners:
            targets = owner.get("targets", [])
            where = self.line((owner.get("provenance") or {}).get("span"))
            names = ", ".join(self.variables[vi]["name"] for vi in targets)
            if owner.get("structure") is not None:
                raise self.refuse(f"the Integer/Boolean array '{names}' defined by an array or "
                                  "for-equation", where)
            if not targets or any(
                    len(b.get("values", [])) != len(targets) for b in owner["branches"]):
                raise self.refuse(f"a when-equation assigning {names} without one value per "
                                  "variable in every branch", where)
            # when/elsewhen: the first branch has priority -> applied last
            for branch in reversed(owner["branches"]):
                cond = self._activation(branch.get("activation"), where)
                if not isinstance(cond, _AnyRise):
                    cond = ca.SX(cond)
                for vi, entry in zip(targets, branch["values"], strict=True):
                    var = self.variables[vi]
                    if self.dims(var["value_type"]):
                        raise self.refuse(f"a discrete array '{var['name']}'",
                                          self.where_var(var))
                    self.new_values = news
                    try:
                        value = ca.SX(self._update_value(entry["value"]))
                    finally:
                        self.new_values = None
                    text = f"when ... then {var['name']} = {self._text(entry['value'])}"
                    clauses.append((vi, cond, value, text, entry["value"]))
        # the value of each target after the event, in terms of the new values of others
        after: dict[int, Any] = {}
        for vi, cond, value, _, _ in clauses:  # lowest priority first
            after[vi] = ca.if_else(self._fires(cond), value, after.get(vi, ca.SX(self.sym[vi])))
        # discrete variables no when-equation here assigns: their value after the event if
        # a clock partition sets them, else the value before the event
        rest = [key for key in self._elements_of(news) if key[0] not in after]
        if rest:
            flat = self._elements_of(news)
            rf, rt = (ca.vertcat(*[flat[k] for k in rest]),
                      ca.vertcat(*[self.after_event.get(k, self._held(k)) for k in rest]))
            after = {vi: ca.substitute(v, rf, rt) for vi, v in after.items()}
            clauses = [(vi, c, ca.substitute(v, rf, rt), t, n) for vi, c, v, t, n in clauses]
        resolved: dict[int, Any] = {}
        pending = dict(after)
        while pending:
            ready = [vi for vi, v in pending.items()
                     if not any(t in news and ca.depends_on(v, news[t]) for t in pending)]
            if not ready:
                names = ", ".join(sorted(self.variables[vi]["name"] for vi in pending))
                node = next(c[4] for c in clauses if c[0] in pending)
                raise self.refuse(f"when-equations of {names} reading each other's new values "
                                  "(a cycle; use pre())", self.where_node(node))
            for vi in ready:
                resolved[vi] = pending.pop(vi)
            for vi in pending:
                for t in ready:
                    if t in news:
                        pending[vi] = ca.substitute(pending[vi], news[t], resolved[t])
        subs_from = [news[t] for t in resolved if t in news]
        subs_to = [resolved[t] for t in resolved if t in news]
        out = []
        for vi, cond, value, text, _ in clauses:
            if subs_from:
                value = ca.substitute(value, ca.vertcat(*subs_from), ca.vertcat(*subs_to))
            out.append(self._reinit(index[self.variables[vi]["name"]], cond, value, text))
        return out

    def _when_target(self, residual: int, new: dict[int, Any]) -> int | None:
        """The variable a when-equation ``v = expression`` assigns: the only new value it
        holds, or else its left-hand side."""
        if len(new) == 1:
            return next(iter(new))
        (kind, body), = self.nodes[residual].items()
        if kind == "binary" and body.get("operator") == "subtract":
            (lk, lb), = self.nodes[body["lhs"]].items()
            if lk == "coordinate" and isinstance(lb, dict):
                vi = lb.get("discrete_real")
                if isinstance(vi, int) and vi in new:
                    return vi
        return None

    def _resolve_real_clauses(self, clauses: list[tuple[int, Any, Any, str, dict[int, Any],
                                                        str]],
                              index: dict[str, int]) -> list[Reinit]:
        """The when-updates of discrete Reals, each new value another one reads replaced by
        that variable's value after the event (its update where its clause fires, else its
        held value), in dependency order; a cycle is refused."""
        by_var: dict[int, list[int]] = {}
        for k, c in enumerate(clauses):
            by_var.setdefault(c[0], []).append(k)
        values = {k: c[2] for k, c in enumerate(clauses)}
        after: dict[int, Any] = {}  # variable -> its value after the event
        pending = set(values)
        while pending:
            ready = [k for k in pending
                     if all(t in after for t in clauses[k][4])]
            if not ready:
                k = min(pending)
                missing = [t for t in clauses[k][4] if t not in by_var]
                names = sorted(self.variables[t]["name"] for t in (missing or clauses[k][4]))
                what = ("the new value of " + ", ".join(names) + ", which no when-equation "
                        "assigns") if missing else ("when-equations reading each other's new "
                                                    "values (a cycle; use pre())")
                raise self.refuse(what, clauses[k][5])
            for k in sorted(ready):
                reads = clauses[k][4]
                if reads:
                    values[k] = ca.substitute(ca.SX(values[k]),
                                              ca.vertcat(*reads.values()),
                                              ca.vertcat(*[after[t] for t in reads]))
                pending.discard(k)
            for vi, ks in by_var.items():
                if vi not in after and all(k not in pending for k in ks):
                    held = ca.SX(self.sym[vi])
                    for k in ks:
                        held = ca.if_else(self._fires(clauses[k][1]), values[k], held)
                    after[vi] = held
        return [self._reinit(index[self.sym[c[0]].name()], c[1], values[k], c[3])
                for k, c in enumerate(clauses)]

    def _reads_pre_of(self, root: int, variables: dict[int, int]) -> bool:
        """Does the expression ``root`` read pre(v) of one of ``variables``?"""
        stack, seen = [root], set()
        while stack:
            i = stack.pop()
            if i in seen:
                continue
            seen.add(i)
            (kind, body), = self.nodes[i].items()
            if kind == "coordinate" and isinstance(body, dict):
                (ck, cv), = body.items()
                if ck == "pre_discrete_value" and cv in variables:
                    return True
                continue
            if isinstance(body, dict):
                stack.extend(v for k, v in body.items()
                             if k in ("lhs", "rhs", "operand", "base") and isinstance(v, int))
            stack.extend(self.node_ops[i])
            for sub in self.node_subs[i]:
                k = sub.get("kind")
                if isinstance(k, dict):
                    stack.extend(v for v in k.values() if isinstance(v, int))
        return False

    def _pre_defined_updates(self, states: list[Scalar]) -> list[Reinit]:
        """Held Booleans/Integers defined through pre() (see __init__): at each event the
        value from the held values and the relations after the event, applied while it
        differs from the held value (a level-triggered update; event iteration repeats
        until none differs, or stops with an error naming the clause)."""
        index = {s.name: k for k, s in enumerate(states)}
        out = []
        for vi, node in self.pre_defined.items():
            var = self.variables[vi]
            if self.dims(var["value_type"]):
                raise self.refuse(f"a discrete array '{var['name']}' defined through pre()",
                                  self.where_var(var))
            value = ca.SX(self.ev(node))
            held = ca.SX(self.sym[vi])
            out.append(Reinit(index[var["name"]], ca.ne(value, held), value,
                              f"{var['name']} = {self._text(node)}  [{self.where_var(var)}]",
                              level=True))
        return out

    def _activation_clock(self, act: Any) -> int | None:
        """The clock of a `when clock then ...` activation (no other guard), else None."""
        if not (isinstance(act, dict) and "when" in act):
            return None
        body = act["when"]
        if body.get("guard") is not None and body["guard"] != body["trigger"]:
            return None
        node = self.st["conditions"][body["trigger"]]["node"]
        if isinstance(node, dict) and "clock" in node and isinstance(node["clock"], int):
            return node["clock"]
        return None

    def _new_value_sym(self, vi: int) -> Any:
        """The symbol(s) of ``vi``'s value after the event in ``self.new_values`` (an array
        of them for an array variable)."""
        assert self.new_values is not None
        if vi not in self.new_values:
            base = self.sym[vi]
            if isinstance(base, np.ndarray):
                arr = np.empty(base.shape, dtype=object)
                for idx in np.ndindex(base.shape):
                    arr[idx] = ca.SX.sym(f"new({base[idx].name()})")
                self.new_values[vi] = arr
            else:
                self.new_values[vi] = ca.SX.sym(f"new({self.variables[vi]['name']})")
        return self.new_values[vi]

    def _elements_of(self, values: dict[int, Any]) -> dict[tuple[int, int], Any]:
        """{variable: symbol or array} -> {(variable, element): symbol} (row-major)."""
        return {(vi, k): e for vi, v in values.items() for k, e in enumerate(self._elements(v))}

    def _element_name(self, key: tuple[int, int]) -> str:
        return self._elements(self.sym[key[0]])[key[1]].name()

    def _held(self, key: tuple[int, int]) -> Any:
        return ca.SX(self._elements(self.sym[key[0]])[key[1]])

    @contextmanager
    def _tick_evaluation(self) -> Iterator[None]:
        """Evaluate as an equation of a clock partition: clocked variables as their values
        after the tick (``self.tick_values``), previous(v) as the held value."""
        self.new_values = self.tick_values
        self.in_partition = True
        try:
            yield
        finally:
            self.new_values = None
            self.in_partition = False

    def _fires(self, cond: Any) -> Any:
        """True at the event where ``cond`` (of switches) becomes true: the firing of a
        when-clause or a clock tick, as rcs_event decides it."""
        if isinstance(cond, _AnyRise):
            out = self._fires(cond.parts[0])
            for p in cond.parts[1:]:
                out = ca.logic_or(out, self._fires(p))
            return out
        cond = ca.SX(cond)
        return ca.logic_and(cond, ca.logic_not(ca.SX(self._pre_of(cond))))

    def _reinit(self, state: int, cond: Any, value: Any, text: str) -> Reinit:
        """The update of held state ``state`` to ``value`` where ``cond`` fires."""
        if isinstance(cond, _AnyRise):
            return Reinit(state, cond.level(), ca.SX(value), text, fires=self._fires(cond))
        return Reinit(state, ca.SX(cond), value, text)

    def _partition_equation(self, node: int, where: str, target: int | None = None
                            ) -> tuple[int, list[Any], dict[tuple[int, int], Any]]:
        """An equation of a clock partition (``y = previous(y) + T*u``, ``u = sample(x, c)``):
        its residual with the clocked variables as their values after the tick (``new(v)``
        symbols) and ``previous(v)`` as the held value; returns (clock, residual, new).
        ``node`` is the residual, or with ``target`` the value of ``target = value``; an
        array equation gives one residual per element. Keys of ``new`` are (variable,
        element)."""
        with self._tick_evaluation():
            r = self._update_value(node, arrays=True)
            if target is not None:
                r = self._new_value_sym(target) - r
        # the left limit at the tick (relations before the event)
        rows = [ca.SX(self._pre_of(ca.SX(e))) for e in self._elements(r)]
        new = {key: sym for key, sym in self._elements_of(self.tick_values).items()
               if any(ca.depends_on(row, sym) for row in rows)}
        clocks = {self.clock_of.get(key[0]) for key in new}
        if None in clocks or not new:
            names = sorted({self.variables[key[0]]["name"] for key in new
                            if key[0] not in self.clock_of})
            raise self.refuse(
                "a discrete equation outside when and outside a clock partition"
                + (f" (of {', '.join(names)})" if names else ""), where)
        if len(clocks) > 1:
            raise self.refuse("an equation relating variables of different clocks (use "
                              "sample/hold between them)", where)
        return clocks.pop(), rows, new

    def _clock_transfer(self, i: int, body: dict) -> Any:
        """subSample/superSample/shiftSample(u, ...) in a clocked equation: a placeholder for
        u's value, resolved once u's partition is solved (see _clock_partitions)."""
        kind = body.get("kind")
        k = next(iter(kind)) if isinstance(kind, dict) else str(kind)
        what = {"sub_sample": "subSample", "super_sample": "superSample",
                "shift_sample": "shiftSample", "back_sample": "backSample"}.get(k, k)
        if not self.in_partition:
            return self._refuse_node(f"{what}() outside a clocked equation", i)
        if k not in ("sub_sample", "super_sample", "shift_sample"):
            # backSample: before u's first tick the value is y's start value, not u's
            return self._refuse_node(f"{what}()", i)
        transfers = self.transfers
        if i not in transfers:
            shape = np.shape(self.ev(body["source"], _Ctx()))  # a vector signal: one each
            name = f"_transfer{len(transfers) + 1}"
            if shape:
                ph: Any = np.empty(shape, dtype=object)
                for idx in np.ndindex(shape):
                    ph[idx] = ca.SX.sym(f"{name}[{','.join(str(k + 1) for k in idx)}]")
            else:
                ph = ca.SX.sym(name)
            transfers[i] = (ph, body["source"], int(body["source_clock"]), what)
        return transfers[i][0]

    def _clock_partitions(self, partitions: dict[int, list[_PartitionEq]],
                          index: dict[str, int]) -> list[Reinit]:
        """Solve the clock partitions, each after those it reads through subSample,
        superSample or shiftSample. Such a value is the source variable's new value when
        the source clock ticks at the same instant (subSample: always; superSample: at
        every factor-th tick) and its held value otherwise."""
        transfers = self.transfers
        solved: dict[int, dict[tuple[int, int], Any]] = {}
        out: list[Reinit] = []
        remaining = dict(partitions)
        while remaining:
            for clock, eqs in remaining.items():
                used = [t for t in transfers.values()
                        if any(ca.depends_on(row, ph) for rows, _, _, _ in eqs for row in rows
                               for ph in self._elements(t[0]))]
                if any(src == clock for _, _, src, _ in used):
                    raise self.refuse("a clock transfer (subSample, superSample, shiftSample) "
                                      "within one clock partition", eqs[0][2])
                if all(src in solved for _, _, src, _ in used):
                    break
            else:
                raise self.refuse("clock partitions that read each other through subSample, "
                                  "superSample or shiftSample (a cycle)",
                                  next(iter(remaining.values()))[0][2])
            del remaining[clock]
            if used:
                syms, vals = [], []
                for ph, node, src, what in used:
                    syms += self._elements(ph)
                    vals += self._elements(self._transfer_value(node, src, solved[src], what))
                sv, vv = ca.vertcat(*syms), ca.vertcat(*[ca.SX(v) for v in vals])
                eqs = [([ca.substitute(row, sv, vv) for row in rows], new, w, t)
                       for rows, new, w, t in eqs]
            reinits, solution = self._partition_updates(clock, eqs, index)
            solved[clock] = solution
            out.extend(reinits)
            # the value after an event, for when-equations that read a clocked variable
            fires = self._fires(self._clock_switch(clock))
            for key, value in solution.items():
                self.after_event[key] = ca.if_else(fires, value, self._held(key))
        return out

    def _transfer_value(self, node: int, src: int, solution: dict[tuple[int, int], Any],
                        what: str) -> Any:
        """The value that a clock transfer reads from partition ``src``: new if ``src``
        ticks at this event, else held (elementwise for a vector)."""
        with self._tick_evaluation():
            value = self._update_value(node, arrays=True)
        fires = self._fires(self._clock_switch(src))
        allnew = self._elements_of(self.tick_values)

        def one(e: Any) -> Any:
            expr = ca.SX(e)
            news = {key: sym for key, sym in allnew.items() if ca.depends_on(expr, sym)}
            foreign = sorted({self.variables[key[0]]["name"] for key in news
                              if key not in solution})
            if foreign:
                raise self.refuse(f"{what}() of variables of another clock "
                                  f"({', '.join(foreign)})", self.where_node(node))
            if not news:
                return expr
            syms = ca.vertcat(*news.values())
            new_value = ca.substitute(expr, syms, ca.vertcat(*[solution[k] for k in news]))
            held = ca.substitute(expr, syms, ca.vertcat(*[self._held(k) for k in news]))
            return ca.if_else(fires, new_value, held)

        if isinstance(value, np.ndarray):
            return np.vectorize(one, otypes=[object])(value)
        return one(value)

    def _partition_updates(self, clock: int, eqs: list[_PartitionEq],
                           index: dict[str, int]
                           ) -> tuple[list[Reinit], dict[tuple[int, int], Any]]:
        """The equations of one clock partition, solved at each tick: every equation must
        determine one clocked variable explicitly (sorted; an algebraic loop between clocked
        variables is refused). The values after the tick are updates of the held states at
        the tick event (all from the values before the tick), with previous(v) the held
        value of v."""
        unknowns: dict[tuple[int, int], Any] = {}
        for _, new, _, _ in eqs:
            unknowns.update(new)
        pending = [(row, where, text) for rows, _, where, text in eqs for row in rows]
        if len(unknowns) != len(pending):
            names = ", ".join(sorted(self._element_name(k) for k in unknowns))
            raise self.refuse(f"a clock partition with {len(pending)} equations for "
                              f"{len(unknowns)} clocked variables ({names})", eqs[0][2])
        syms = unknowns  # each solved value is in the pre-tick values only: the solved
        solved: dict[tuple[int, int], Any] = {}  # ones are substituted into the pending
        texts: dict[tuple[int, int], str] = {}  # equations
        while pending:
            for k, (r, where, text) in enumerate(pending):
                open_ = [vi for vi, sym in syms.items()
                         if vi not in solved and ca.depends_on(r, sym)]
                if len(open_) != 1:
                    continue
                (vi,) = open_
                tgt = syms[vi]
                value = _solve_for(r, tgt)
                if value is None:
                    raise self.refuse(f"a clocked equation that is not explicit in "
                                      f"'{self._element_name(vi)}'", where)
                solved[vi] = value
                texts[vi] = text
                rest = []
                for r2, w2, t2 in pending[:k] + pending[k + 1:]:
                    rest.append((ca.substitute(r2, tgt, solved[vi]), w2, t2))
                pending = rest
                break
            else:
                names = ", ".join(sorted(self._element_name(k) for k in syms if k not in solved))
                raise self.refuse(f"an algebraic loop between the clocked variables {names}",
                                  pending[0][1])
        tick = self._clock_switch(clock)
        # continuous-time values enter a clocked partition only through sample(), whose
        # value is the left limit at the tick (also where other variables use it)
        return [
            Reinit(index[self._element_name(key)], ca.SX(tick), value,
                   f"at each tick of clock {clock + 1}: {texts[key]}", left_limit=True)
            for key, value in solved.items()
        ], solved

    def _pre_of(self, expr: Any) -> Any:
        """``expr`` (of relation switches) with every switch replaced by its pre value."""
        sws = [x.sym for x in self.switches]
        if not sws or _is_num(expr):
            return expr
        for x in self.switches:
            if x.name not in self.sw_pre:
                self.sw_pre[x.name] = ca.SX.sym(f"pre({x.name})")
        pres = [self.sw_pre[x.name] for x in self.switches]
        return ca.substitute(ca.SX(expr), ca.vertcat(*sws), ca.vertcat(*pres))

    def _discrete_cond(self, node: int) -> Any:
        """A Boolean when-condition such as edge(b), change(b), b and not pre(b), where b
        is defined by relations (b = x > 0.5): in terms of the switches and their pre values.
        """
        where = self.where_node(node)
        saved = self.memo
        self.memo = {}
        self.in_equations = True
        self.cond_mode = True
        try:
            val = self.ev(node)
        finally:
            self.memo = saved
            self.in_equations = False
            self.cond_mode = False
        if _is_num(val) or ca.SX(val).is_constant():
            raise self.refuse("a when-condition that is constant", where)
        state_like = {x.name for x in self.switches} | {p.name() for p in self.sw_pre.values()}
        bad = [x.name() for x in ca.symvar(ca.SX(val))
               if x.name() in self.varying and x.name() not in state_like]
        latched = sorted(n for n in bad
                         if n in {self.variables[vi]["name"] for vi in self.pre_defined})
        if latched:
            raise self.refuse(
                f"a when-condition on '{latched[0]}', which is defined through its own pre() "
                "(a Boolean/Integer state machine)", where)
        if bad:
            raise self.refuse(
                f"a when-condition on {', '.join(sorted(bad))} (only relations, and Boolean "
                "variables defined by relations, can trigger events)", where)
        return val

    def _reinits(self, states: list[Scalar]) -> list[Reinit]:
        out: list[Reinit] = []
        index = {s.name: k for k, s in enumerate(states)}
        for act in self.st["event_actions"]:
            kind = act.get("kind")
            if not (isinstance(kind, dict) and "reinitialize" in kind):
                continue
            body = kind["reinitialize"]
            var = self.variables[body["state"]]
            if var["role"] != "state" or self.dims(var["value_type"]):
                raise self.refuse(f"reinit of '{var['name']}' (not a scalar state)",
                                  self.where_node(body["value"]))
            trig = self._event_cond(act["trigger"])
            guard = self._event_cond(act["guard"]) if act.get("guard") != act["trigger"] else True
            if isinstance(trig, _AnyRise) and guard is not True:
                raise self.refuse("a guarded when-condition vector",
                                  self.where_node(body["value"]))
            cond = trig if isinstance(trig, _AnyRise) else self._and(trig, guard)
            if _is_num(cond):
                raise self.refuse("a when-condition that is constant",
                                  self.where_node(body["value"]))
            self.in_reinit = True
            try:
                value = self.ev(body["value"], _Ctx())
            finally:
                self.in_reinit = False
            if isinstance(value, np.ndarray):
                raise self.refuse("reinit with an array value", self.where_node(body["value"]))
            text = (f"when {self._cond_text(act['trigger'])} then "
                    f"reinit({var['name']}, {self._text(body['value'])})")
            out.append(self._reinit(index[var["name"]], cond, ca.SX(value), text))
        return out

    def _cond_text(self, c: int, negate: bool = False) -> str:
        node = self.st["conditions"][c]["node"]
        if node == "always":
            return "false" if negate else "true"
        if not isinstance(node, dict):
            return f"not {node}()" if negate else f"{node}()"
        (k, v), = node.items()
        if negate and k == "not":
            return self._cond_text(v)
        if k == "relation":
            text = self._text(self.st["relations"][v]["relation"]["expression"])
        elif k == "discrete":
            text = self._text(v)
        elif k == "not":
            text = f"not {self._cond_text(v)}"
        elif k in ("and", "or"):
            text = f"({self._cond_text(v['lhs'])} {k} {self._cond_text(v['rhs'])})"
        else:
            text = k
        return f"not {text}" if negate else text

    def _message(self, i: int, ctx: _Ctx | None = None) -> str:
        """Static text of an assert message: string literals joined by ``+``, and
        ``String(x, ...)`` shown as ``{x}`` (the expression's text, not its value: the
        runtime reports messages as fixed text)."""
        (kind, body), = self.nodes[i].items()
        if kind == "literal" and "string" in body:
            return str(body["string"])
        if kind == "binary" and body.get("operator") == "add":
            return self._message(body["lhs"], ctx) + self._message(body["rhs"], ctx)
        if kind == "string_conversion":
            return "{" + self._text(body["value"]) + "}"
        val = self.ev(i, ctx)
        return val if isinstance(val, str) else "assertion"

    def _asserts(self) -> tuple[list[Assertion], list[tuple[str, Any]]]:
        out: list[Assertion] = []
        rows: list[tuple[str, Any]] = []
        for act in self.st["event_actions"]:
            kind = act.get("kind")
            if not isinstance(kind, dict):
                raise self.refuse(f"event action {kind!r}", self.name)
            (k, body), = kind.items()
            if k == "reinitialize":
                continue  # see _reinits
            if k == "assert":
                ok = self._not(self._cond(act["guard"]))
                cond_text = self._cond_text(act["guard"], negate=True)
                level = 0
            elif k == "warning":
                ok = self.ev(body["condition"])
                cond_text = self._text(body["condition"])
                level = 1
            else:
                raise self.refuse(f"event action '{k}' (when/reinit/terminate)", self.name)
            msg = self._message(body["message"]) if body.get("message") is not None else "assert"
            name = f"_assert{len(out) + 1}"
            if isinstance(ok, (bool, np.bool_)):
                ok = float(ok)
            rows.append((name, ok))
            out.append(Assertion(name, cond_text, msg, level))
        seen: set[tuple[str, str]] = set()
        for ok, cond_text, msg, level in self.fn_asserts:
            key = (str(ok), msg)
            if key in seen:  # the same call evaluated twice (e.g. a binding read twice)
                continue
            seen.add(key)
            name = f"_assert{len(out) + 1}"
            rows.append((name, float(ok) if _is_num(ok) else ok))
            out.append(Assertion(name, cond_text, msg, level))
        return out, rows


def _first_span(obj: Any) -> dict | None:
    """The first source span found in a (nested) DAE JSON object, or None."""
    if isinstance(obj, dict):
        if isinstance(obj.get("span"), dict):
            return obj["span"]
        items = obj.values()
    elif isinstance(obj, list):
        items = obj
    else:
        return None
    for item in items:
        span = _first_span(item)
        if span is not None:
            return span
    return None


def build_flat_model(
    paths: list[Path], model_name: str, cache: Path, lib_roots: list[Path] | None = None
) -> FlatModel:
    """Flatten ``model_name`` with rumoca and convert it into a :class:`FlatModel`.

    ``lib_roots``: roots of the libraries found on the library path (``library.py``).
    """
    dae = export_dae(paths, model_name, cache, lib_roots)
    conv = Converter(dae, model_name)
    try:
        fm = conv.convert()
    except (BuildError, StructuralError):
        raise
    search = [*(lib_roots or [])]
    fm.experiment = _experiment_from_source(paths, model_name, search)
    fm.description = _class_description(paths, model_name, search)
    return fm


def _experiment_from_source(
    paths: list[Path], model_name: str, lib_roots: list[Path] | None = None
) -> dict[str, float]:
    """The experiment annotation of the class (not in the DAE export), from the source text."""
    cls = _class_text(paths, model_name, lib_roots)
    out: dict[str, float] = {}
    if cls is None:
        return out
    own = _own_text(cls)
    m = re.search(r"\bexperiment\s*\(([^)]*)\)", own)
    if m:
        for key, val in re.findall(r"(\w+)\s*=\s*([-+0-9.eE]+)", m.group(1)):
            try:
                out[key] = float(val)
            except ValueError:
                continue
    return out


_NESTED_HEAD = re.compile(
    r"\b(?:model|block|class|package|connector|record|function|type|operator)\s+([A-Za-z_]\w*)\b"
)


def _own_text(cls: str) -> str:
    """The class text (from ``_class_text``) with comments, strings and nested class
    definitions blanked: what is left are the class's own elements and annotations, so an
    ``experiment(...)`` of a nested example class or inside a documentation string is not
    taken for the class's own."""
    from .conformance import _blank

    text = _blank(cls)
    pos = 0
    while True:
        m = _NESTED_HEAD.search(text, pos)
        if m is None:
            return text
        rest = text[m.end() :]
        if rest.lstrip().startswith("="):  # short class definition: up to its ';'
            stop = text.find(";", m.end())
        else:
            end = re.compile(rf"\bend\s+{re.escape(m.group(1))}\s*;").search(text, m.end())
            stop = end.end() if end else -1
        if stop < 0:
            return text
        text = text[: m.start()] + re.sub(r"[^\n]", " ", text[m.start() : stop]) + text[stop:]
        pos = stop


def _class_description(
    paths: list[Path], model_name: str, lib_roots: list[Path] | None = None
) -> str:
    cls = _class_text(paths, model_name, lib_roots)
    if cls is None:
        return ""
    m = re.match(r"[^\"\n;]*?\b\w+\s*\"((?:[^\"\\]|\\.)*)\"", cls)
    return m.group(1) if m else ""


def _class_text(
    paths: list[Path], model_name: str, lib_roots: list[Path] | None = None
) -> str | None:
    """Text of the class (after its name), from the file the class maps to (spec 13.4)
    where there is one, else from the first source file declaring a class of that name."""
    from .library import class_file

    short = model_name.split(".")[-1]
    pat = re.compile(
        rf"(?:^|\n)\s*(?:partial\s+|encapsulated\s+)*(?:model|block|class)\s+{re.escape(short)}\b"
        rf"(.*?)\n\s*end\s+{re.escape(short)}\s*;",
        re.S,
    )
    roots = [p for p in paths if p.is_dir()] + list(lib_roots or [])
    mapped = class_file(model_name, roots)
    candidates = [mapped] if mapped is not None else []
    for f in candidates + wa.source_files(paths):
        m = pat.search(f.read_text(encoding="utf-8", errors="replace"))
        if m:
            return short + m.group(1)
    return None
