"""The forecasting model on synthetic data with a known linear law."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from railcosim.analysis import fit_linear, forecast, validate
from railcosim.analysis.forecast import FEATURES, TARGET, forecast_frame, r2_score, rmse


def synthetic_stats(noise: float = 0.0, seed: int = 3) -> pd.DataFrame:
    """Per-run wheelset statistics whose axle power follows a known law."""
    rng = np.random.default_rng(seed)
    rows = []
    for r in (500.0, 1000.0, 1500.0, 2000.0):
        for d in (0.0, 40.0, 85.0, 105.0, 125.0):
            for lam in (0.08, 0.15):
                v = np.sqrt(9.81 * r * (0.150 + d / 1000) / 1.5)
                for mode in ("passive", "active"):
                    for ws in (1, 2, 3, 4):
                        y = abs(rng.normal(5 if mode == "passive" else 4.5, 2))
                        psi = abs(rng.normal(1, 0.5))
                        fl = abs(rng.normal(3, 3))
                        p_kw = (
                            2.0
                            + 0.3 * v
                            + 4e-4 * v**3
                            + 5.0 * 1000 / r
                            + 1.5 * y
                            + 2.0 * psi
                            + 0.8 * fl
                            - 3.0 * (mode == "active")
                        )
                        p_kw += noise * rng.standard_normal()
                        rows.append(
                            {
                                "case": f"r{r:g}_d{d:g}_l{lam}_{mode}",
                                "mode": mode,
                                "wheelset": ws,
                                "radius_m": r,
                                "cant_deficiency_mm": d,
                                "lambda": lam,
                                "mean_v_mps": v,
                                "mean_abs_y_mm": y,
                                "mean_abs_psi_mrad": psi,
                                "mean_F_flange_kN": fl,
                                "mean_P_axle_W": 1e3 * p_kw,
                            }
                        )
    return pd.DataFrame(rows)


def test_known_linear_law_is_recovered_and_predicts_held_out_cases():
    rep = forecast(synthetic_stats())
    full = rep.get("leave-one-radius-out", "full")
    assert full is not None and len(full.folds) == 4
    assert full.r2 == pytest.approx(1.0, abs=1e-9)
    assert full.rmse_kW < 1e-3  # 1 W on ~40 kW (the tiny ridge term biases a little)
    assert (full.folds["r2"] > 1 - 1e-9).all()
    rnd = rep.get("grouped-random", "full")
    assert rnd.r2 == pytest.approx(1.0, abs=1e-9)
    # held-out cases: no operating point in both the training and the test set
    held = set(rnd.predictions["case"].str.rsplit("_", n=1).str[0])
    assert len(held) == 10  # 25 % of 40 operating points
    coef = dict(zip(rep.model.features, rep.model.coef, strict=True))
    assert coef["v3"] == pytest.approx(4e-4, rel=1e-3)
    assert coef["curvature"] == pytest.approx(5.0, rel=1e-3)
    assert coef["mean_abs_y_mm"] == pytest.approx(1.5, rel=1e-3)
    assert coef["active"] == pytest.approx(-3.0, rel=1e-3)
    assert coef["lambda"] == pytest.approx(0.0, abs=1e-3)
    # the speed-only baseline cannot explain the dynamics part
    assert rep.get("leave-one-radius-out", "baseline (speed only)").r2 < 0.99


def test_noisy_law_gives_rmse_near_the_noise_level():
    rep = forecast(synthetic_stats(noise=0.5))
    v = rep.get("grouped-random", "full")
    assert 0.35 < v.rmse_kW < 0.7
    assert v.r2 > 0.95


def test_fit_linear_matches_numpy_lstsq_and_metrics_by_hand():
    data = forecast_frame(synthetic_stats(noise=1.0))
    m = fit_linear(data, data[TARGET].to_numpy(), FEATURES, alpha=0.0)
    a = np.column_stack([np.ones(len(data)), data[FEATURES].to_numpy(float)])
    ref, *_ = np.linalg.lstsq(a, data[TARGET].to_numpy(), rcond=None)
    assert m.intercept == pytest.approx(ref[0], rel=1e-6)
    np.testing.assert_allclose(m.coef, ref[1:], rtol=1e-6, atol=1e-9)
    y, p = np.array([1.0, 2.0, 4.0]), np.array([1.5, 2.0, 3.0])
    assert r2_score(y, p) == pytest.approx(1 - 1.25 / (14 / 3))
    assert rmse(y, p) == pytest.approx(np.sqrt(1.25 / 3))


def test_unknown_scheme_is_a_clear_error():
    data = forecast_frame(synthetic_stats())
    with pytest.raises(ValueError, match="unknown validation scheme 'kfold'"):
        validate(data, FEATURES, TARGET, "kfold", keys=["radius_m"])
