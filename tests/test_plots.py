"""Every plot path, drawn with the Agg backend: `tdfg env plot`, `tdfg trade --plot`, and the figure
scripts in docs/ that draw with matplotlib (make_system_figures.py, make_figures.py; trade_figures.py
draws through trade.plot, tested here by `tdfg trade --plot`). Each test catches the figures as they
are saved and checks what they show against the library's own numbers, and that the file is an
image of the named format."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402

import tdfg  # noqa: E402
from tdfg import cli  # noqa: E402

DOCS = Path(__file__).resolve().parents[1] / "docs"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def saved(monkeypatch):
    """The figures saved while the test runs, in order (Figure.savefig wrapped)."""
    figures: list[Figure] = []
    original = Figure.savefig

    def savefig(self, *args, **kwargs):
        figures.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    return figures


def _script(name: str):
    spec = importlib.util.spec_from_file_location(f"docs_{name}", DOCS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _run(argv, capsys) -> str:
    rc = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert rc == 0, err
    return out


def test_env_plot_draws_the_environments_spectra(tmp_path, saved, capsys):
    """Three panels (rate and specific-force auto-spectra, coherence with its phase on a twin
    axis); the auto-spectra are the environment's CSD diagonal on its grid, per Hz."""
    path = tmp_path / "env.png"
    _run(["env", "plot", "harmonic", "-o", path], capsys)
    assert path.read_bytes()[:8] == PNG
    assert len(saved) == 1
    fig = saved[0]
    assert len(fig.axes) == 4  # three panels and the phase axis
    env = tdfg.load_environment("harmonic")
    f = env.grid_hz()
    f = f[f > 0]
    auto = np.real(np.einsum("kii->ki", env.csd_hz(f)))
    rate, force = fig.axes[0].get_lines(), fig.axes[1].get_lines()
    assert [line.get_label() for line in rate + force] == ["W_x", "W_y", "W_z", "f_x", "f_y", "f_z"]
    for i, line in enumerate(rate + force):
        np.testing.assert_array_equal(line.get_xdata(), f)
        np.testing.assert_array_equal(line.get_ydata(), np.maximum(auto[:, i], 1e-300))
    assert fig.axes[0].get_xscale() == "log" and fig.axes[0].get_yscale() == "log"
    coherences = fig.axes[2].get_lines()
    assert coherences and all(np.nanmax(line.get_ydata()) <= 1 + 1e-12 for line in coherences)


def test_trade_plot_draws_the_sweep(tmp_path, saved, capsys, monkeypatch):
    """The total system drift against the swept bandwidth, its optimum marked, and each principal
    mechanism's |vector|: the same numbers the command prints as JSON."""
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "trade.png"
    out = _run(
        ["trade", "--env", "harmonic", "--sweep", "bandwidth_hz=10,25,50", "--plot", path, "--json", "--no-cache"],
        capsys,
    )
    result = json.loads(out)
    assert path.read_bytes()[:8] == PNG
    assert len(saved) == 1 and len(saved[0].axes) == 1
    ax = saved[0].axes[0]
    lines = {line.get_label(): line for line in ax.get_lines()}
    x = [p["values"]["bandwidth_hz"] for p in result["points"]]
    np.testing.assert_array_equal(lines["total"].get_xdata(), x)
    np.testing.assert_allclose(lines["total"].get_ydata(), [p["total_deg_hr"] for p in result["points"]], rtol=1e-12)
    opt = result["optimum"]
    assert lines["optimum"].get_xdata()[0] == opt["values"]["bandwidth_hz"]
    assert lines["optimum"].get_ydata()[0] == pytest.approx(opt["total_deg_hr"], rel=1e-12)
    mechanisms = [k for k in lines if k not in ("total", "optimum")]
    assert mechanisms, "no mechanism drawn"
    for label in mechanisms:
        key = label.replace(" ", "_")
        expected = [float(np.linalg.norm(p["system_drift_deg_hr"][key])) for p in result["points"]]
        np.testing.assert_allclose(lines[label].get_ydata(), expected, rtol=1e-12)
    assert ax.get_xscale() == "log"


def test_system_figures_draw_the_comparison_rows(tmp_path, saved, monkeypatch, capsys):
    """docs/make_system_figures.py: three figures (sensor, system, acceleration), two panels each
    (25 and 50 Hz); every tdfg bar is |the library's number| of helicopter.comparison_rows."""
    module = _script("make_system_figures")
    monkeypatch.setattr(module, "HERE", tmp_path)
    rows: dict[str, list] = {}
    original = module.helicopter.comparison_rows

    def comparison_rows(loop, pred):
        rows[loop] = original(loop, pred)
        return rows[loop]

    monkeypatch.setattr(module.helicopter, "comparison_rows", comparison_rows)
    module.main()
    capsys.readouterr()
    assert len(saved) == 3
    for (block, _, name), fig in zip(module.BLOCKS, saved):
        assert (tmp_path / name).read_bytes()[:8] == PNG
        assert len(fig.axes) == 2
        for ax, loop in zip(fig.axes, ("25hz", "50hz")):
            sel = [r for r in rows[loop] if r[1] == block]
            mechs = list(dict.fromkeys(r[2] for r in sel))
            bars = ax.containers
            assert len(bars) == 6  # report and tdfg, three axes
            for k, axis in enumerate("xyz"):
                ours = [abs(next(r[5] for r in sel if r[2] == m and r[3] == axis)) for m in mechs]
                np.testing.assert_array_equal([b.get_height() for b in bars[2 * k + 1]], ours)


def test_replay_figure_draws_the_series_of_the_rrd(tmp_path, saved, monkeypatch, capsys, sdg1):
    """docs/make_figures.py: four panels (tilt, torque, rate, drift) drawn from the series stored in
    a replay, read back by tdfg.replay.scalars; here the replay of a short recorded run."""
    from tdfg import loop as loop_mod
    from tdfg import replay
    from tdfg.closedloop import ClosedLoop
    from tdfg.motion import AngularSine

    cl = ClosedLoop(sdg1, loop_mod.loop_preset("25hz", sdg1))
    res = cl.run(AngularSine("x", 0.05, 12.0), duration_s=0.02, settle_s=0.0, record=True)
    rrd = tmp_path / "out" / "bandwidth" / "bandwidth.rrd"
    rrd.parent.mkdir(parents=True)
    replay.write_rrd(rrd, cl.sim, res.arrays())
    (tmp_path / "docs").mkdir()
    module = _script("make_figures")
    monkeypatch.setattr(module, "ROOT", tmp_path)
    assert module.main() == 0
    capsys.readouterr()
    assert (tmp_path / "docs" / "bandwidth_replay.png").read_bytes()[:8] == PNG
    assert len(saved) == 1
    fig = saved[0]
    assert len(fig.axes) == 4
    s = replay.scalars(rrd)
    tilt, torque, rate, drift = (ax.get_lines() for ax in fig.axes)
    for k, line in zip("xy", tilt):
        np.testing.assert_array_equal(line.get_ydata(), s[f"/signals/tilt/{k}_mrad"][1])
    for k, line in zip("xy", torque):
        np.testing.assert_array_equal(line.get_ydata(), s[f"/signals/torque/M{k}_uNm"][1])
    np.testing.assert_array_equal(rate[0].get_ydata(), 1e-3 * s["/signals/rate/x_true_mrad_s"][1])
    np.testing.assert_array_equal(rate[1].get_ydata(), 1e-3 * s["/signals/rate/x_indicated_mrad_s"][1])
    for k, line in zip("xy", drift):
        np.testing.assert_array_equal(line.get_xdata(), s[f"/signals/drift/{k}_deg_hr"][0])
        np.testing.assert_array_equal(line.get_ydata(), s[f"/signals/drift/{k}_deg_hr"][1])
    # the tilt the replay stores is the run's, in mrad (a non-trivial series)
    assert np.max(np.abs(s["/signals/tilt/x_mrad"][1])) > 0
