"""Torquer asymmetry for lines, a Gaussian band and their mixture: the multibody gyro against the
spectral prediction with the peaks as lines and with the whole spectrum Gaussian.

Three environments, rate about vehicle x only (rms 0.01 rad/s in each part used), the SDG-1 on
its driven case, 25 Hz loop: a line (a peak at 13.33 Hz of width 0.01 Hz, on a bin of the 1.2 s
period, which carries it whole: a sine of constant amplitude), a band (5 to 60 Hz, flat, sharp
edges, 66 bins) and both. The multibody asymmetry drift is the half difference of two runs
with the torquer asymmetry +a and -a (a = 2e-4; everything even in a cancels), over one whole
period after the default settle. Predictions: errormodel.error_terms with the density (Gaussian
<|M|> = sqrt(2/pi) sigma), with the peak as a line (errormodel.mean_abs_mixture), and for the
realisation's own lines (its exact one-period <|M|>). Table 1: seed 0, multibody against the
three. Table 2: the realisation's own prediction (which table 1 shows equal to the multibody)
averaged over SEEDS seeds, against the two spectral ones: one realisation of a band has few
lines, and its mean |M| scatters by a few percent from seed to seed.

Run: PYTHONPATH=. nice -n 10 python benchmarks/asymmetry_lines.py [--period S]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from tdfg import environment as env_mod
from tdfg import errormodel
from tdfg import gyro as gyro_mod
from tdfg import loop as loop_mod
from tdfg.closedloop import ClosedLoop
from tdfg.model import ModelOptions
from tdfg.units import DEG_HR_PER_RAD_S

A = 2e-4
RMS = 0.01
SEEDS = 60

LINE = {
    "frequency_hz": 16 / 1.2,
    "width_hz": 0.01,
    "rate_rms_rad_s": [RMS, 0.0, 0.0],
    "force_rms_m_s2": [0.0, 0.0, 0.0],
}
BAND = {"band_hz": [5.0, 60.0], "rate_rms_rad_s": [RMS, 0.0, 0.0], "force_rms_m_s2": [0.0, 0.0, 0.0]}
ENVIRONMENTS = {
    "line": {"name": "line", "peak": [LINE]},
    "band": {"name": "band", "broadband": [BAND]},
    "mixture": {"name": "mixture", "peak": [LINE], "broadband": [BAND]},
}


def predictions(gyro, env: env_mod.Environment, real) -> dict[str, np.ndarray]:
    """Asymmetry drift (2,) rad/s: Gaussian, lines, and the realisation's own."""
    lp = loop_mod.loop_preset("25hz", gyro, scale_factor_asymmetry=A)
    spectrum = env.spectrum()
    kw = {"gravity_m_s2": (0.0, 0.0, 0.0), "only": ("torquer_asymmetry",)}
    out = {
        "gaussian": errormodel.error_terms(gyro, lp, spectrum=spectrum.without_lines(), **kw)[
            "torquer_asymmetry"
        ].drift_rad_s,
        "lines": errormodel.error_terms(gyro, lp, spectrum=spectrum, **kw)["torquer_asymmetry"].drift_rad_s,
    }
    out["realisation"] = errormodel.error_terms(
        gyro, lp, real.motion(), gravity_m_s2=(0.0, 0.0, 0.0), only=("torquer_asymmetry",)
    )["torquer_asymmetry"].drift_rad_s
    return out


def simulated(gyro, real, period_s: float) -> np.ndarray:
    """Half difference of the mean rate error (2,) rad/s over one period, asymmetry +A and -A."""
    drifts = []
    for a in (A, -A):
        lp = loop_mod.loop_preset("25hz", gyro, scale_factor_asymmetry=a)
        cl = ClosedLoop(gyro, lp, ModelOptions(platform="driven", gravity_m_s2=(0.0, 0.0, 0.0)), output_rate_hz=5000.0)
        res = cl.run(real.motion(), period_s, record=True, progress=False)
        arr = res.arrays()
        n = int(round(period_s * 5000.0))
        err = arr["indicated_increment_rad"][-n:] - arr["true_increment_rad"][-n:, :2]
        drifts.append(err.sum(axis=0) / period_s)
    return (drifts[0] - drifts[1]) / 2


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--period", type=float, default=1.2)
    ap.add_argument("--no-sim", action="store_true", help="table 2 only")
    args = ap.parse_args()
    gyro = gyro_mod.load_gyro("sdg1")
    print(f"# torquer asymmetry drift (deg/hr), a = {A:g}, rate rms {RMS} rad/s about x per part, 25 Hz loop, seed 0")
    print(
        f"{'env':>8}{'axis':>5}{'multibody':>11}{'lines':>10}{'gaussian':>10}{'realis.':>10}{'lines/sim':>10}{'gauss/sim':>10}"
    )
    d = DEG_HR_PER_RAD_S
    ens = {}
    for name, data in ENVIRONMENTS.items():
        env = env_mod.from_dict(data)
        real = env.realise(args.period, 5000.0, 0, max_frequency_hz=358.0)
        pred = predictions(gyro, env, real)
        ens[name] = pred
        if args.no_sim:
            continue
        sim = simulated(gyro, real, args.period)
        for k in range(2):
            print(
                f"{name:>8}{'xy'[k]:>5}{sim[k] * d:11.5f}{pred['lines'][k] * d:10.5f}{pred['gaussian'][k] * d:10.5f}"
                f"{pred['realisation'][k] * d:10.5f}{pred['lines'][k] / sim[k]:10.4f}"
                f"{pred['gaussian'][k] / sim[k]:10.4f}",
                flush=True,
            )
    print(f"\n# the realisation's own prediction over {SEEDS} seeds (mean, standard error) against the spectral ones")
    print(
        f"{'env':>8}{'axis':>5}{'seeds':>11}{'s.e.':>9}{'lines':>10}{'gaussian':>10}{'lines/seeds':>12}{'gauss/seeds':>12}"
    )
    lp = loop_mod.loop_preset("25hz", gyro, scale_factor_asymmetry=A)
    for name, data in ENVIRONMENTS.items():
        env = env_mod.from_dict(data)
        vals = np.array(
            [
                errormodel.error_terms(
                    gyro,
                    lp,
                    env.realise(args.period, 5000.0, seed, max_frequency_hz=358.0).motion(),
                    gravity_m_s2=(0.0, 0.0, 0.0),
                    only=("torquer_asymmetry",),
                )["torquer_asymmetry"].drift_rad_s
                for seed in range(1, SEEDS + 1)
            ]
        )
        mean, se = vals.mean(axis=0), vals.std(axis=0) / math.sqrt(SEEDS)
        p = ens[name]
        for k in range(2):
            print(
                f"{name:>8}{'xy'[k]:>5}{mean[k] * d:11.5f}{se[k] * d:9.5f}{p['lines'][k] * d:10.5f}"
                f"{p['gaussian'][k] * d:10.5f}{p['lines'][k] / mean[k]:12.4f}{p['gaussian'][k] / mean[k]:12.4f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
