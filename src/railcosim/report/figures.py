"""The report's figures (matplotlib, Agg backend, PNG)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from railcosim.analysis.correlation import MEASURES  # noqa: E402
from railcosim.analysis.runs import WHEELSETS, Window  # noqa: E402
from railcosim.analysis.table import LEDGER_PARTS  # noqa: E402

COLORS = {"passive": "#c0504d", "active": "#4f81bd"}
LEDGER_COLORS = {
    "drive_losses": "#f79646",
    "steering_losses": "#8064a2",
    "resistance_work": "#9bbb59",
    "contact_dissipation": "#c0504d",
    "other_vehicle": "#4bacc6",
    "kinetic_energy_change": "#7f7f7f",
    "closure_error": "#000000",
}
WS_COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"]
DPI = 110

plt.rcParams.update(
    {
        "font.size": 11,
        "axes.titlesize": 12,
        "axes.labelsize": 11,
        "legend.fontsize": 9.5,
        "xtick.labelsize": 9.5,
        "ytick.labelsize": 10,
    }
)


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return path


def _point_label(row: pd.Series) -> str:
    parts = []
    if "radius_m" in row and pd.notna(row["radius_m"]):
        parts.append(f"R{row['radius_m']:g}")
    if "cant_deficiency_mm" in row and pd.notna(row["cant_deficiency_mm"]):
        parts.append(f"d{row['cant_deficiency_mm']:g}")
    if not parts and "speed_kmh" in row and pd.notna(row["speed_kmh"]):
        parts.append(f"{row['speed_kmh']:.0f} km/h")
    return " ".join(parts) or str(row.get("case_passive", "?"))


def energy_bars(cases: pd.DataFrame, path: Path) -> Path:
    """(a) Electrical input energy passive vs active per case, one panel per conicity."""
    lambdas = sorted(cases["lambda"].dropna().unique()) if "lambda" in cases else [None]
    if not lambdas:
        lambdas = [None]
    n = len(lambdas)
    width = max(7.0, 0.5 * max(len(cases) / n, 4) + 2)
    fig, axes = plt.subplots(n, 1, figsize=(width, 3.6 * n), squeeze=False)
    for ax, lam in zip(axes[:, 0], lambdas, strict=True):
        sub = cases if lam is None else cases[cases["lambda"] == lam]
        sort = [c for c in ("radius_m", "cant_deficiency_mm", "speed_kmh") if c in sub]
        sub = sub.sort_values(sort, ascending=[False, True, True][: len(sort)])
        x = np.arange(len(sub))
        w = 0.38
        ax.bar(
            x - w / 2,
            sub["E_traction_passive"] * 1e3,
            w,
            color=COLORS["passive"],
            label="passive: traction",
        )
        ax.bar(
            x + w / 2,
            sub["E_traction_active"] * 1e3,
            w,
            color=COLORS["active"],
            label="active: traction",
        )
        ax.bar(
            x + w / 2,
            sub["E_steering_active"] * 1e3,
            w,
            bottom=sub["E_traction_active"] * 1e3,
            color="#8064a2",
            label="active: steering input (stacked, small)",
        )
        top = np.maximum(sub["E_input_passive"], sub["E_input_active"]) * 1e3
        for xi, t, s in zip(x, top, sub["saving_pct"], strict=True):
            ax.annotate(
                f"{s:.1f}%",
                (xi, t),
                xytext=(0, 3),
                textcoords="offset points",
                ha="center",
                fontsize=8.5,
            )
        ax.set_xticks(x, [_point_label(r) for _, r in sub.iterrows()], rotation=45, ha="right")
        ax.set_ylabel("electrical input energy [Wh]")
        ttl = "Traction energy per case" + ("" if lam is None else f", conicity λ = {lam:g}")
        ax.set_title(ttl + "  (labels: saving % incl. steering)")
        ax.set_ylim(0, float(top.max()) * 1.15 if len(top) else 1)
        ax.grid(axis="y", alpha=0.3)
        ax.legend(loc="upper right", ncols=1)
        ax.set_xlabel("case: radius R [m], cant deficiency d [mm]")
    fig.tight_layout()
    return _save(fig, path)


def ledger_bars(ledger: pd.DataFrame, labels: dict[str, str], path: Path) -> Path:
    """(b) Stacked ledger of selected runs; right panel without the resistance work."""
    runs = [c for c in labels if c in set(ledger["case"])]
    led = ledger.set_index("case").loc[runs]
    fig, axes = plt.subplots(1, 2, figsize=(max(9.0, 1.3 * len(runs) + 4), 5.2))
    x = np.arange(len(runs))
    for ax, parts in (
        (axes[0], list(LEDGER_PARTS)),
        (axes[1], [p for p in LEDGER_PARTS if p != "resistance_work"]),
    ):
        pos, neg = np.zeros(len(runs)), np.zeros(len(runs))
        for part in parts:
            vals = led[part].to_numpy(float) * 1e3
            base = np.where(vals >= 0, pos, neg)
            ax.bar(x, vals, 0.65, bottom=base, color=LEDGER_COLORS[part], label=LEDGER_PARTS[part])
            pos += np.where(vals >= 0, vals, 0)
            neg += np.where(vals < 0, vals, 0)
        ax.axhline(0, color="k", lw=0.8)
        ax.set_xticks(x, [labels[c] for c in runs], rotation=45, ha="right")
        ax.set_ylabel("energy [Wh]")
        ax.grid(axis="y", alpha=0.3)
    axes[0].plot(x, led["input"] * 1e3, "k_", ms=22, mew=2, label="electrical input (total)")
    axes[0].set_title("Energy ledger: where the input goes")
    axes[1].set_title("Same, without running resistance work")
    handles, names = axes[0].get_legend_handles_labels()
    fig.legend(handles, names, loc="lower center", ncols=3, bbox_to_anchor=(0.5, -0.02))
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    return _save(fig, path)


def correlation_bars(summary: pd.DataFrame, path: Path) -> Path:
    """(c) Mean correlation per wheelset, passive vs active (error bars: ±1 std over cases)."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharey=True)
    for ax, (measure, label) in zip(axes.ravel(), MEASURES.items(), strict=True):
        s = summary[summary["measure"] == measure].sort_values("wheelset")
        x = np.arange(len(s))
        w = 0.38
        for k, mode in enumerate(("passive", "active")):
            ax.bar(
                x + (k - 0.5) * w,
                s[f"mean_{mode}"],
                w,
                yerr=s[f"std_{mode}"].fillna(0),
                capsize=3,
                color=COLORS[mode],
                label=mode,
                error_kw={"alpha": 0.6},
            )
        for xi, sh in zip(x, s["shift"], strict=True):
            if np.isfinite(sh):
                ax.annotate(f"Δ {sh:+.2f}", (xi, 1.02), ha="center", fontsize=9)
        ax.axhline(0, color="k", lw=0.8)
        ax.set_xticks(x, [f"ws {int(w_)}" for w_ in s["wheelset"]])
        ax.set_ylim(-1.15, 1.2)
        ax.set_title(label)
        ax.set_ylabel("correlation [-]")
        ax.grid(axis="y", alpha=0.3)
    handles, names = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, names, loc="upper right", ncols=2, bbox_to_anchor=(1.0, 0.965))
    fig.suptitle(
        "Correlation of wheelset motion with wheelset axle power (constant curve);\n"
        "Δ = active − passive, error bars ±1 std over the cases",
        fontsize=12,
        x=0.4,
    )
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return _save(fig, path)


def time_series(traces: dict[str, tuple[pd.DataFrame, Window]], title: str, path: Path) -> Path:
    """(d) y_w, axle power and contact power of a passive/active pair (shaded: window)."""
    modes = [m for m in ("passive", "active") if m in traces]
    fig, axes = plt.subplots(
        3, len(modes), figsize=(6.2 * len(modes), 9), sharex=True, sharey="row", squeeze=False
    )
    for col, mode in enumerate(modes):
        sig, win = traces[mode]
        t = sig.index.to_numpy(float)
        for i, c in zip(WHEELSETS, WS_COLORS, strict=True):
            axes[0, col].plot(t, sig[f"y_w[{i}]"] * 1e3, color=c, label=f"wheelset {i}")
            axes[1, col].plot(t, sig[f"P_axle[{i}]"] / 1e3, color=c, label=f"wheelset {i}")
            axes[2, col].plot(t, sig[f"P_contact[{i}]"] / 1e3, color=c, label=f"wheelset {i}")
        for ax in axes[:, col]:
            ax.axvspan(win.t0, win.t1, color="#dddddd", alpha=0.5, lw=0)
            ax.grid(alpha=0.3)
        axes[0, col].set_title(f"{mode} steering")
        axes[2, col].set_xlabel("time t [s]")
    axes[0, 0].set_ylabel("lateral displacement y_w [mm]")
    axes[1, 0].set_ylabel("axle power τ·ω [kW]")
    axes[2, 0].set_ylabel("contact dissipation P_contact [kW]")
    axes[0, -1].legend(loc="best", ncols=2)
    fig.suptitle(title + "  (grey: constant-curve analysis window)", fontsize=12)
    fig.tight_layout()
    return _save(fig, path)


def forecast_scatter(predictions: pd.DataFrame, title: str, path: Path) -> Path:
    """(e) Predicted vs actual mean axle power on the held-out samples."""
    fig, ax = plt.subplots(figsize=(6.8, 6.2))
    folds = list(dict.fromkeys(predictions["fold"]))
    cmap = plt.get_cmap("tab10")
    for k, fold in enumerate(folds):
        for mode, marker in (("passive", "o"), ("active", "^")):
            sub = predictions[(predictions["fold"] == fold) & (predictions["mode"] == mode)]
            if len(sub):
                ax.scatter(
                    sub["actual"],
                    sub["predicted"],
                    s=22,
                    marker=marker,
                    color=cmap(k % 10),
                    alpha=0.8,
                    label=f"{fold}, {mode}" if len(folds) > 1 else mode,
                )
    lo = float(min(predictions["actual"].min(), predictions["predicted"].min()))
    hi = float(max(predictions["actual"].max(), predictions["predicted"].max()))
    pad = 0.05 * (hi - lo or 1)
    ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k--", lw=1, label="1:1")
    ax.set_xlabel("actual mean axle power [kW]")
    ax.set_ylabel("predicted mean axle power [kW]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_ylim(lo - pad, hi + pad)
    ax.legend(fontsize=8.5, ncols=2, loc="upper left")
    fig.tight_layout()
    return _save(fig, path)
