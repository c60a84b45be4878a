"""Inspecting an environment: rms levels, the strongest coherences, a summary and a plot (E-7)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tdfg import files, report
from tdfg.environment.description import Environment
from tdfg.environment.spectrum import CHANNELS
from tdfg.errors import TdfgError
from tdfg.units import STANDARD_GRAVITY_M_S2


def _coherences(env: Environment, count: int = 6) -> list[dict]:
    """The strongest band-integrated coherences |sum S_ab| / sqrt(sum S_aa sum S_bb) (E-7)."""
    f = env.grid_hz()
    s = env.csd_hz(f)
    tot = np.trapezoid(s, f, axis=0)
    d = np.sqrt(np.maximum(np.real(np.diag(tot)), 1e-300))
    out = []
    for a in range(6):
        for b in range(a + 1, 6):
            g = tot[a, b] / (d[a] * d[b])
            # the largest single-frequency coherence too (where both channels carry power)
            num = np.abs(s[:, a, b]) ** 2
            den = np.real(s[:, a, a]) * np.real(s[:, b, b])
            ok = den > 1e-12 * den.max() if den.max() > 0 else den > 0
            peak = float(np.sqrt(np.max(num[ok] / den[ok]))) if np.any(ok) else 0.0
            out.append(
                {
                    "pair": [CHANNELS[a], CHANNELS[b]],
                    "magnitude": float(abs(g)),
                    "phase_rad": float(np.angle(g)),
                    "max_coherence": min(peak, 1.0),
                }
            )
    out.sort(key=lambda c: -float(c["magnitude"]))  # type: ignore[arg-type]
    return out[:count]


def summary(env: Environment) -> dict:
    """rms per channel (SI), angular-acceleration rms, peaks, lever arm, strongest coherences."""
    acc = np.sqrt(np.maximum(np.diag(env.angular_accel_covariance()), 0.0))
    return {
        "name": env.name,
        "source": env.source,
        "rms": env.rms(),
        "angular_accel_rms_rad_s2": dict(zip(("W_x", "W_y", "W_z"), acc.tolist())),
        "peaks_hz": list(env.peaks_hz),
        "lever_arm_m": list(env.lever_arm_m),
        "parts": [f"{p.label}: {p.shape.describe()}" for p in env.parts]
        + ([f"table {env.table.source}"] if env.table is not None else []),
        "coherences": _coherences(env),
    }


def format_summary(env: Environment) -> str:
    """The summary in the report's units: deg/s, rad/s^2 and g."""
    s = summary(env)
    lines = [f"environment {env.name} ({env.source or 'built in code'})"]
    if env.description:
        lines.append(f"  {env.description}")
    lines.append("  lever arm (m): [{:g}, {:g}, {:g}]".format(*env.lever_arm_m))
    levels = report.table(
        ["axis", "rate rms deg/s", "ang. accel rms rad/s^2", "specific force rms g"],
        [
            [
                ax,
                math.degrees(s["rms"][f"W_{ax}"]),
                s["angular_accel_rms_rad_s2"][f"W_{ax}"],
                s["rms"][f"f_{ax}"] / STANDARD_GRAVITY_M_S2,
            ]
            for ax in "xyz"
        ],
        ["", ".4f", ".4f", ".4f"],
        widths=[4, 15, 23, 21],
        sep=" ",
    )
    lines += ["  " + line for line in levels.split("\n")]
    lines.append("  parts: " + "; ".join(s["parts"]))
    if s["peaks_hz"]:
        lines.append("  peaks (Hz): " + ", ".join(f"{f:.2f}" for f in s["peaks_hz"]))
    lines.append("  strongest coherences (over all frequencies, magnitude / phase deg / largest at one frequency):")
    for c in s["coherences"]:
        lines.append(
            f"    {c['pair'][0]}-{c['pair'][1]}: {c['magnitude']:.3f} / "
            f"{math.degrees(c['phase_rad']):+7.1f} / {c['max_coherence']:.3f}"
        )
    return "\n".join(lines)


def plot(env: Environment, path: str | Path) -> Path:
    """Auto-spectra (SI per Hz, log-log) and coherence / phase of the strongest pairs to a PNG."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise TdfgError(
            "plot: matplotlib is not installed (pip install matplotlib, or the project's 'docs' extra)"
        ) from None
    f = env.grid_hz()
    f = f[(f > 0)]
    s = env.csd_hz(f)
    auto = np.real(np.einsum("kii->ki", s))
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for i, c in enumerate(CHANNELS):
        (ax[0] if i < 3 else ax[1]).loglog(f, np.maximum(auto[:, i], 1e-300), label=c)
    ax[0].set_ylabel("rate PSD (rad/s)$^2$/Hz")
    ax[1].set_ylabel("specific force PSD (m/s$^2$)$^2$/Hz")
    for a in ax[:2]:
        top = a.get_lines()
        ymax = max(np.max(line.get_ydata()) for line in top)
        a.set_ylim(ymax * 1e-8, ymax * 3)
        a.legend(ncol=3, fontsize=8)
        a.grid(True, which="both", alpha=0.3)
    ph = ax[2].twinx()
    for coh in _coherences(env, 3):
        a, b = CHANNELS.index(coh["pair"][0]), CHANNELS.index(coh["pair"][1])
        den = np.sqrt(auto[:, a] * auto[:, b])
        ok = den > 1e-10 * den.max()
        g = np.where(ok, s[:, a, b] / np.where(ok, den, 1.0), np.nan)
        (line,) = ax[2].semilogx(f, np.abs(g), label=f"|coh| {coh['pair'][0]}-{coh['pair'][1]}")
        ph.semilogx(f, np.degrees(np.angle(g)), ":", color=line.get_color())
    ax[2].set_ylim(0, 1.05)
    ax[2].set_ylabel("coherence magnitude")
    ph.set_ylabel("phase, deg (dotted)")
    ph.set_ylim(-180, 180)
    ax[2].set_xlabel("frequency (Hz)")
    ax[2].legend(fontsize=8, loc="lower left")
    ax[2].grid(True, which="both", alpha=0.3)
    fig.suptitle(f"vibration environment {env.name}: CSD at the IMU")
    fig.tight_layout()
    try:
        return files.save_figure(fig, path)
    finally:
        plt.close(fig)
