"""Code generation: flat model -> CasADi functions -> C sources of the FMU.

The generated C follows ``runtime/CONTRACT.md``: ``model_data.h`` holds sizes,
names and start values; ``model_casadi.c`` holds the CasADi functions
``rcs_param``, ``rcs_start``, ``rcs_init``, ``rcs_ode`` and ``rcs_jvp``.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from . import index1
from .errors import StructuralError, UnsupportedModelicaError
from .frontend import FlatModel, Scalar

NEWTON_OPTIONS = {"abstol": 1e-12, "abstolStep": 1e-14, "max_iter": 60}
SOLVER_PARAMETERS = (
    (
        "_solver_tol",
        "Real",
        0.0,
        "relative and absolute tolerance of the internal integrator "
        "(0: the tolerance of fmi2SetupExperiment, else 1e-6)",
    ),
    (
        "_solver_method",
        "Integer",
        1,
        "internal integrator: 1 = adaptive Dormand-Prince 5(4) with event location, "
        "2 = fixed-step RK4",
    ),
    (
        "_solver_h",
        "Real",
        0.0,
        "fixed step of method 2; maximum internal step of method 1 (0 = no limit) [s]",
    ),
)


@dataclass
class Layout:
    """Slots of every Real-valued quantity in the runtime vector v[]."""

    states: list[Scalar]
    algebraics: list[Scalar]
    inputs: list[Scalar]
    parameters: list[Scalar]  # includes the solver parameters at the end
    calculated: list[Scalar]
    nx: int = 0
    nw: int = 0
    nu: int = 0
    np_: int = 0
    npc: int = 0
    integers: list[int] = field(default_factory=list)  # slots of Integer variables
    booleans: list[int] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.nx, self.nw, self.nu = len(self.states), len(self.algebraics), len(self.inputs)
        self.np_, self.npc = len(self.parameters), len(self.calculated)
        for slot, s in self.param_slots():
            if s.type == "Integer":
                self.integers.append(slot)
            elif s.type == "Boolean":
                self.booleans.append(slot)

    @property
    def off_dx(self) -> int:
        return self.nx

    @property
    def off_w(self) -> int:
        return 2 * self.nx

    @property
    def off_u(self) -> int:
        return self.off_w + self.nw

    @property
    def off_p(self) -> int:
        return self.off_u + self.nu

    @property
    def off_pc(self) -> int:
        return self.off_p + self.np_

    @property
    def nv(self) -> int:
        return self.off_pc + self.npc

    def param_slots(self):
        for k, s in enumerate(self.parameters):
            yield self.off_p + k, s
        for k, s in enumerate(self.calculated):
            yield self.off_pc + k, s

    def slot_of(self, name: str) -> int:
        for k, s in enumerate(self.states):
            if s.name == name:
                return k
        for k, s in enumerate(self.algebraics):
            if s.name == name:
                return self.off_w + k
        for k, s in enumerate(self.inputs):
            if s.name == name:
                return self.off_u + k
        for slot, s in self.param_slots():
            if s.name == name:
                return slot
        raise KeyError(name)


@dataclass
class Generated:
    layout: Layout
    functions: dict[str, ca.Function]
    start_x: list[float | None]  # numeric start of each state (None when computed)
    free_states: list[int]  # states solved by initial equations
    output_deps: dict[int, list[int]]  # slot -> slots of states/inputs it depends on
    block_sizes: list[int]
    n_nonlinear: int
    relations: list
    stats: dict = field(default_factory=dict)


def _vec(items: list) -> ca.SX:
    return ca.vertcat(*items) if items else ca.SX(0, 1)


def _rows(col: Any, start: int, stop: int) -> Any:
    """Rows start..stop-1 of a column; an empty range is a 0x1 column (CasADi slices to 1x0)."""
    if stop > start:
        return col[start:stop]
    return (ca.MX if isinstance(col, ca.MX) else ca.SX)(0, 1)


def _start_point(fm, params: list[Scalar], pc_exprs: list[ca.SX]) -> dict[int, float]:
    """Value of every symbol at the start (element hash -> value): parameters, calculated
    parameters, start values of states, inputs and algebraics (0 without one; NaN when a
    start value depends on something other than parameters), time. Evaluated in two
    vectorised calls (a model may have thousands of calculated parameters)."""
    p_sym = _vec([s.sym for s in params])
    p_val = [float(s.value) if isinstance(s.value, (int, float)) else 0.0 for s in params]
    c_vec = _vec([s.sym for s in fm.calculated])

    def values(exprs: list[Any], ins: list[ca.SX], vals: list[Any]) -> list[float]:
        """Numeric values of ``exprs`` (None, numbers or SX in ``ins``); NaN where not."""
        out = [
            0.0 if e is None else float(e) if isinstance(e, (int, float)) else None for e in exprs
        ]
        sym = [k for k, v in enumerate(out) if v is None]
        if not sym:
            return out  # type: ignore[return-value]
        try:
            f = ca.Function("start", ins, [_vec([ca.SX(exprs[k]) for k in sym])])
            got = np.array(f(*vals), dtype=float).ravel()
        except RuntimeError:  # a free symbol somewhere: element by element
            got = np.empty(len(sym))
            for n, k in enumerate(sym):
                try:
                    got[n] = float(ca.Function("start", ins, [ca.SX(exprs[k])])(*vals))
                except RuntimeError:
                    got[n] = np.nan
        for n, k in enumerate(sym):
            out[k] = float(got[n])
        return out  # type: ignore[return-value]

    point = {s.sym.element_hash(): v for s, v in zip(params, p_val, strict=True)}
    pc_val = values(list(pc_exprs), [p_sym], [p_val])
    for s, v in zip(fm.calculated, pc_val, strict=True):
        point[s.sym.element_hash()] = v
    # start values may be bound to calculated parameters as well as to parameters (a NaN
    # calculated parameter makes the starts that use it NaN: their blocks stay unscaled)
    starts = [*fm.states, *fm.inputs, *fm.algebraics]
    for s, v in zip(
        starts, values([s.start for s in starts], [p_sym, c_vec], [p_val, pc_val]), strict=True
    ):
        point[s.sym.element_hash()] = v
    point[fm.time.element_hash()] = float(fm.experiment.get("StartTime", 0.0))
    return point


def _add_solution_values(point: dict[int, float], sol, unknowns, switches, lookups) -> None:
    """Values of the unknowns at the start point, from the solution's expressions (switches
    and nonlinear-block unknowns at their start values, 0 else; non-finite values are left
    out, so blocks depending on them are solved unscaled).

    Table lookups are evaluated at the point once their arguments have values there (the
    argument of one lookup may depend on another's result: up to one pass per lookup), so
    the unknowns that depend on them get values too."""
    ex = sol.expressions
    if not ex.numel():
        return
    syms = ca.symvar(ex)
    calls = list(getattr(lookups, "calls", [])) if lookups is not None else []
    switch_syms = [s.sym for s in switches]
    f = ca.Function("start_solution", syms, [ex])
    dep_switch = np.zeros(ex.numel(), dtype=bool)
    if switch_syms:
        rows, _ = ca.jacobian_sparsity(ex, ca.vertcat(*switch_syms)).get_triplet()
        dep_switch[np.asarray(rows, dtype=int)] = True
    pending = list(calls)
    for _ in range(len(calls) + 1):
        missing = [c.sym for c in pending]
        dep = dep_switch.copy()
        if missing:
            rows, _ = ca.jacobian_sparsity(ex, ca.vertcat(*missing)).get_triplet()
            dep[np.asarray(rows, dtype=int)] = True
        vals = [point.get(v.element_hash(), 0.0) for v in syms]
        out = np.array(f(*vals), dtype=float).ravel()
        for u, v, d in zip(unknowns, out, dep, strict=True):
            if np.isfinite(v) and not d:
                point[u.element_hash()] = float(v)
        still = []
        for c in pending:
            value = lookups.value_at(c, point)
            if value is None:
                still.append(c)
            else:
                point[c.sym.element_hash()] = value
        if len(still) == len(pending):
            break
        pending = still


class _BlockScaling:
    """Row and column scale factors of a linear block, from its matrix at the start values.

    The matrix is equilibrated (rows, then columns, scaled to a largest entry of 1, three
    passes). A block whose equilibrated matrix has a smallest singular value below 1e-12
    of the largest is singular: it matches structurally (each equation has its own
    unknown) but its equations are linearly dependent, and any solution would violate
    some of them; when the matrix depends on parameters only, it is refused. Blocks whose
    matrix depends on event switches or table lookups, is not finite at the start values,
    or is singular only there (it depends on variables), are solved unscaled.
    """

    def __init__(self, fm, names: list[str], point: dict[int, float]) -> None:
        self.fm, self.names, self.point = fm, names, point

    def __call__(self, jac: ca.SX, equations: list[int], variables: list[int]):
        point = self.point
        syms = ca.symvar(jac)
        if any(v.element_hash() not in point for v in syms):
            return None
        f = ca.Function("block_matrix", syms, [jac]) if syms else None
        a = np.array(f(*[point[v.element_hash()] for v in syms]) if f else ca.evalf(jac))
        a = np.asarray(a, dtype=float)
        if not np.all(np.isfinite(a)):
            return None
        a0 = a
        r, c = np.ones(a.shape[0]), np.ones(a.shape[1])
        for _ in range(3):
            rs = np.max(np.abs(a), axis=1)
            rs[rs == 0] = 1.0
            a, r = a / rs[:, None], r / rs
            cs = np.max(np.abs(a), axis=0)
            cs[cs == 0] = 1.0
            a, c = a / cs[None, :], c / cs
        sv = np.linalg.svd(a, compute_uv=False)
        if sv[-1] <= 1e-12 * sv[0]:
            fixed = {s.sym.element_hash() for s in (*self.fm.parameters, *self.fm.calculated)}
            if all(v.element_hash() in fixed for v in syms):
                self._refuse(sv, equations, variables)  # singular for every state
            # singular only at the start values (e.g. a flow of 0 at the start in the MSL
            # FluidHeatFlow examples): it may be regular during the simulation
            return None
        return r, c, a0

    def _refuse(self, sv: np.ndarray, equations: list[int], variables: list[int]) -> None:
        rank = int(np.sum(sv > 1e-12 * sv[0]))
        texts = [self.fm.residual_text[i] for i in equations]
        shown = "; ".join(texts[:4]) + (f"; ... ({len(texts) - 4} more)" if len(texts) > 4 else "")
        raise StructuralError(
            f"model '{self.fm.name}': a linear system of {len(texts)} equations is singular at "
            f"the start values (rank {rank}): its equations are linearly dependent, so they do "
            "not determine the unknowns (a solution would be arbitrary or violate some of "
            "them). Unknowns: "
            f"{', '.join(self.names[j] for j in variables)}. Equations: {shown}. Expected "
            "independent equations (look for a redundant or a missing equation, e.g. a "
            "reference/ground too many or too few)"
        )


def _resolve_calculated(params: list[Scalar], calc: list[Scalar], model: str) -> list[ca.SX]:
    """Express calculated parameters in independent parameters only."""
    p_syms = [s.sym for s in params]
    c_syms = [s.sym for s in calc]
    exprs = [ca.SX(s.value) for s in calc]
    c_vec = _vec(c_syms)
    for _ in range(len(calc) + 1):
        # one structural test over all bindings (one per binding was quadratic in their count)
        if not c_syms or not ca.depends_on(_vec(exprs), c_vec):
            break
        exprs = list(ca.substitute(exprs, c_syms, exprs))
    else:
        raise StructuralError(
            f"model '{model}': calculated parameters depend on each other cyclically"
        )
    allowed = {v.element_hash() for v in p_syms}
    for s, e in zip(calc, exprs, strict=True):
        free = (
            [v.name() for v in ca.symvar(e) if v.element_hash() not in allowed] if e.numel() else []
        )
        if free:
            raise StructuralError(
                f"model '{model}': parameter '{s.name}' is bound to an expression of "
                f"non-parameters ({', '.join(free)}); a parameter binding may only use "
                "parameters and constants"
            )
    return exprs


def generate(fm: FlatModel) -> Generated:
    """Build the CasADi functions of the runtime contract for ``fm``."""
    solver_params = [
        Scalar(
            name=n,
            kind="param",
            type=t,
            sym=ca.SX.sym(n),
            value=float(v),
            description=d,
            unit="s" if n == "_solver_h" else None,
        )
        for n, t, v, d in SOLVER_PARAMETERS
    ]
    params = fm.parameters + solver_params
    layout = Layout(fm.states, fm.algebraics, fm.inputs, params, fm.calculated)

    x = _vec([s.sym for s in fm.states])
    u = _vec([s.sym for s in fm.inputs])
    p = _vec([s.sym for s in params])
    pc = _vec([s.sym for s in fm.calculated])
    t = fm.time
    sw = _vec([s.sym for s in fm.switches])

    unknowns = list(fm.derivatives) + [s.sym for s in fm.algebraics]
    names = [f"der({s.name})" for s in fm.states] + [s.name for s in fm.algebraics]
    known_names = {s.name: s.name for s in fm.states}
    lk = fm.lookups
    if lk is not None and lk.calls:
        lk.refuse_in(_vec([ca.SX(s.value) for s in fm.calculated]), "a parameter binding")
    pc_exprs = _resolve_calculated(params, fm.calculated, fm.name)
    sol = index1.solve(fm.name, fm.residual, unknowns, names, fm.residual_text, known_names)
    if sol.linear:
        # linear blocks again, equilibrated with their matrices at the start values (the
        # first solution gives the values of the unknowns their matrices depend on)
        point = _start_point(fm, params, pc_exprs)
        _add_solution_values(point, sol, unknowns, fm.switches, fm.lookups)
        sol = index1.solve(
            fm.name,
            fm.residual,
            unknowns,
            names,
            fm.residual_text,
            known_names,
            _BlockScaling(fm, names, point),
        )
    if lk is not None and lk.calls:
        # O(1) table lookups: placeholders -> calls, before any derivative is formed
        lk.resolve(unknowns, sol.expressions, [p, pc])
        for blk in sol.nonlinear:
            lk.refuse_in(blk.residual, "a nonlinear equation block (solved by Newton)")
        for r in fm.reinits:
            lk.refuse_in(ca.vertcat(ca.SX(r.condition), ca.SX(r.value)), "a reinit")
        sol.expressions = lk.finalize(sol.expressions)
        fm.initial_residual = lk.finalize(fm.initial_residual)

    _mark_structural(fm, pc_exprs)
    f_param = ca.Function("rcs_param", [p], [_vec(pc_exprs)], ["p"], ["pc"])

    # ---------------------------------------------------------------- ode
    knowns = [x, u, p, pc, t, sw]
    nl = sol.nonlinear
    z_syms = [unknowns[j] for blk in nl for j in blk.variables]
    ng = len(z_syms)
    zg = ca.SX.sym("zg", ng)
    indicator_idx = [
        next(k for k, s in enumerate(fm.algebraics) if s.name == r.indicator) for r in fm.relations
    ]
    n_unk = len(unknowns)
    if not nl:
        ex = sol.expressions
        dx_e, w_e = _rows(ex, 0, fm_nx(fm)), _rows(ex, fm_nx(fm), n_unk)
        g_e = _vec([w_e[i] for i in indicator_idx])
        f_ode = ca.Function(
            "rcs_ode",
            [x, u, p, pc, t, sw, zg],
            [dx_e, w_e, g_e, ca.SX(0, 1), ca.SX(1, 1)],
            ["x", "u", "p", "pc", "t", "sw", "zg"],
            ["dx", "w", "g", "zs", "nl_res"],
            # common subexpressions evaluated once (equal expressions, equal bits); the
            # substitutions of the sorting leave many repeated sin/cos of the same angle
            {"cse": True},
        )
        zchain = None
    else:
        f_ode, zchain = _ode_with_newton(fm, sol, knowns, z_syms, indicator_idx, n_unk)

    # ---------------------------------------------------------------- directional derivative
    # rcs_jvp: forward-mode product d[dx; w]/d[x; u] * [seed_x; seed_u] (one pass, no dense
    # Jacobian: its size would grow with (states + algebraics) * (states + inputs)).
    X = ca.MX.sym("x", x.shape)
    U = ca.MX.sym("u", u.shape)
    P, PC, T, SW, ZG = (
        ca.MX.sym(n, e.shape) for n, e in (("p", p), ("pc", pc), ("t", t), ("sw", sw), ("zg", zg))
    )
    SX_seed, SU_seed = ca.MX.sym("seed_x", x.shape), ca.MX.sym("seed_u", u.shape)
    out = f_ode(X, U, P, PC, T, SW, ZG)
    known = ca.vertcat(X, U)
    jv = ca.jtimes(ca.vertcat(out[0], out[1]), known, ca.vertcat(SX_seed, SU_seed))
    nx_ = fm_nx(fm)
    f_jvp = ca.Function(
        "rcs_jvp",
        [X, U, P, PC, T, SW, ZG, SX_seed, SU_seed],
        [ca.densify(jv[:nx_]), ca.densify(jv[nx_:])],
        ["x", "u", "p", "pc", "t", "sw", "zg", "seed_x", "seed_u"],
        ["d_dx", "d_w"],
    )
    if not nl:
        f_jvp = f_jvp.expand()

    # ---------------------------------------------------------------- start values
    start_x = []
    start_exprs = []
    for s in fm.states:
        v = s.start if s.start is not None else 0.0
        start_exprs.append(ca.SX(v))
        start_x.append(float(v) if isinstance(v, float) else None)
    zg_start = []
    for blk in nl:
        for j in blk.variables:
            if j >= fm_nx(fm):
                st = fm.algebraics[j - fm_nx(fm)].start
                zg_start.append(ca.SX(st if st is not None else 0.0))
            else:
                zg_start.append(ca.SX(0.0))
    start_vec = _vec(start_exprs)
    if lk is not None:
        lk.refuse_in(start_vec, "a start value")
    _check_param_only(fm, start_vec, [p, pc], "start value of a state")
    f_start = ca.Function(
        "rcs_start", [p, pc], [start_vec, _vec(zg_start)], ["p", "pc"], ["x_start", "zg_start"]
    )

    # ---------------------------------------------------------------- initialization
    f_init, free_states = _initialization(fm, sol, knowns, z_syms, zchain, f_ode, zg,
                                          lambda: _start_point(fm, params, pc_exprs))

    # ---------------------------------------------------------------- dependencies
    jac_sp = ca.jacobian_sparsity(ca.vertcat(out[0], out[1]), ca.vertcat(X, U)) if n_unk else None
    deps: dict[int, list[int]] = {}
    if jac_sp is not None:
        rows, cols = jac_sp.get_triplet()
        col_slot = list(range(fm_nx(fm))) + [layout.off_u + k for k in range(layout.nu)]
        row_slot = [layout.off_dx + k for k in range(fm_nx(fm))] + [
            layout.off_w + k for k in range(layout.nw)
        ]
        for r, c in zip(rows, cols, strict=True):
            deps.setdefault(row_slot[r], []).append(col_slot[c])
    functions = {
        "rcs_param": f_param,
        "rcs_start": f_start,
        "rcs_init": f_init,
        "rcs_ode": f_ode,
        "rcs_jvp": f_jvp,
    }
    if fm.reinits:
        functions["rcs_event"] = _event_function(fm, x, u, p, pc, t, sw,
                                                 None if nl else w_e)
    return Generated(
        layout=layout,
        functions=functions,
        start_x=start_x,
        free_states=free_states,
        output_deps=deps,
        block_sizes=sol.block_sizes,
        n_nonlinear=len(nl),
        relations=fm.relations,
        stats={
            "states": fm_nx(fm),
            "algebraics": layout.nw,
            "largest_block": max(sol.block_sizes, default=0),
            "nonlinear_blocks": len(nl),
            "nonlinear_unknowns": ng,
            "event_indicators": len(fm.relations),
        },
    )


def _event_function(fm: FlatModel, x, u, p, pc, t, sw, w_expr) -> ca.Function:
    """rcs_event: the reinit() of every when-clause whose condition became true.

    ``sw_pre`` are the switches before the event, ``sw`` after it; a clause fires when
    its condition is true with ``sw`` and false with ``sw_pre`` (Modelica: edge). The
    values use the variables at the event time (the pre values: ``w`` is consistent with
    ``x`` before the reinit). A left-limit value (``sample(u, clock)``) uses the relations
    before the event: ``w`` is replaced by its solution ``w_expr`` (of x, u, p, pc, t, sw)
    with ``sw_pre`` (switches read directly were replaced by their pre values in the front
    end, which keeps the clock ticks of clock transfers as they are); a model whose
    algebraics are solved by Newton has no such expression, so a left-limit value that
    reads algebraics there is refused when relations exist."""
    pre = list(getattr(fm, "switch_pre", []) or [])
    sw_pre = _vec(
        [
            pre[k] if k < len(pre) and pre[k] is not None else ca.SX.sym(f"sw_pre_{k}")
            for k in range(sw.numel())
        ]
    )
    w = _vec([s.sym for s in fm.algebraics])
    level_on = ca.SX.sym("level_on")
    x_new = [x[k] for k in range(x.numel())]
    fired = ca.SX(0)
    for r in fm.reinits:
        if r.left_limit and sw.numel():
            value = ca.SX(r.value)
            if w.numel() and ca.depends_on(value, w):
                if w_expr is None:
                    raise UnsupportedModelicaError(
                        f"{r.text}: sample() of an expression that reads algebraic variables "
                        "in a model with nonlinear blocks (its left limit at the tick) is not "
                        f"supported by the embedded compiler (model '{fm.name}')")
                value = ca.substitute(value, w, ca.substitute(w_expr, sw, sw_pre))
                r = dataclasses.replace(r, value=value)
        now = ca.SX(r.condition)
        before = ca.substitute(now, sw, sw_pre) if sw.numel() else now
        # level-triggered updates only in a call with level_on = 1: the runtime makes it
        # once no edge-triggered clause fires (the when-updates of this instant applied
        # and the relations settled), so they never latch an intermediate state
        if r.fires is not None:
            fire = ca.SX(r.fires)
        elif r.level:
            fire = now * level_on
        else:
            fire = ca.logic_and(now, ca.logic_not(before))
        x_new[r.state] = ca.if_else(fire, r.value, x_new[r.state])
        fired = fired + fire
    f = ca.Function(
        "rcs_event",
        [x, u, p, pc, t, sw, sw_pre, w, level_on],
        [_vec(x_new), fired],
        ["x", "u", "p", "pc", "t", "sw", "sw_pre", "w", "level_on"],
        ["x_new", "fired"],
    )
    return f


def _mark_structural(fm: FlatModel, pc_exprs: list) -> None:
    """Integer/Boolean parameters used by no equation were consumed at build time
    (array sizes, for-ranges): they are exported as constants, not as tunable parameters."""
    starts = [s.start for s in fm.states if s.start is not None and not isinstance(s.start, float)]
    used = ca.vertcat(fm.residual, fm.initial_residual, *[ca.SX(e) for e in pc_exprs + starts])
    for s in fm.parameters:
        if s.type in ("Integer", "Boolean") and not ca.depends_on(used, s.sym):
            s.structural = True


def fm_nx(fm: FlatModel) -> int:
    return len(fm.states)


def _check_param_only(fm: FlatModel, expr: ca.SX, allowed: list[ca.SX], what: str) -> None:
    allowed_v = (
        ca.vertcat(*[a for a in allowed if a.numel()])
        if any(a.numel() for a in allowed)
        else ca.SX(0, 1)
    )
    bad = [
        v.name() for v in ca.symvar(expr) if not (allowed_v.numel() and ca.depends_on(allowed_v, v))
    ]
    if bad:
        raise StructuralError(
            f"model '{fm.name}': a {what} depends on {', '.join(sorted(set(bad)))}; "
            "start values may only use parameters and constants"
        )


def _ode_with_newton(fm, sol, knowns, z_syms, indicator_idx, n_unk):
    """rcs_ode as an MX graph: fast_newton per nonlinear block, then the explicit part."""
    K = (
        ca.vertcat(*[k for k in knowns if k.numel()])
        if any(k.numel() for k in knowns)
        else ca.SX(0, 1)
    )
    mx_in = [
        ca.MX.sym(n, k.shape) for n, k in zip(("x", "u", "p", "pc", "t", "sw"), knowns, strict=True)
    ]
    ng = len(z_syms)
    ZG = ca.MX.sym("zg", ng)
    Kmx = (
        ca.vertcat(*[m for m in mx_in if m.numel()])
        if any(m.numel() for m in mx_in)
        else ca.MX(0, 1)
    )
    solved: list[ca.MX] = []
    prev_syms: list[ca.SX] = []
    residuals: list[ca.MX] = []
    offset = 0
    for b, blk in enumerate(sol.nonlinear):
        zb = ca.vertcat(*[z_syms[offset + i] for i in range(len(blk.variables))])
        par = ca.vertcat(K, *prev_syms) if prev_syms else K
        G = ca.Function(f"nl{b}", [zb, par], [blk.residual])
        rf = ca.rootfinder(f"nl{b}_newton", "fast_newton", G, NEWTON_OPTIONS)
        par_mx = ca.vertcat(Kmx, *solved) if solved else Kmx
        zb_mx = rf(ZG[offset : offset + len(blk.variables)], par_mx)
        residuals.append(ca.norm_inf(G(zb_mx, par_mx)))
        solved.append(zb_mx)
        prev_syms.extend(z_syms[offset + i] for i in range(len(blk.variables)))
        offset += len(blk.variables)
    Z = ca.vertcat(*z_syms)
    E = ca.Function("explicit", [K, Z], [sol.expressions])
    ZS = ca.vertcat(*solved)
    ex = E(Kmx, ZS)
    nx = len(fm.states)
    dx_e, w_e = _rows(ex, 0, nx), _rows(ex, nx, n_unk)
    g_e = ca.vertcat(*[w_e[i] for i in indicator_idx]) if indicator_idx else ca.MX(0, 1)
    nl_res = ca.mmax(ca.vertcat(*residuals))
    f = ca.Function(
        "rcs_ode",
        [*mx_in, ZG],
        [dx_e, w_e, g_e, ZS, nl_res],
        ["x", "u", "p", "pc", "t", "sw", "zg"],
        ["dx", "w", "g", "zs", "nl_res"],
    )
    zchain = ca.Function("zchain", [*mx_in, ZG], [ZS])
    return f, zchain


def _check_free_parameters(fm: FlatModel, solved: set[int]) -> None:
    """A parameter with fixed = false must be determined by an initial equation (else it
    would silently keep its start value, 0 when it has none)."""
    for k, s in enumerate(fm.states):
        where = getattr(s, "free_parameter", None)
        if where is not None and k not in solved:
            raise StructuralError(
                f"{where}: parameter '{s.name}' has fixed = false but no initial equation "
                f"determines it (model '{fm.name}'); add an initial equation for it, or give "
                "it a value (binding) and fixed = true"
            )


def _check_linear_initialization(fm, residual, states: list[int], start_point) -> None:
    """Initial equations that are linear in the states they determine, with a matrix
    known at build time (constant, or of parameters fixed at build time): a singular
    matrix (smallest singular value below 1e-12 of the largest, e.g. x + y = 1 and
    3x + 3y = 2) has no unique solution, and Newton would diverge to huge values.
    Refused naming the equations and the states."""
    xs = ca.vertcat(*[fm.states[k].sym for k in states])
    J = ca.jacobian(residual, xs)
    if ca.depends_on(J, xs):
        return  # nonlinear: checked by the runtime's residual test
    syms = ca.symvar(J)
    fixed = {s.name for s in fm.parameters if s.structural}
    if any(s.name() not in fixed for s in syms):
        return  # a tunable parameter, an input, ...: singular or not is known at run time
    point = start_point()
    if any(s.element_hash() not in point for s in syms):
        return
    vals = [point[s.element_hash()] for s in syms]
    M = np.array(ca.Function("init_matrix", syms, [J])(*vals) if syms else ca.DM(J),
                 dtype=float)
    if not np.all(np.isfinite(M)):
        return
    sv = np.linalg.svd(M, compute_uv=False)
    if sv.size and not sv[-1] > 1e-12 * sv[0]:
        texts = [fm.initial_text[i] if i < len(fm.initial_text) else f"initial equation {i + 1}"
                 for i in range(residual.numel())]
        raise StructuralError(
            f"model '{fm.name}': the initial equations {texts} are singular for the states "
            f"{[fm.states[k].name for k in states]} (linearly dependent: no unique "
            f"solution; smallest singular value {sv[-1]:.3g} of {sv[0]:.3g})"
        )


def _initialization(fm, sol, knowns, z_syms, zchain, f_ode, zg, start_point=None):
    """rcs_init: solve the initial equations for the states they determine."""
    x, u, p, pc, t, sw = knowns
    nx = len(fm.states)
    XS = ca.MX.sym("x_start", nx)
    mx_rest = [
        ca.MX.sym(n, k.shape) for n, k in zip(("u", "p", "pc", "t", "sw"), knowns[1:], strict=True)
    ]
    ZG = ca.MX.sym("zg", zg.shape)
    ins = [XS, *mx_rest, ZG]
    in_names = ["x_start", "u", "p", "pc", "t", "sw", "zg"]
    n_ie = fm.initial_residual.numel()
    if n_ie == 0:
        _check_free_parameters(fm, set())
        return ca.Function("rcs_init", ins, [XS, ca.MX(0)], in_names, ["x0", "init_res"]), []
    # substitute dx, w by their solution
    unknowns = list(fm.derivatives) + [s.sym for s in fm.algebraics]
    I_sub = ca.substitute(
        [fm.initial_residual], unknowns, [sol.expressions[i] for i in range(len(unknowns))]
    )[0]
    free = [k for k, s in enumerate(fm.states) if not s.fixed]
    xf = ca.vertcat(*[fm.states[k].sym for k in free]) if free else ca.SX(0, 1)
    inc = index1.incidence(I_sub, xf) if free else [[] for _ in range(n_ie)]
    matching = index1.match(inc, len(free)) if free else np.full(n_ie, -1)
    if (matching < 0).any():
        bad = [
            fm.initial_text[i] if i < len(fm.initial_text) else f"initial equation {i + 1}"
            for i, m in enumerate(matching)
            if m < 0
        ]
        raise StructuralError(
            f"model '{fm.name}': initial equations {bad} cannot be solved: they determine no "
            "state that is free (states with fixed=true keep their start value). "
            f"Free states: {[fm.states[k].name for k in free] or 'none'}."
        )
    solved_states = [free[int(m)] for m in matching]
    _check_free_parameters(fm, set(solved_states))
    if start_point is not None and solved_states and not z_syms:
        _check_linear_initialization(fm, I_sub, solved_states, start_point)
    Zinit = ca.vertcat(*z_syms) if z_syms else ca.SX(0, 1)
    I_fn = ca.Function("init_residual", [x, u, p, pc, t, sw, Zinit], [I_sub])
    XU = ca.MX.sym("xu", len(solved_states))
    sel = np.zeros((nx, len(solved_states)))
    for c, k in enumerate(solved_states):
        sel[k, c] = 1.0
    keep = np.ones(nx)
    keep[solved_states] = 0.0
    par = ca.vertcat(XS, *[m for m in mx_rest if m.numel()], ZG)
    x_full = XS * ca.DM(keep) + ca.mtimes(ca.DM(sel), XU)
    zval = zchain(x_full, *mx_rest, ZG) if zchain is not None else ca.MX(0, 1)
    H = ca.Function("init_h", [XU, par], [I_fn(x_full, *mx_rest, zval)])
    rf = ca.rootfinder("init_newton", "fast_newton", H, NEWTON_OPTIONS)
    xu0 = ca.mtimes(ca.DM(sel).T, XS)
    xu = rf(xu0, par)
    x0 = XS * ca.DM(keep) + ca.mtimes(ca.DM(sel), xu)
    res = ca.norm_inf(H(xu, par))
    f = ca.Function("rcs_init", ins, [x0, res], in_names, ["x0", "init_res"])
    return f, solved_states


# --------------------------------------------------------------------------- C sources


def _c_string(s: str) -> str:
    return json.dumps(s)


def _c_double(v: float) -> str:
    if math.isnan(v):
        return "NAN"
    if math.isinf(v):
        return "INFINITY" if v > 0 else "-INFINITY"
    return repr(float(v))


def _c_array(ctype: str, name: str, values: list[str]) -> str:
    body = ", ".join(values) if values else "0"
    return f"static const {ctype} {name}[{max(len(values), 1)}] = {{{body}}};"


def write_sources(
    gen: Generated, fm: FlatModel, model_identifier: str, guid: str, out: Path
) -> list[str]:
    """Write model_data.h, model_casadi.c and <id>.c into ``out``; return the file names."""
    L = gen.layout
    out.mkdir(parents=True, exist_ok=True)
    #: (relation, 1 = initial() / 2 = terminal()): indicators the runtime holds
    phases = [(k, r.phase) for k, r in enumerate(gen.relations) if getattr(r, "phase", 0)]
    cg = ca.CodeGenerator("model_casadi.c", {"with_header": False, "with_export": False})
    for f in gen.functions.values():
        cg.add(f)
    cg.generate(str(out) + "/")
    names = [""] * L.nv
    for k, s in enumerate(L.states):
        names[k] = s.name
        names[L.off_dx + k] = f"der({s.name})"
    for k, s in enumerate(L.algebraics):
        names[L.off_w + k] = s.name
    for k, s in enumerate(L.inputs):
        names[L.off_u + k] = s.name
    for slot, s in L.param_slots():
        names[slot] = s.name
    u_start = [s.start if isinstance(s.start, float) else 0.0 for s in L.inputs]
    p_start = [float(s.value) for s in L.parameters]
    lines = [
        f"/* Generated by railcosim.compiler for model {fm.name}. Do not edit. */",
        "#ifndef RCS_MODEL_DATA_H",
        "#define RCS_MODEL_DATA_H",
        f"#define RCS_MODEL_IDENTIFIER {_c_string(model_identifier)}",
        f"#define RCS_GUID {_c_string(guid)}",
        f"#define RCS_NX {L.nx}",
        f"#define RCS_NW {L.nw}",
        f"#define RCS_NU {L.nu}",
        f"#define RCS_NP {L.np_}",
        f"#define RCS_NPC {L.npc}",
        f"#define RCS_NZ {len(gen.relations)}",
        f"#define RCS_NG {sum(1 for _ in range(gen.stats['nonlinear_unknowns']))}",
        f"#define RCS_NV {L.nv}",
        "#define RCS_OFF_X 0",
        "#define RCS_OFF_DX (RCS_NX)",
        "#define RCS_OFF_W (2*RCS_NX)",
        "#define RCS_OFF_U (RCS_OFF_W + RCS_NW)",
        "#define RCS_OFF_P (RCS_OFF_U + RCS_NU)",
        "#define RCS_OFF_PC (RCS_OFF_P + RCS_NP)",
        f"#define RCS_NINT {len(L.integers)}",
        f"#define RCS_NBOOL {len(L.booleans)}",
        f"#define RCS_SLOT_SOLVER_TOL {L.slot_of('_solver_tol')}",
        f"#define RCS_SLOT_SOLVER_METHOD {L.slot_of('_solver_method')}",
        f"#define RCS_SLOT_SOLVER_H {L.slot_of('_solver_h')}",
        _c_array("int", "rcs_int_slot", [str(s) for s in L.integers]),
        _c_array("int", "rcs_bool_slot", [str(s) for s in L.booleans]),
        _c_array("char* const", "rcs_real_name", [_c_string(n) for n in names]),
        _c_array("double", "rcs_u_start", [_c_double(v) for v in u_start]),
        _c_array("double", "rcs_p_start", [_c_double(v) for v in p_start]),
        _c_array("double", "rcs_x_nominal", [_c_double(s.nominal or 1.0) for s in L.states]),
        f"#define RCS_NEV {len(fm.reinits)}",
        f"#define RCS_NLEVEL {sum(1 for r in fm.reinits if r.level)}",
        _c_array(
            "int",
            "rcs_zc_init_edge",
            [str(int(getattr(r, "initial_edge", False))) for r in gen.relations],
        ),
        f"#define RCS_NPHASE {len(phases)}",
        _c_array("int", "rcs_phase_rel", [str(k) for k, _ in phases]),
        _c_array("int", "rcs_phase_kind", [str(ph) for _, ph in phases]),
        _c_array("char* const", "rcs_ev_text", [_c_string(r.text) for r in fm.reinits]),
        f"#define RCS_NA {len(fm.asserts)}",
        _c_array("int", "rcs_assert_slot", [str(L.slot_of(a.variable)) for a in fm.asserts]),
        _c_array("int", "rcs_assert_level", [str(a.level) for a in fm.asserts]),
        _c_array("char* const", "rcs_assert_text", [_c_string(a.message) for a in fm.asserts]),
        _c_array("char* const", "rcs_assert_cond", [_c_string(a.condition) for a in fm.asserts]),
        _c_array("int", "rcs_zc_kind", [str(r.kind) for r in gen.relations]),
        _c_array("char* const", "rcs_zc_text", [_c_string(r.text) for r in gen.relations]),
        "#endif",
        "",
    ]
    (out / "model_data.h").write_text("\n".join(lines))
    unit = (
        f"/* FMI 2.0 CS FMU '{model_identifier}': generated data + CasADi code + runtime. */\n"
        '#include "model_data.h"\n#include "model_casadi.c"\n#include "rcs_runtime.c"\n'
    )
    (out / f"{model_identifier}.c").write_text(unit)
    return [f"{model_identifier}.c", "model_data.h", "model_casadi.c", "rcs_runtime.c"]
