"""Correlations on synthetic MCAP-like signals, checked against scipy.stats directly."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from railcosim.analysis import correlation_summary, curve_window, wheelset_stats
from railcosim.analysis.runs import L1_DEFAULT, LC_DEFAULT, Window

V = 30.0  # m/s
SCENARIO = {
    "track": {
        "segments": [
            {"type": "straight", "duration_s": 2},
            {"type": "transition", "duration_s": 3},
            {"type": "curve", "duration_s": 14, "radius_m": 1000, "cant_mm": 150},
            {"type": "transition", "duration_s": 3},
            {"type": "straight", "duration_s": 2},
        ]
    }
}


def synthetic_signals(
    seed: int = 1,
    t_end: float = 23.6,
    dt: float = 0.01,
    slopes: tuple[float, ...] = (2.0, -1.0, 0.5, 3.0),
) -> pd.DataFrame:
    """y_w[i] ~ N(0, 1) mm-scale, P_axle[i] = slope * (x / std) + N(0, 1) (scaled)."""
    rng = np.random.default_rng(seed)
    t = np.round(np.arange(0.0, t_end, dt), 10)
    df = pd.DataFrame(index=pd.Index(t, name="t"))
    df["s"], df["v"] = V * t, V
    for i, slope in zip((1, 2, 3, 4), slopes, strict=True):
        x = rng.standard_normal(len(t))
        psi = rng.standard_normal(len(t))
        df[f"y_w[{i}]"] = 1e-3 * x
        df[f"psi_w[{i}]"] = 1e-3 * psi
        df[f"P_axle[{i}]"] = 1e4 + 1e3 * (slope * x + rng.standard_normal(len(t)))
        df[f"P_elec[{i}]"] = df[f"P_axle[{i}]"] * 1.1
        df[f"F_flange[{i}]"] = 0.0
        df[f"P_contact[{i}]"] = 100.0
        df[f"P_steer[{i}]"] = 0.0
    return df


def test_curve_window_from_the_segment_layout():
    sig = synthetic_signals()
    w = curve_window(sig, SCENARIO, V)
    lead = LC_DEFAULT + L1_DEFAULT
    s0, s1 = 5 * V, 19 * V  # curve from 5 s to 19 s at V
    assert w.source == "curve"
    assert w.t0 == pytest.approx((s0 + lead + V * 1.0) / V, abs=0.011)
    assert w.t1 == pytest.approx((s1 - lead) / V, abs=0.011)


def test_window_falls_back_to_trimming_5_s_without_a_curve():
    sig = synthetic_signals()
    w = curve_window(sig, {"track": {"segments": [{"type": "straight", "length_m": 800}]}}, V)
    assert (w.source, w.t0, w.t1) == ("trim5s", pytest.approx(5.0), pytest.approx(23.59 - 5))
    short = synthetic_signals(t_end=4.0)
    assert curve_window(short, {}, V).source == "all"


def test_correlations_match_scipy_and_the_known_value():
    sig = synthetic_signals()
    win = Window(6.0, 18.0, "curve")
    res = wheelset_stats(sig, win).set_index("wheelset")
    part = sig[(sig.index >= 6.0) & (sig.index <= 18.0)]
    for i, slope in zip((1, 2, 3, 4), (2.0, -1.0, 0.5, 3.0), strict=True):
        x, y = part[f"y_w[{i}]"].to_numpy(), part[f"P_axle[{i}]"].to_numpy()
        assert res.loc[i, "n"] == len(part) == 1201
        assert res.loc[i, "pearson_y"] == pytest.approx(stats.pearsonr(x, y).statistic, abs=1e-12)
        assert res.loc[i, "spearman_y"] == pytest.approx(stats.spearmanr(x, y).statistic, abs=1e-12)
        psi = part[f"psi_w[{i}]"].to_numpy()
        assert res.loc[i, "pearson_psi"] == pytest.approx(
            stats.pearsonr(psi, y).statistic, abs=1e-12
        )
        # y = slope x + e with x, e ~ N(0, 1): r = slope / sqrt(slope^2 + 1)
        known = slope / math.sqrt(slope**2 + 1)
        assert res.loc[i, "pearson_y"] == pytest.approx(known, abs=0.03)
        assert abs(res.loc[i, "pearson_psi"]) < 0.1  # independent
        assert res.loc[i, "mean_P_axle_W"] == pytest.approx(part[f"P_axle[{i}]"].mean())
        assert res.loc[i, "rms_y_mm"] == pytest.approx(1e3 * np.sqrt(np.mean(x**2)), rel=1e-12)


def test_constant_signal_gives_nan_not_an_error():
    sig = synthetic_signals()
    sig["y_w[1]"] = -4.6e-3
    res = wheelset_stats(sig, Window(6.0, 18.0, "curve")).set_index("wheelset")
    assert math.isnan(res.loc[1, "pearson_y"]) and math.isnan(res.loc[1, "spearman_y"])
    assert not math.isnan(res.loc[2, "pearson_y"])


def test_summary_means_and_shifts_by_hand():
    rows = []
    values = {
        ("passive", 500): 0.2,
        ("active", 500): -0.6,
        ("passive", 1000): 0.4,
        ("active", 1000): -0.2,
        ("passive", 2000): 0.9,
    }  # no active twin: in the mean, not in the paired shift
    for (mode, r), val in values.items():
        for ws in (1, 2, 3, 4):
            rows.append(
                {
                    "case": f"r{r}_{mode}",
                    "mode": mode,
                    "wheelset": ws,
                    "radius_m": r,
                    "pearson_y": val * ws,
                    "spearman_y": val,
                    "pearson_psi": -val,
                    "spearman_psi": np.nan,
                }
            )
    s = correlation_summary(pd.DataFrame(rows), keys=["radius_m"])
    row = s[(s["measure"] == "pearson_y") & (s["wheelset"] == 2)].iloc[0]
    assert row["mean_passive"] == pytest.approx(2 * (0.2 + 0.4 + 0.9) / 3)
    assert row["mean_active"] == pytest.approx(2 * (-0.6 - 0.2) / 2)
    assert row["shift"] == pytest.approx(row["mean_active"] - row["mean_passive"])
    assert row["paired_shift"] == pytest.approx(2 * ((-0.6 - 0.2) + (-0.2 - 0.4)) / 2)
    assert (row["n_passive"], row["n_active"], row["n_pairs"]) == (3, 2, 2)
    assert row["std_passive"] == pytest.approx(np.std([0.4, 0.8, 1.8], ddof=1))
    nan_row = s[(s["measure"] == "spearman_psi") & (s["wheelset"] == 1)].iloc[0]
    assert nan_row["n_passive"] == 0 and math.isnan(nan_row["shift"])
