"""The sheet's plots (PNG, matplotlib, written beside the sheet by ``tdfg lab all``): the random
drift's Allan deviation with its confidence intervals and the IEEE Std 952 readings N, B, K marked;
the measured frequency response over the sampled closed loop's (Bode); the vibration sweep's
drift against frequency with N and 2N marked."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tdfg import files
from tdfg import loop as loop_mod
from tdfg.gyro import Gyro
from tdfg.loop import LoopDesign
from tdfg.units import DEG_HR_PER_RAD_S

DEG_PER_RAD = 180.0 / math.pi


def _figure():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    with files.atomic_paths(path) as (tmp,):
        fig.savefig(tmp, format="png", dpi=110)
    return path


def allan_plot(detail: dict, path: Path) -> Path:
    """Allan deviation (deg/hr) against tau (s), log-log, per axis with its interval; N, B, K marked."""
    plt = _figure()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for axis in "xy":
        d = detail[axis]
        tau, ad = np.asarray(d["taus_s"]), np.asarray(d["adev_rad_s"]) * DEG_HR_PER_RAD_S
        lo, hi = np.asarray(d["lo"]) * DEG_HR_PER_RAD_S, np.asarray(d["hi"]) * DEG_HR_PER_RAD_S
        ax.errorbar(tau, ad, yerr=[ad - lo, hi - ad], fmt="o-", ms=3, capsize=2, label=f"{axis} axis")
        ieee = d.get("ieee", {})
        if ieee.get("N_rad_sqrt_s"):  # the -1/2 line through N at tau = 1 s
            n = ieee["N_rad_sqrt_s"] * DEG_HR_PER_RAD_S
            tt = np.array([tau[0], max(tau[-1], 1.0)])
            ax.plot(tt, n / np.sqrt(tt), "--", lw=0.8)
            ax.plot([1.0], [n], "s", label=f"N_{axis} (tau = 1 s)")
        if ieee.get("B_rad_s"):
            ax.axhline(0.664 * ieee["B_rad_s"] * DEG_HR_PER_RAD_S, ls=":", lw=0.8, label=f"0.664 B_{axis}")
        if ieee.get("K_rad_s_per_sqrt_s"):
            k = ieee["K_rad_s_per_sqrt_s"] * DEG_HR_PER_RAD_S
            ax.plot([3.0], [k], "^", label=f"K_{axis} bound (tau = 3 s)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("averaging time tau, s")
    ax.set_ylabel("Allan deviation, deg/hr")
    ax.set_title("Random drift (95 % intervals)")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    out = _save(fig, path)
    plt.close(fig)
    return out


def bode_plot(gyro: Gyro, loop: LoopDesign, detail: dict, path: Path) -> Path:
    """Measured |G_xx| and its phase over the sampled closed loop's (tdfg.loop.sampled_increment_response,
    the response test's closed form)."""
    plt = _figure()
    f_m = np.asarray(detail["frequencies_hz"], float)
    f = np.geomspace(0.1 * f_m.min(), min(2.0 * f_m.max(), 0.45 * loop.sample_rate_hz), 200)
    g = np.array([loop_mod.sampled_increment_response(gyro, loop, x)[0, 0] for x in f])
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 5.2))
    a1.semilogx(f, 20 * np.log10(np.abs(g)), label="sampled closed loop")
    a1.semilogx(f_m, 20 * np.log10(np.asarray(detail["gain_abs"])), "o", label="measured")
    a1.axhline(-3.0103, ls=":", lw=0.8)
    a1.set_ylabel("gain, dB")
    a1.legend(fontsize=8)
    a2.semilogx(f, np.unwrap(np.angle(g)) * DEG_PER_RAD)
    a2.semilogx(f_m, np.asarray(detail["phase_rad"]) * DEG_PER_RAD, "o")
    a2.set_ylabel("phase, deg")
    a2.set_xlabel("frequency, Hz")
    for a in (a1, a2):
        a.grid(True, which="both", lw=0.3)
    a1.set_title("Frequency response G_xx")
    out = _save(fig, path)
    plt.close(fig)
    return out


def vibration_plot(detail: dict, path: Path) -> Path:
    """|drift| (deg/hr) against frequency per vibration, x and y outputs; N and 2N marked."""
    plt = _figure()
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    groups: dict[str, list[tuple[float, float]]] = {}
    for run, r in zip(detail["runs"], detail["readings"]):
        for k, axis in enumerate("xy"):
            key = f"D_{axis} {run['kind'][:3]} {run['direction']}"
            groups.setdefault(key, []).append((run["frequency_hz"], abs(r["drift_fit_rad_s"][k]) * DEG_HR_PER_RAD_S))
    for key, pts in groups.items():
        pts.sort()
        fx, dy = zip(*pts)
        ax.loglog(fx, np.maximum(dy, 1e-9), "o-" if "lin" in key else "s--", ms=3, lw=0.8, label=key)
    n = detail["spin_frequency_hz"]
    for x, lab in ((n, "N"), (2 * n, "2N")):
        ax.axvline(x, color="k", lw=0.6)
        ax.text(x, ax.get_ylim()[1], lab, ha="center", va="bottom")
    ax.set_xlabel("vibration frequency, Hz")
    ax.set_ylabel("|rectified drift|, deg/hr")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=6, ncol=2)
    out = _save(fig, path)
    plt.close(fig)
    return out


def available() -> bool:
    """Whether matplotlib (the optional ``docs`` extra) is installed."""
    import importlib.util

    return importlib.util.find_spec("matplotlib") is not None


def write(out: str | Path, gyro: Gyro, loop: LoopDesign, details: dict) -> list[Path]:
    """The plots of the tests run (details of tdfg.lab.suite.LabResult), beside the sheet in `out`;
    none where matplotlib is not installed (:func:`available`)."""
    if not available():
        return []
    out = Path(out)
    paths = []
    if "x" in details.get("noise", {}):
        paths.append(allan_plot(details["noise"], out / "lab_allan.png"))
    if details.get("response", {}).get("gain_abs"):
        paths.append(bode_plot(gyro, loop, details["response"], out / "lab_bode.png"))
    if details.get("vibration", {}).get("runs"):
        paths.append(vibration_plot(details["vibration"], out / "lab_vibration.png"))
    return paths
