"""Front end: Modelica sources -> flat, scalar, symbolic DAE (CasADi SX).

Pipeline: parse every .mo file (syntax errors name file and line) -> pymoca
workarounds -> pymoca flattening -> unrolling of for-equations and extraction
of relations into event switches -> pymoca's CasADi generator (MX) ->
scalarisation into SX with one symbol per scalar variable.

Event handling: every relation ``a < b`` (also ``<=, >, >=``) that appears in
the condition of an if-expression or if-equation and depends on time-varying
variables is replaced by a *switch* ``_sw<k>`` (an input of the flat model,
0 or 1) and an *indicator* variable ``_zc<k> = a - b`` (an algebraic
variable). The runtime holds the switch constant while integrating and flips
it at the located zero crossing of the indicator, so discontinuities (dead
bands, saturations) do not degrade the accuracy of the integrator.
"""

from __future__ import annotations

import contextlib
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np
from pymoca import ast
from pymoca.backends.casadi.generator import Generator, GeneratorWalker, _merge_default_options
from pymoca.tree import flatten

from . import pymoca_workarounds as wa
from .errors import BuildError, UnsupportedModelicaError

RELATIONS = {">": 0, ">=": 1, "<": 2, "<=": 3}  # runtime codes: relation is "g <op> 0"


@dataclass
class Scalar:
    """One scalar variable of the flat model."""

    name: str
    kind: str  # state | alg | input | param | calc | switch
    type: str = "Real"  # Real | Integer | Boolean
    sym: Any = None  # ca.SX scalar
    unit: str | None = None
    display_unit: str | None = None
    description: str = ""
    start: Any = None  # float, or SX expression of parameters, or None
    fixed: bool | None = None
    min: float | None = None
    max: float | None = None
    nominal: float | None = None
    output: bool = False
    protected: bool = False
    value: Any = None  # parameter binding: float or SX expression of parameters
    structural: bool = False  # parameter consumed at build time (dimensions, for ranges)


@dataclass
class Relation:
    """A relation turned into an event switch."""

    text: str
    kind: int  # RELATIONS code
    indicator: str  # name of the algebraic variable holding lhs - rhs
    switch: str  # name of the switch input
    initial_edge: bool = False  # false before initialization (sample(): ticks at its start)
    #: a phase of the simulation run rather than a relation of the model's variables; the
    #: runtime holds the indicator. 1: initial() (+1 before and during the initialization,
    #: -1 after it: its switch flips in an event at the start time); 2: terminal() (-1
    #: until fmi2Terminate, which flips it in a last event)
    phase: int = 0


@dataclass
class Assertion:
    """A Modelica ``assert(condition, message, level)`` turned into a checked variable."""

    variable: str  # algebraic variable holding the condition (>= 0.5 = true)
    condition: str
    message: str
    level: int  # 0 = error, 1 = warning


@dataclass
class Reinit:
    """``when condition then reinit(state, value)``: applied at the event where the
    condition (an SX expression of the relation switches) becomes true."""

    state: int  # index into FlatModel.states
    condition: Any  # SX of the switches (and parameters): 1 = true
    value: Any  # SX of x, w, u, p, pc, t (pre values at the event)
    text: str
    #: the value is a left limit (sample(u, clock)): relations and the algebraics that
    #: depend on them take their values from before the event (codegen)
    left_limit: bool = False
    #: fires whenever the condition holds at an event (not only when it becomes true):
    #: a Boolean defined through its own pre(), updated until event iteration settles
    level: bool = False
    #: the firing expression (of the switches and their pre values) when it is not the
    #: rising edge of ``condition``: ``when {a, b}`` fires where any element rises
    fires: Any = None


@dataclass
class FlatModel:
    """A flat, scalarised DAE ``0 = residual(dx, w, x, u, p, pc, t, sw)``."""

    name: str
    description: str
    states: list[Scalar]
    derivatives: list[Any]  # SX symbols of der(x), same order as states
    algebraics: list[Scalar]
    inputs: list[Scalar]
    parameters: list[Scalar]  # independent (numeric bindings)
    calculated: list[Scalar]  # bound to expressions of other parameters
    switches: list[Scalar]
    relations: list[Relation]
    time: Any
    residual: Any  # SX column
    residual_text: list[str]  # description of each residual equation (for errors)
    initial_residual: Any
    initial_text: list[str]
    source_files: list[str] = field(default_factory=list)
    experiment: dict[str, float] = field(default_factory=dict)
    asserts: list[Assertion] = field(default_factory=list)
    reinits: list[Reinit] = field(default_factory=list)
    switch_pre: list[Any] = field(default_factory=list)  # SX of pre(switch) used by reinits
    lookups: Any = None  # compiler.lookup.Lookups: O(1) table-lookup placeholders, or None


# --------------------------------------------------------------------------- source loading


def load_tree(paths: list[Path]) -> tuple[ast.Tree, list[Path]]:
    """Parse all .mo files under ``paths`` and merge them into one tree."""
    files = wa.source_files(paths)
    if not files:
        raise BuildError(f"no Modelica (.mo) files found in {', '.join(map(str, paths))}")
    tree: ast.Tree | None = None
    for file in files:
        parsed = wa.parse_modelica(file.read_text(encoding="utf-8"), str(file))
        if tree is None:
            tree = parsed
        else:
            tree.extend(parsed)
    assert tree is not None
    tree.update_parent_refs()
    return tree, files


# --------------------------------------------------------------------------- flat-tree passes


def _int_value(node: Any, flat: ast.Class, what: str) -> int:
    if isinstance(node, ast.Primary) and isinstance(node.value, (int, float)):
        return int(node.value)
    if isinstance(node, ast.ComponentRef) and node.name in flat.symbols and not node.child:
        return _int_value(flat.symbols[node.name].value, flat, what)
    if isinstance(node, ast.Expression) and isinstance(node.operator, str):
        vals = [_int_value(o, flat, what) for o in node.operands]
        op = node.operator
        if op == "+":
            return sum(vals) if len(vals) > 1 else vals[0]
        if op == "-":
            return vals[0] - vals[1] if len(vals) == 2 else -vals[0]
        if op == "*":
            return vals[0] * vals[1]
        if op == "div":
            return int(vals[0] / vals[1])
    raise UnsupportedModelicaError(
        f"{what}: cannot evaluate '{node!r}' to an integer at build time "
        "(for-ranges and array sizes must be literal or parameter integers)"
    )


def _fold_integer_indices(node: Any) -> Any:
    """Fold integer arithmetic in subscripts after for-index substitution."""
    for item in wa.walk(node):
        if isinstance(item, ast.ComponentRef):
            for row in item.indices:
                for k, sub in enumerate(row):
                    if isinstance(sub, ast.Expression):
                        with contextlib.suppress(ValueError):
                            row[k] = ast.Primary(value=_fold_const(sub))
    return node


def _fold_const(node: Any) -> int:
    if isinstance(node, ast.Primary) and isinstance(node.value, int):
        return node.value
    if isinstance(node, ast.Expression) and isinstance(node.operator, str):
        vals = [_fold_const(o) for o in node.operands]
        if node.operator == "+":
            return sum(vals) if len(vals) > 1 else vals[0]
        if node.operator == "-":
            return vals[0] - vals[1] if len(vals) == 2 else -vals[0]
        if node.operator == "*":
            return vals[0] * vals[1]
    raise ValueError


def _unroll(equations: list, flat: ast.Class, where: str) -> list:
    """Replace for-equations by their unrolled bodies (index substituted, subscripts folded)."""
    out: list = []
    for eq in equations:
        if isinstance(eq, ast.ForEquation):
            if len(eq.indices) != 1:
                raise UnsupportedModelicaError(f"{where}: for-equation with several iterators")
            index = eq.indices[0]
            rng = index.expression
            if not isinstance(rng, ast.Slice):
                raise UnsupportedModelicaError(
                    f"{where}: for {index.name} in ... needs a range a:b (or a:s:b)"
                )
            start = _int_value(rng.start, flat, where)
            step = _int_value(rng.step, flat, where)
            stop = _int_value(rng.stop, flat, where)
            body: list = []
            for k in range(start, stop + 1, step):
                for sub in eq.equations:
                    body.append(
                        _fold_integer_indices(
                            wa._substitute_index(sub, index.name, ast.Primary(value=k))
                        )
                    )
            out.extend(_unroll(body, flat, where))
        elif isinstance(eq, ast.IfEquation):
            eq.blocks = [_unroll(block, flat, where) for block in eq.blocks]
            out.append(eq)
        else:
            out.append(eq)
    return out


def _is_time_varying(node: Any, flat: ast.Class) -> bool:
    for item in wa.walk(node):
        if isinstance(item, ast.ComponentRef) and item.name:
            if item.name == "time":
                return True
            sym = flat.symbols.get(item.name)
            if sym is not None and not ({"parameter", "constant"} & set(sym.prefixes)):
                return True
    return False


def _expr_text(node: Any) -> str:
    if isinstance(node, ast.Primary):
        return repr(node.value)
    if isinstance(node, ast.ComponentRef):
        text = node.name
        subs = [s for row in node.indices for s in row if s is not None]
        if subs:
            text += "[" + ",".join(_expr_text(s) for s in subs) + "]"
        if node.child:
            text += "." + _expr_text(node.child[0])
        return text
    if isinstance(node, ast.Expression):
        op = node.operator.name if isinstance(node.operator, ast.ComponentRef) else node.operator
        ops = [_expr_text(o) for o in node.operands]
        if (
            op in ("+", "-", "*", "/", "^", "<", "<=", ">", ">=", "==", "<>", "and", "or")
            and len(ops) == 2
        ):
            return f"({ops[0]} {op} {ops[1]})"
        if op == "-" and len(ops) == 1:
            return f"(-{ops[0]})"
        return f"{op}({', '.join(ops)})"
    return type(node).__name__


def _extract_asserts(flat: ast.Class, where: str) -> list[Assertion]:
    """Replace ``assert(cond, msg[, level])`` equations by ``_assert<k> = cond``.

    pymoca's CasADi generator cannot translate assert(); the runtime checks the variable
    instead (after initialization and after every communication step).
    """
    asserts: list[Assertion] = []
    kept: list = []
    for eq in flat.equations:
        if not (isinstance(eq, ast.Function) and eq.name == "assert"):
            kept.append(eq)
            continue
        args = list(eq.arguments)
        if len(args) < 2:
            raise UnsupportedModelicaError(f"{where}: assert() needs a condition and a message")
        cond, msg = args[0], args[1]
        message = (
            msg.value
            if isinstance(msg, ast.Primary) and isinstance(msg.value, str)
            else (f"assert message {_expr_text(msg)}")
        )
        level = 0
        if len(args) > 2 and "warning" in _expr_text(args[2]).lower():
            level = 1
        name = f"_assert{len(asserts) + 1}"
        sym = ast.Symbol(
            name=name,
            type=ast.ComponentRef(name="Real"),
            comment=f"assert: {message}",
            visibility=ast.Visibility.PROTECTED,
        )
        sym.order = len(flat.symbols)
        flat.symbols[name] = sym
        kept.append(ast.Equation(left=ast.ComponentRef(name=name), right=cond))
        asserts.append(Assertion(name, _expr_text(cond), message, level))
    flat.equations = kept
    return asserts


class _RelationExtractor:
    def __init__(self, flat: ast.Class) -> None:
        self.flat = flat
        self.relations: list[Relation] = []
        self.indicator_equations: list[ast.Equation] = []

    def _new_symbol(self, name: str, comment: str, prefixes: list[str]) -> None:
        sym = ast.Symbol(
            name=name,
            type=ast.ComponentRef(name="Real"),
            prefixes=prefixes,
            comment=comment,
            visibility=ast.Visibility.PROTECTED,
        )
        sym.order = len(self.flat.symbols)
        self.flat.symbols[name] = sym

    def rewrite_condition(self, node: Any) -> Any:
        if isinstance(node, ast.Expression):
            op = node.operator if isinstance(node.operator, str) else None
            if op in RELATIONS and len(node.operands) == 2 and _is_time_varying(node, self.flat):
                k = len(self.relations) + 1
                indicator, switch = f"_zc{k}", f"_sw{k}"
                text = _expr_text(node)
                self._new_symbol(indicator, f"event indicator of {text}", [])
                self._new_symbol(switch, f"event switch of {text}", ["input"])
                self.indicator_equations.append(
                    ast.Equation(
                        left=ast.ComponentRef(name=indicator),
                        right=ast.Expression(operator="-", operands=list(node.operands)),
                    )
                )
                self.relations.append(Relation(text, RELATIONS[op], indicator, switch))
                return ast.ComponentRef(name=switch)
            node.operands = [self.rewrite_condition(o) for o in node.operands]
        return node

    def visit(self, node: Any) -> None:
        for item in list(wa.walk(node)):
            if isinstance(item, (ast.IfExpression, ast.IfEquation)):
                item.conditions = [self.rewrite_condition(c) for c in item.conditions]


# --------------------------------------------------------------------------- flattening


def flatten_model(
    tree: ast.Tree, model_name: str
) -> tuple[ast.Tree, ast.Class, list[Relation], dict[str, float]]:
    wa.check_modifier_scope(tree, model_name=model_name)
    wa.rewrite_reductions(tree)
    causality = wa.top_level_causality(tree, model_name)
    descriptions = wa.declared_descriptions(tree, model_name)
    dimensions = wa.declared_dimensions(tree, model_name)
    original = wa._find_class(tree, model_name)
    if original is None:
        raise BuildError(
            f"model '{model_name}' not found in the Modelica sources "
            "(expected a fully qualified class name, e.g. RailCoSim.Examples.DrivenShaft)"
        )
    experiment = _experiment(original)
    description = original.comment or ""
    try:
        flat_tree = flatten(tree, ast.ComponentRef.from_string(model_name))
    except BuildError:
        raise
    except Exception as exc:  # pymoca raises many exception types
        raise BuildError(f"model '{model_name}': flattening failed: {exc}") from exc
    wa.sanitize_function_names(flat_tree)
    flat = flat_tree.classes[model_name]
    wa.rename_builtins(flat)
    for cls in flat_tree.classes.values():
        if cls.type == "function":
            for node in wa.walk(cls.statements):
                if isinstance(node, ast.Expression) and node.operator in wa.BUILTIN_NAMES:
                    node.operator = wa.BUILTIN_NAMES[node.operator]
    wa.restore_causality(flat, causality)
    wa.restore_dimensions(flat, dimensions)
    where = f"model '{model_name}'"
    flat.equations = _unroll(flat.equations, flat, where)
    flat.initial_equations = _unroll(flat.initial_equations, flat, where)
    wa.expand_component_arrays(flat)
    asserts = _extract_asserts(flat, where)
    wa.restore_descriptions(flat, descriptions)
    extractor = _RelationExtractor(flat)
    extractor.visit(flat.equations)
    flat.equations.extend(extractor.indicator_equations)
    # relations in initial equations are evaluated directly (no events at initialization)
    for item in wa.walk(flat.equations):
        if isinstance(item, ast.Expression) and item.operator in (
            "pre",
            "edge",
            "change",
            "reinit",
            "sample",
        ):
            raise UnsupportedModelicaError(
                f"{where}: operator '{item.operator}' (discrete-time) is not supported by the "
                "embedded compiler (continuous models only)"
            )
    flat.comment = description
    flat._railcosim_asserts = asserts
    return flat_tree, flat, extractor.relations, experiment


# --------------------------------------------------------------------------- scalarisation


def _flat_attr(sym: ast.Symbol | None, attr: str) -> Any:
    if sym is None:
        return None
    node = getattr(sym, attr, None)
    if isinstance(node, ast.Primary):
        return node.value
    return None


def _element_names(name: str, shape: tuple[int, int], dims: int) -> list[str]:
    rows, cols = shape
    if rows * cols == 1 and dims == 0:
        return [name]
    if cols == 1 or dims == 1:
        return [f"{name}[{i + 1}]" for i in range(rows * cols)]
    # CasADi is column-major; Modelica names are [row,col]
    return [f"{name}[{i + 1},{j + 1}]" for j in range(cols) for i in range(rows)]


def _ndims(sym: ast.Symbol | None) -> int:
    if sym is None:
        return 0
    return sum(
        1
        for row in sym.dimensions
        for d in row
        if not (isinstance(d, ast.Primary) and d.value is None)
    )


def build_flat_model(paths: list[Path], model_name: str) -> FlatModel:
    """Parse, flatten and scalarise ``model_name`` from the Modelica files under ``paths``."""
    tree, files = load_tree(paths)
    flat_tree, flat, relations, experiment = flatten_model(tree, model_name)
    for eq in wa.walk(flat.equations):
        if isinstance(eq, ast.WhenEquation):
            raise UnsupportedModelicaError(
                f"model '{model_name}': when-equations are not supported by the embedded compiler"
            )
    options = _merge_default_options({})
    gen = Generator(flat_tree, model_name, options)
    try:
        GeneratorWalker().walk(gen, flat_tree)
    except BuildError:
        raise
    except KeyError as exc:
        name = exc.args[0] if exc.args else None
        if not isinstance(name, str) or name in flat.symbols:
            raise BuildError(f"model '{model_name}': symbolic translation failed: {exc!r}"
                             f"{_DEBUG_HINT}") from exc
        raise _undeclared(model_name, name, files) from exc
    except Exception as exc:
        m = re.fullmatch(r"Unknown function ([\w.]+)", str(exc))
        if m:
            raise _undeclared(model_name, m.group(1), files, "function") from exc
        raise BuildError(f"model '{model_name}': symbolic translation failed: {exc!r}"
                         f"{_DEBUG_HINT}") from exc
    model = gen.model
    fm = _scalarise(model, flat, relations, model_name, files)
    fm.experiment = experiment
    fm.asserts = flat._railcosim_asserts
    return fm


_DEBUG_HINT = (
    " (a construct the embedded compiler does not handle, or a compiler bug; "
    "railcosim --debug build ... shows the traceback)"
)


def _undeclared(
    model_name: str, name: str, files: list[Path], kind: str = "variable"
) -> BuildError:
    """The error for a name used in an equation but declared nowhere (pymoca: KeyError)."""
    from .locate import class_at, locate_name

    found = locate_name(files, name)
    shown = ", ".join(map(str, files[:3])) + (", ..." if len(files) > 3 else "")
    where = f"{found[0]}:{found[1]}: " if found else f"{shown}: "
    cls = class_at(found[0], found[1]) if found else None
    in_class = f" in class '{cls}'" if cls else ""
    what = (
        "no function of that name is declared or imported"
        if kind == "function"
        else "no variable, parameter or constant of that name in the model or its base classes"
    )
    return BuildError(
        f"{where}model '{model_name}': {kind} '{name}' is used but not declared{in_class} "
        f"({what}); "
        "declare it or correct the name"
    )


def _scalarise(
    model, flat: ast.Class, relations: list[Relation], model_name: str, files
) -> FlatModel:
    switch_names = {r.switch for r in relations}
    groups = {
        "state": list(model.states),
        "alg": list(model.alg_states),
        "input": [v for v in model.inputs if v.symbol.name() not in switch_names],
        "switch": [v for v in model.inputs if v.symbol.name() in switch_names],
        "param": list(model.parameters) + list(model.constants),
    }
    # keep switch order = relation order
    order = {r.switch: k for k, r in enumerate(relations)}
    groups["switch"].sort(key=lambda v: order[v.symbol.name()])
    der_mx = [v.symbol for v in model.der_states]

    mx_all: list[Any] = []
    sx_all: list[Any] = []
    scalars: dict[str, list[Scalar]] = {k: [] for k in groups}
    der_sx: list[Any] = []

    def scal(var, kind: str) -> tuple[list[Scalar], Any]:
        mx = var.symbol
        name = mx.name()
        sym = flat.symbols.get(name)
        names = _element_names(name, mx.shape, _ndims(sym))
        sx = ca.SX.zeros(mx.shape)
        out = []
        for k, n in enumerate(names):
            s = ca.SX.sym(n)
            sx[np.unravel_index(k, mx.shape, order="F")] = s
            out.append(
                Scalar(
                    name=n,
                    kind=kind,
                    type={int: "Integer", bool: "Boolean"}.get(var.python_type, "Real"),
                    sym=s,
                    unit=_flat_attr(sym, "unit"),
                    display_unit=_flat_attr(sym, "displayUnit"),
                    description=(sym.comment if sym is not None else "") or "",
                    output="output" in (sym.prefixes if sym is not None else []),
                    protected=(sym is not None and sym.visibility == ast.Visibility.PROTECTED),
                )
            )
        mx_all.append(mx)
        sx_all.append(sx)
        return out, var

    raw: dict[str, list[tuple[list[Scalar], Any]]] = {k: [] for k in groups}
    for kind, variables in groups.items():
        for var in variables:
            raw[kind].append(scal(var, kind))
    for mx in der_mx:
        sx = ca.SX.zeros(mx.shape)
        for k in range(mx.numel()):
            s = ca.SX.sym(f"{mx.name()}[{k + 1}]" if mx.numel() > 1 else mx.name())
            sx[np.unravel_index(k, mx.shape, order="F")] = s
            der_sx.append(s)
        mx_all.append(mx)
        sx_all.append(sx)
    mx_all.append(model.time)
    time_sx = ca.SX.sym("time")
    sx_all.append(time_sx)

    def to_sx(expr: Any, n: int) -> list[Any]:
        """Evaluate a pymoca attribute (number, array, MX) into n SX scalars (or None)."""
        if expr is None:
            return [None] * n
        if isinstance(expr, ca.MX):
            if expr.is_constant():
                vals = np.array(ca.evalf(expr)).ravel(order="F")
            else:
                fn = ca.Function("attr", mx_all, [ca.vec(expr)], {"allow_free": True})
                res = fn.expand().call(sx_all)[0]
                return [res[i] for i in range(res.numel())] if res.numel() == n else [res[0]] * n
        else:
            vals = np.atleast_1d(np.asarray(expr, dtype=float)).ravel(order="F")
        if vals.size == 1:
            vals = np.repeat(vals, n)
        if vals.size != n:
            return [None] * n
        return [None if np.isnan(v) else float(v) for v in vals]

    for kind, items in raw.items():
        for elems, var in items:
            n = len(elems)
            default_start = type(var.start).__name__ == "_DefaultValue"
            starts = [None] * n if default_start else to_sx(var.start, n)
            values = to_sx(getattr(var, "value", None), n)
            mins, maxs, noms = to_sx(var.min, n), to_sx(var.max, n), to_sx(var.nominal, n)
            fixed = to_sx(
                float(bool(var.fixed)) if not isinstance(var.fixed, ca.MX) else var.fixed, n
            )
            for k, s in enumerate(elems):
                s.start = starts[k]
                s.value = values[k]
                s.fixed = bool(fixed[k]) if isinstance(fixed[k], float) else False
                s.min = mins[k] if isinstance(mins[k], float) and np.isfinite(mins[k]) else None
                s.max = maxs[k] if isinstance(maxs[k], float) and np.isfinite(maxs[k]) else None
                s.nominal = (
                    noms[k] if isinstance(noms[k], float) and noms[k] not in (0.0,) else None
                )
                scalars[kind].append(s)

    # Equations -> SX
    def residual(eqs: list[Any]) -> tuple[Any, list[str]]:
        if not eqs:
            return ca.SX(0, 1), []
        parts = [ca.vec(ca.MX(e)) for e in eqs]
        fn = ca.Function("res", mx_all, [ca.vertcat(*parts)], {"allow_free": True})
        if fn.has_free():
            raise BuildError(
                f"model '{model_name}': equations reference undeclared names: {fn.get_free()}"
            )
        res = fn.expand().call(sx_all)[0]
        texts = []
        for k, p in enumerate(parts):
            texts.extend([f"equation {k + 1}"] * p.numel())
        return res, texts

    res, texts = residual(model.equations)
    init_res, init_texts = residual(model.initial_equations)
    texts = _describe_equations(flat.equations, texts)

    # Parameters: independent if bound to a number (or unbound), calculated otherwise.
    independent, calculated = [], []
    for s in scalars["param"]:
        if s.value is None:
            s.value = s.start if isinstance(s.start, float) else 0.0
        (independent if isinstance(s.value, float) else calculated).append(s)
    for s in independent:
        if s.type == "Boolean":
            s.value = float(bool(s.value))

    return FlatModel(
        name=model_name,
        description=getattr(flat, "comment", "") or "",
        states=scalars["state"],
        derivatives=der_sx,
        algebraics=scalars["alg"],
        inputs=scalars["input"],
        parameters=independent,
        calculated=calculated,
        switches=scalars["switch"],
        relations=relations,
        time=time_sx,
        residual=res,
        residual_text=texts,
        initial_residual=init_res,
        initial_text=init_texts,
        source_files=[str(f) for f in files],
    )


def _describe_equations(equations: list, fallback: list[str]) -> list[str]:
    """Human-readable text of each scalar residual, best effort."""
    texts: list[str] = []
    for eq in equations:
        if isinstance(eq, ast.Equation):
            texts.append(f"{_expr_text(eq.left)} = {_expr_text(eq.right)}")
        else:
            texts.append(type(eq).__name__)
    if len(texts) == len(fallback):
        return texts
    return fallback


def _experiment(flat: ast.Class) -> dict[str, float]:
    ann = flat.annotation
    out: dict[str, float] = {}
    if ann is None:
        return out
    for arg in getattr(ann, "arguments", []):
        mod = arg.value
        if (
            isinstance(mod, ast.ElementModification)
            and getattr(mod.component, "name", "") == "experiment"
        ):
            for sub in mod.modifications:
                for a in getattr(sub, "arguments", []):
                    em = a.value
                    if isinstance(em, ast.ElementModification) and em.modifications:
                        val = em.modifications[0]
                        if isinstance(val, ast.Primary) and isinstance(val.value, (int, float)):
                            out[em.component.name] = float(val.value)
    return out
