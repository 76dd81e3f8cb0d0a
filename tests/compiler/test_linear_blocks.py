"""Linear equation blocks: solved accurately when badly conditioned, refused when singular."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from fmpy import simulate_fmu

from railcosim.compiler import BuildError, build_fmu
from railcosim.compiler.index1 import pivoted_solve

LINEAR = Path(__file__).parent / "linear"

# parameters of Linear.ReluctanceNetwork
RC, N, U, VPM = 2.86, 140.0, 4.29, 1400.0
RA, RB, RL1, RL2 = 8.4175e6, 3.6075e6, 3.1486e7, 3.0928e7
PHI0 = -1.6632e-4


def test_reluctance_network_matches_its_closed_form(tmp_path):
    """The magnetic network of a moving-coil actuator (the block of MSL FluxTubes
    ArmatureStroke, which CasADi's unpivoted symbolic solve got 7 % wrong). Closed form:
    node A gives Phi = -Vpm/Ra - N i G with G = 1/Ra + 1/Rl1 + 1/Rl2, and the coil
    u = Rc i - N dPhi/dt, so Phi relaxes to Phi_ss = -Vpm/Ra - N G u/Rc with
    tau = N^2 G / Rc; the flux into the ground is 0 and Phi_b = -Vpm/Rb."""
    fmu = build_fmu("Linear.ReluctanceNetwork", [LINEAR], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(
        str(fmu),
        stop_time=0.01,
        output_interval=1e-3,
        relative_tolerance=1e-10,
        output=["Phi", "i", "Phi_g", "Phi_b"],
    )
    g = 1 / RA + 1 / RL1 + 1 / RL2
    tau = N * N * g / RC
    phi_ss = -VPM / RA - N * g * U / RC
    t = res["time"]
    phi = phi_ss + (PHI0 - phi_ss) * np.exp(-t / tau)
    i = -(phi + VPM / RA) / (N * g)
    assert np.max(np.abs(res["Phi"] - phi)) < 1e-6 * abs(PHI0)
    assert np.max(np.abs(res["i"] - i)) < 1e-6 * U / RC
    assert np.max(np.abs(res["Phi_g"])) < 1e-9 * abs(PHI0)
    assert np.max(np.abs(res["Phi_b"] + VPM / RB)) < 1e-9 * VPM / RB
    assert abs(res["i"][-1] - U / RC) < 0.05 * U / RC  # settled after about 8 tau


def test_pivoted_solve_on_a_graded_matrix_against_lapack():
    """Static-pivot symbolic elimination against LAPACK's LU on a matrix with entries
    from 1 to 1e7 and an exact zero on the diagonal (pivoting needed)."""
    rng = np.random.default_rng(3)
    n = 7
    a0 = rng.normal(size=(n, n)) * np.logspace(0, 7, n)[None, :]
    a0[0, 0] = 0.0
    b0 = rng.normal(size=n)
    a = ca.SX.sym("a", n, n)
    b = ca.SX.sym("b", n)
    r = 1 / np.max(np.abs(a0), axis=1)
    c = 1 / np.max(np.abs(a0 * r[:, None]), axis=0)
    f = ca.Function("f", [a, b], [pivoted_solve(a, b, r, c, a0)])
    x = np.array(f(a0, b0)).ravel()
    ref = np.linalg.solve(a0, b0)
    assert np.max(np.abs(x - ref) / np.abs(ref)) < 1e-9


def test_linearly_dependent_equations_are_refused(tmp_path):
    """x + y = sin(t) and 2x + 2y = 2 sin(t) match structurally but do not determine x
    and y: refused, naming the unknowns and the equations, instead of any numbers."""
    with pytest.raises(BuildError) as err:
        build_fmu("Linear.Dependent", [LINEAR], tmp_path, frontend="rumoca", use_cache=False)
    msg = str(err.value)
    assert "singular" in msg and "Linear.mo:" in msg
    assert "Unknowns: y, x" in msg or "Unknowns: x, y" in msg


def _solve_function(a0: np.ndarray) -> tuple[ca.Function, ca.SX]:
    n = a0.shape[0]
    a = ca.SX(ca.Sparsity.triplet(n, n, *map(list, np.nonzero(a0))), 0)
    syms = []
    for i, j in zip(*np.nonzero(a0), strict=True):
        s = ca.SX.sym(f"a_{i}_{j}")
        a[int(i), int(j)] = s
        syms.append(s)
    b = ca.SX.sym("b", n)
    r = 1 / np.max(np.abs(a0), axis=1)
    c = 1 / np.max(np.abs(a0 * r[:, None]), axis=0)
    x = pivoted_solve(a, b, r, c, a0)
    return ca.Function("f", [ca.vertcat(*syms), b], [x]), a


def test_arrowhead_block_is_eliminated_without_fill():
    """An arrowhead matrix with its dense row and column first: eliminated in the natural
    order it fills completely (about n^3/3 operations); the Markowitz order takes the
    dense row last, and the generated code stays linear in n. Solution against LAPACK."""
    n = 40
    rng = np.random.default_rng(7)
    a0 = np.zeros((n, n))
    a0[0, :] = rng.uniform(0.5, 1.5, n)
    a0[:, 0] = rng.uniform(0.5, 1.5, n)
    a0[np.arange(n), np.arange(n)] = rng.uniform(2.0, 3.0, n) * np.logspace(0, 5, n)
    b0 = rng.normal(size=n)
    f, _ = _solve_function(a0)
    x = np.array(f(a0[np.nonzero(a0)], b0)).ravel()
    ref = np.linalg.solve(a0, b0)
    assert np.max(np.abs(x - ref) / np.max(np.abs(ref))) < 1e-12
    assert f.n_instructions() < 20 * n  # dense elimination: ~n^3/3 = 21 000


def test_sparse_block_pivots_for_stability_against_lapack():
    """A random sparse block (5 % dense plus a diagonal of tiny entries that a pivot
    chosen by sparsity alone would take): the threshold test keeps the growth bounded;
    solution against LAPACK to 1e-10 over several right-hand sides and values near the
    start point."""
    n = 60
    rng = np.random.default_rng(11)
    a0 = np.where(rng.uniform(size=(n, n)) < 0.05, rng.normal(size=(n, n)), 0.0)
    a0[np.arange(n), np.arange(n)] = 1e-9 * rng.uniform(1, 2, n)
    a0[np.arange(n), (np.arange(n) + 1) % n] = rng.uniform(1, 2, n)
    f, _ = _solve_function(a0)
    for k in range(3):
        ak = a0 * (1 + 0.01 * k * rng.normal(size=a0.shape))
        bk = rng.normal(size=n)
        x = np.array(f(ak[np.nonzero(a0)], bk)).ravel()
        ref = np.linalg.solve(ak, bk)
        assert np.max(np.abs(x - ref)) < 1e-10 * np.max(np.abs(ref))


def test_a_block_singular_only_at_the_start_values_is_not_refused(tmp_path):
    """The matrix [[x, x], [1, 2]] depends on x: singular at its start value 0, regular
    along the solution x = 1 + t (a + b = 3, a + 2 b = 4: a = 2, b = 1). Refusing it
    refused valid models (MSL FluidHeatFlow with a flow of 0 at the start)."""
    fmu = build_fmu("Linear.SingularOnlyAtStart", [LINEAR], tmp_path, frontend="rumoca",
                    use_cache=False).fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, output=["x", "a", "b"])
    assert np.max(np.abs(res["x"] - (1 + res["time"]))) < 1e-9
    assert np.max(np.abs(res["a"] - 2)) < 1e-9 and np.max(np.abs(res["b"] - 1)) < 1e-9
