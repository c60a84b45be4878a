"""Quadrature of tabulated spectra: the same spectrum as TOML parts and as a coarse CSV table.

A flat band with sharp edges (5 to 60 Hz, one coherent 6 x 6 matrix with rate-rate, rate-force
and force-force coherences) is exactly a two-row table (the table is linear per entry between rows
and zero outside). The TOML band is integrated on its own 600-point grid; the CSV table on
Environment.grid_hz(): its rows and, per segment, linear subdivisions (environment.table_grid_hz,
TABLE_POINTS_PER_DECADE per decade of the segment, at least its midpoint). Printed: each SEPP
entry above 1e-3 of its block's largest, the CSV value's relative difference from the TOML value,
for the table grid at several densities (0: rows and midpoints only, the former grid); then, for a
tilted band (S ~ 1/f) of 4 rows, the largest difference from the same piecewise-linear spectrum
tabulated on 64 rows.

Run: PYTHONPATH=. nice -n 10 python benchmarks/table_quadrature.py
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np

from tdfg import environment as env_mod
from tdfg import sepp
from tdfg import system as sy

LO_HZ, HI_HZ = 5.0, 60.0
CH = env_mod.CHANNELS


def band_matrix() -> np.ndarray:
    """A coherent covariance (6, 6) SI^2: rate rms 0.01 rad/s, force rms 1 m/s^2, random coherences."""
    rng = np.random.default_rng(4)
    v = rng.normal(size=(6, 3)) + 1j * rng.normal(size=(6, 3))
    c = v @ v.conj().T
    d = np.sqrt(np.real(np.diag(c)))
    rms = np.array([0.01, 0.01, 0.01, 1.0, 1.0, 1.0])
    return (rms / d)[:, None] * c * (rms / d)[None, :]


def write_csv(path: Path, f_hz: np.ndarray, s: np.ndarray) -> None:
    cols = ["frequency_hz"] + [f"S:{CH[a]}:{CH[b]}" for a in range(6) for b in range(a, 6)]
    rows = [",".join(cols)]
    for f, m in zip(f_hz, s):
        cells = [repr(float(f))]
        for a in range(6):
            for b in range(a, 6):
                z = m[a, b]
                cells.append(f"{z.real:.17g}" if a == b else f"{z.real:.17g}{z.imag:+.17g}j")
        rows.append(",".join(cells))
    path.write_text("\n".join(rows) + "\n")


def toml_band(c: np.ndarray) -> env_mod.Environment:
    """The flat band as a parametric part with the matrix c (its integral)."""
    band = env_mod.Band(LO_HZ, HI_HZ)
    return env_mod.Environment(name="band", parts=(env_mod.Part("band", band, c),))


def flat(prediction: sepp.Prediction) -> dict[str, float]:
    out = {}
    for block, rows in (
        ("sensor", prediction.sensor_drift_rad_s),
        ("system", prediction.system_drift_rad_s),
        ("accel", prediction.system_accel_m_s2),
    ):
        for k, v in rows.items():
            for i in range(3):
                out[f"{block} {k} {'xyz'[i]}"] = float(v[i])
    return out


def predict(system, env: env_mod.Environment, grid_hz: np.ndarray | None = None) -> dict[str, float]:
    g = env.grid_hz() if grid_hz is None else grid_hz
    w = 2 * math.pi * g
    return flat(
        sepp.predict_system_errors(system, env_mod.Spectrum(w, env.csd_hz(g) / (2 * math.pi), accept_band_loss=True))
    )


def table_grid(x: np.ndarray, per_decade: float) -> np.ndarray:
    """The table grid at per_decade points per decade; 0: rows and midpoints (the former grid)."""
    if per_decade == 0:
        g = np.unique(np.concatenate([x, 0.5 * (x[1:] + x[:-1])]))
        return g[g > 0]
    return env_mod.table_grid_hz(x, per_decade)


def main() -> None:
    system = sy.load_system("sdg1")  # the report's system, 25 Hz loop, 50 ppm torquer asymmetry
    c = band_matrix()
    ref = predict(system, toml_band(c))
    dens = c / (HI_HZ - LO_HZ)
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "band.csv"
        write_csv(p, np.array([LO_HZ, HI_HZ]), np.array([dens, dens]))
        table_env = env_mod.load_environment(p)
        x = table_env.table.frequency_hz if table_env.table is not None else np.array([])
        densities = (0, 25, 50, 100, 200, 400)
        got = {n: predict(system, table_env, table_grid(x, n)) for n in densities}
        got_default = predict(system, table_env)
        # tilted band: 4 rows against the same spectrum on 64 rows
        f4 = np.geomspace(LO_HZ, HI_HZ, 4)
        s4 = np.array([dens * (f / LO_HZ) ** -1 for f in f4])
        write_csv(p, f4, s4)
        coarse = env_mod.load_environment(p)
        f64 = np.unique(np.concatenate([np.linspace(a, b, 22) for a, b in zip(f4[:-1], f4[1:])]))
        assert coarse.table is not None
        write_csv(p, f64, coarse.table.value(f64))
        fine = env_mod.load_environment(p)
        tilt_ref = predict(system, fine, table_grid(f64, 2000))
        tilt = {n: predict(system, coarse, table_grid(f4, n)) for n in densities}
        tilt_default = predict(system, coarse)
    peak = {b: max(abs(v) for k, v in ref.items() if k.startswith(b)) for b in ("sensor", "system", "accel")}
    keys = [k for k, v in ref.items() if abs(v) > 1e-3 * peak[k.split()[0]]]
    print("# flat band 5-60 Hz: CSV (2 rows) / TOML - 1, table grid at N points per decade (0: rows + midpoints)")
    print(f"{'row':48}" + "".join(f"{n:>10}" for n in densities) + f"{'default':>10}")
    worst = dict.fromkeys(list(densities) + ["default"], 0.0)
    for k in keys:
        cells = []
        for n in densities:
            e = got[n][k] / ref[k] - 1
            worst[n] = max(worst[n], abs(e))
            cells.append(f"{e:10.1e}")
        e = got_default[k] / ref[k] - 1
        worst["default"] = max(worst["default"], abs(e))
        print(f"{k:48}" + "".join(cells) + f"{e:10.1e}")
    print(f"{'largest |difference|':48}" + "".join(f"{worst[n]:10.1e}" for n in list(densities) + ["default"]))
    print("\n# tilted band (S ~ 1/f), 4 rows against the same spectrum on 64 rows (2000 per decade), largest |diff|")
    worst_t = {}
    for n in densities:
        worst_t[n] = max(abs(tilt[n][k] / tilt_ref[k] - 1) for k in keys if abs(tilt_ref[k]) > 0)
    wd = max(abs(tilt_default[k] / tilt_ref[k] - 1) for k in keys if abs(tilt_ref[k]) > 0)
    print(f"{'largest |difference|':48}" + "".join(f"{worst_t[n]:10.1e}" for n in densities) + f"{wd:10.1e}")


if __name__ == "__main__":
    main()
