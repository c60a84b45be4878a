"""Rerun replays: the gyro's bodies moving (deflections exaggerated, and said so) and its signals.

Every replay is a new recording (application id ``tdfg``, a random recording id, and a recording
name that says what was run), so that any number of replays open side by side in one viewer;
one recording per file (the variants of a scenario: one file each, tdfg.scenarios._common).

Geometry comes from the model's display geoms (tdfg.model: gimbal rings with their flexures, the
shaft's hub arms, the rotor's rim and arms); every gimbal also gets its two hinge axes drawn from
the model's joints. Poses come from the recorded qpos with every flexure-hinge angle multiplied by
the exaggeration factor, put through mj_kinematics on a scratch MjData, twice: in the case frame
(the platform's motion removed, the spin shown) and in the shaft frame (the spin removed too, so
that what moves is the gimbals' wobble and the rotor's tilt). Poses go out at every recorded
sample unless ``pose_rate_hz`` asks for fewer; the note says how many fall in a revolution.

High-rate series go out with ``send_columns``, decimated to at most ``series_rate_hz``. Display
units (mrad, uN m, mrad/s, deg/hr) are an edge: entity names carry them. The spin rate is shown
as its deviation from the motor's command, the gimbal angles as a summary (gimbal 0's deflection
magnitude, and the largest over all gimbals) with each hinge angle one click away (hidden).
"""

from __future__ import annotations

import math
import subprocess
import sys
import uuid
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from tdfg import files
from tdfg.errors import TdfgValueError
from tdfg.sim import Simulation
from tdfg.units import DEG_HR_PER_RAD_S

APPLICATION_ID = "tdfg"
VIEWS = ("case_frame", "shaft_frame")
TARGET_DISPLAY_RAD = 0.25  # automatic exaggeration: the largest deflection drawn at about this angle
X_COLOUR, Y_COLOUR = [230, 120, 30], [40, 120, 220]
TRUE_X, TRUE_Y = [150, 80, 20], [20, 60, 130]


ReplayError = TdfgValueError  # the one kind of bad input (tdfg.InputError), under the name this module raises


def _decimate(n: int, time_s: np.ndarray, rate_hz: float | None) -> np.ndarray:
    if n < 2 or rate_hz is None:
        return np.arange(n)
    dt = float(np.median(np.diff(time_s)))
    step = max(1, int(round(1.0 / (rate_hz * dt))))
    return np.arange(0, n, step)


def _xyzw(q_wxyz: np.ndarray) -> np.ndarray:
    return np.concatenate([q_wxyz[..., 1:], q_wxyz[..., :1]], axis=-1)


def _hinge_qpos(sim: Simulation) -> np.ndarray:
    return np.concatenate([sim.h.inner_qpos, sim.h.outer_qpos])


def auto_exaggeration(runs: Sequence[tuple[Simulation, dict[str, np.ndarray]]]) -> float:
    """A 1-2-5 factor that draws the largest flexure-hinge angle of the runs (their 99.5th
    percentile) at about TARGET_DISPLAY_RAD; 1 if nothing deflects."""
    peaks = [
        float(np.percentile(np.abs(np.asarray(d["qpos"])[:, _hinge_qpos(s)]), 99.5)) for s, d in runs if len(d["qpos"])
    ]
    peak = max(peaks, default=0.0)
    if not peak > 0:
        return 1.0
    raw = TARGET_DISPLAY_RAD / peak
    if raw <= 1:
        return 1.0
    decade = 10.0 ** math.floor(math.log10(raw))
    return min(1e6, max(m * decade for m in (1.0, 2.0, 5.0) if m * decade <= raw))


def _shapes(m: mujoco.MjModel, b: int) -> dict[str, Any]:
    """The display geoms of body b as batched Rerun shapes (body frame): name -> archetype.
    Translucent geoms (the case, the platform) are drawn as wireframes over a transparent fill."""
    by_kind: dict[int, list[int]] = {}
    for g in range(m.ngeom):
        if m.geom_bodyid[g] == b:
            by_kind.setdefault(int(m.geom_type[g]), []).append(g)
    out: dict[str, Any] = {}
    for kind, gs in by_kind.items():
        size = m.geom_size[gs]
        pos, quat = m.geom_pos[gs], _xyzw(m.geom_quat[gs])
        rgba = m.geom_rgba[gs]
        colours = (np.clip(np.column_stack([rgba[:, :3], np.maximum(rgba[:, 3], 0.6)]), 0, 1) * 255).astype(np.uint8)
        translucent = bool(np.all(rgba[:, 3] < 1))
        fill = rr.components.FillMode.TransparentFillMajorWireframe if translucent else rr.components.FillMode.Solid
        if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
            out["cylinders"] = rr.Cylinders3D(
                lengths=2 * size[:, 1],
                radii=size[:, 0],
                centers=pos,
                quaternions=quat,
                colors=colours,
                fill_mode=fill,
            )
        elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            # Rerun's capsule starts at its origin and runs along +z; MuJoCo's is centred
            axis = np.array([_rotate(q, [0.0, 0.0, 1.0]) for q in m.geom_quat[gs]])
            out["capsules"] = rr.Capsules3D(
                lengths=2 * size[:, 1],
                radii=size[:, 0],
                translations=pos - axis * size[:, 1:2],
                quaternions=quat,
                colors=colours,
            )
        elif kind == mujoco.mjtGeom.mjGEOM_BOX:
            out["boxes"] = rr.Boxes3D(
                half_sizes=size[:, :3], centers=pos, quaternions=quat, colors=colours, fill_mode=fill
            )
    return out


def _rotate(q_wxyz, v) -> np.ndarray:
    out = np.zeros(3)
    mujoco.mju_rotVecQuat(out, np.asarray(v, float), np.asarray(q_wxyz, float))
    return out


def _hinge_axes(m: mujoco.MjModel, i: int) -> rr.LineStrips3D:
    """Gimbal i's inner hinge axis (to the shaft) and outer hinge axis (to the rotor), in the
    gimbal's frame, from the model's joints; both pass through the centre of support."""
    from tdfg.model import INNER_FLEXURE, OUTER_FLEXURE

    inner = m.joint(f"gimbal{i}_inner")
    outer = m.joint(f"gimbal{i}_outer")
    seg = int(m.jnt_bodyid[outer.id])
    a_in = np.asarray(m.jnt_axis[inner.id], float)
    a_out = _rotate(m.body_quat[seg], m.jnt_axis[outer.id])
    p_out = m.body_pos[seg] + _rotate(m.body_quat[seg], m.jnt_pos[outer.id])
    from tdfg.model import RIM_M

    half = RIM_M + 0.003  # out past the rim, so that both axes show beyond the arms along them
    strips = [[-half * a_in, half * a_in], [p_out - half * a_out, p_out + half * a_out]]
    return rr.LineStrips3D(
        strips,
        radii=[0.0002, 0.0002],
        colors=[(np.array(c[:3]) * 255).astype(np.uint8) for c in (INNER_FLEXURE, OUTER_FLEXURE)],
        labels=[f"g{i} inner hinge", f"g{i} outer hinge"],
        show_labels=i == 0,
    )


def _log_geometry(rec: rr.RecordingStream, m: mujoco.MjModel, gimbals: int) -> dict[str, list[int]]:
    """Static shapes in each body's frame, in both views; returns each view's bodies."""
    bodies: dict[str, list[int]] = {v: [] for v in VIEWS}
    for b in range(1, m.nbody):
        name = m.body(b).name
        for view in VIEWS:
            if view == "shaft_frame" and name in ("platform", "case", "carriage"):
                continue  # in the shaft frame they would spin backwards at the spin rate
            shapes = _shapes(m, b)
            if not shapes:
                continue
            bodies[view].append(b)
            for part, shape in shapes.items():
                rec.log(f"{view}/{name}/{part}", shape, static=True)
    for view in VIEWS:
        for i in range(gimbals):
            rec.log(f"{view}/gimbal{i}/hinge_axes", _hinge_axes(m, i), static=True)
    return bodies


def _note(name: str, exaggeration: float, gimbals: int, per_rev: float) -> str:
    return (
        f"**{name}**  \n"
        f"Flexure-hinge angles drawn **x{exaggeration:g}**. Left: case frame, spinning "
        f"({per_rev:.1f} poses/rev). Right: shaft frame (spin removed). {gimbals} nested gimbal ring(s); "
        "red: inner flexures and hinge (to the shaft), orange: outer (to the rotor)."
        + (
            "  \n**Fewer than 10 poses per revolution: the spin strobes; raise the output rate.**"
            if per_rev < 10
            else ""
        )
    )


def blueprint(exaggeration: float, gimbals: int) -> rrb.Blueprint:
    """Two 3D views (case frame, shaft frame) over the note, beside six linked time-series panels
    in a grid (three rows: tall enough for several labels on every y axis)."""
    eye = rrb.EyeControls3D(position=(0.04, -0.052, 0.045), look_target=(0.0, 0.0, -0.003), eye_up=(0.0, 0.0, 1.0))

    def series(origin: str, name: str, **kw: Any) -> rrb.TimeSeriesView:
        return rrb.TimeSeriesView(
            origin=origin,
            name=name,
            axis_x=rrb.TimeAxis(link="LinkToGlobal"),
            plot_legend=rrb.PlotLegend(corner="RightTop"),
            **kw,
        )

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Horizontal(
                    rrb.Spatial3DView(
                        origin="case_frame",
                        name=f"case frame, deflections x{exaggeration:g}",
                        eye_controls=eye,
                        line_grid=False,
                    ),
                    rrb.Spatial3DView(
                        origin="shaft_frame",
                        name=f"shaft frame (spin removed), deflections x{exaggeration:g}",
                        eye_controls=eye,
                        line_grid=False,
                    ),
                ),
                rrb.TextDocumentView(origin="note", name="note"),
                row_shares=[6, 1],
            ),
            rrb.Grid(
                series("signals/tilt", "rotor tilt, case frame (mrad)"),
                series(
                    "signals/gimbal",
                    f"gimbal deflection |inner, outer| (mrad), {gimbals} gimbal(s)",
                    overrides={"/signals/gimbal/each": rrb.EntityBehavior(visible=False)},
                ),
                series("signals/torque", "torquer torque (uN m)"),
                series("signals/rate", "case rate: indicated, true (mrad/s)"),
                series("signals/drift", "drift: indicated - true (deg/hr)"),
                series("signals/spin", "spin rate - motor command (mrad/s)"),
                grid_columns=2,
            ),
            column_shares=[1, 1],
        ),
        rrb.TimePanel(state="collapsed", timeline="time", playback_speed=0.01),
        collapse_panels=True,
    )


def check_exaggeration(exaggeration: float) -> float:
    """`exaggeration` (the factor on every hinge angle in the replay), refused with a ReplayError
    unless it is a positive finite number."""
    if not (math.isfinite(exaggeration) and exaggeration > 0):
        raise ReplayError(f"exaggeration: must be a positive finite factor, got {exaggeration!r}")
    return float(exaggeration)


def write_rrd(
    path: str | Path,
    sim: Simulation,
    data: dict[str, np.ndarray],
    exaggeration: float | None = None,
    pose_rate_hz: float | None = None,
    series_rate_hz: float = 2000.0,
    name: str = "tdfg",
    keep_platform: bool = False,
) -> Path:
    """Write a Rerun replay of one recorded closed-loop run, atomically, as one new recording.

    One recording per file: the viewer (0.41) shows only the first recording of a file that holds
    several. The file is written through a temporary file and a rename (tdfg.files).

    Parameters
    ----------
    path : str or pathlib.Path
        The ``.rrd`` file to write (replaced if it exists).
    sim : tdfg.sim.Simulation
        The simulation that made the run: its model, gyro and handles give the geometry and the
        hinge joints.
    data : dict of str to ndarray
        The run's recorded series (``RunResult.arrays()``): ``time_s`` (n,) s, ``qpos`` (n, nq),
        ``tilt_rad`` (n, 2) rad, ``indicated_rate_rad_s`` (n, 2) and ``true_rate_rad_s`` (n, 3)
        rad/s, ``torque_n_m`` (n, 2) N m, ``spin_rate_rad_s`` (n,) rad/s.
    exaggeration : float, optional
        Factor on every flexure-hinge angle in the drawing; None: :func:`auto_exaggeration` of
        this run.
    pose_rate_hz : float, optional
        Poses sent per second of run time, Hz; None: every recorded sample.
    series_rate_hz : float, optional
        Highest rate of the time series sent, Hz (default 2000; decimated above it).
    name : str, optional
        The recording's name in the viewer.
    keep_platform : bool, optional
        Draw the case frame with the platform's motion kept (default: removed).

    Returns
    -------
    pathlib.Path
        `path`.

    Raises
    ------
    ReplayError
        When `exaggeration`, `pose_rate_hz` or `series_rate_hz` is not a positive finite number.
    tdfg.files.OutputError
        When `path` cannot be written (a folder, a symbolic link, a folder that is not writable).
    """
    exaggeration = check_exaggeration(auto_exaggeration([(sim, data)]) if exaggeration is None else exaggeration)
    for key, rate in (("pose_rate_hz", pose_rate_hz), ("series_rate_hz", series_rate_hz)):
        if rate is not None and not (math.isfinite(rate) and rate > 0):
            raise ReplayError(f"{key}: must be a positive finite rate, got {rate!r}")
    with files.atomic_path(path) as tmp:
        _write(tmp, sim, data, exaggeration, pose_rate_hz, series_rate_hz, name, keep_platform)
    return Path(path)


def rerun_command(*args: str) -> list[str]:
    """The rerun command-line tool of the installed rerun-sdk, with arguments: the binary its
    ``rerun_cli`` package bundles (what ``python -m rerun`` runs, without starting Python and
    importing the SDK: 0.06 s a call against 1.1 s), else ``python -m rerun_cli``; the tool's own
    RERUN_CLI_PATH overrides both."""
    import importlib.util
    import os

    if os.environ.get("RERUN_CLI_PATH"):
        return [os.environ["RERUN_CLI_PATH"], *args]
    spec = importlib.util.find_spec("rerun_cli")
    if spec is not None and spec.origin is not None:
        binary = Path(spec.origin).parent / ("rerun.exe" if sys.platform.startswith("win") else "rerun")
        if binary.is_file() and os.access(binary, os.X_OK):
            return [str(binary), *args]
    return [sys.executable, "-m", "rerun_cli", *args]


def verify(path: str | Path, *more: str | Path) -> tuple[bool, str]:
    """``rerun rrd verify PATH...``: (passed, its output); several files in one call pass only
    if every one does."""
    paths = [str(p) for p in (path, *more)]
    done = subprocess.run(rerun_command("rrd", "verify", *paths), capture_output=True, text=True, timeout=600)
    return done.returncode == 0, (done.stdout + done.stderr).strip()


def spin_command_rad_s(sim: Simulation, data: dict[str, np.ndarray]) -> float:
    """The spin motor's speed command (its velocity servo's ctrl), else the first recorded rate."""
    ctrl = float(sim.data.ctrl[sim.h.spin_actuator])
    if ctrl != 0.0 and math.isfinite(ctrl):
        return ctrl
    return float(np.asarray(data["spin_rate_rad_s"])[0])


def _poses(
    sim: Simulation,
    qpos: np.ndarray,
    exaggeration: float,
    bodies: list[int],
    shaft_frame: bool,
    keep_platform: bool = False,
) -> tuple[dict[int, np.ndarray], dict[int, np.ndarray]]:
    """Body poses for each qpos row: hinge angles exaggerated, the platform at rest (case frame;
    `keep_platform`: where it was, so that the case is seen turning), and for the shaft frame the
    spin angle at zero."""
    model, h = sim.model, sim.h
    hinge_q = _hinge_qpos(sim)
    platform_q = [
        (int(model.jnt_qposadr[j]), int(model.jnt_qposadr[j + 1]) if j + 1 < model.njnt else model.nq)
        for j in range(model.njnt)
        if model.joint(j).name.startswith("platform")
    ]
    scratch = mujoco.MjData(model)
    trans = {b: np.empty((len(qpos), 3)) for b in bodies}
    quats = {b: np.empty((len(qpos), 4)) for b in bodies}
    for r, q in enumerate(qpos):
        scratch.qpos[:] = q
        scratch.qpos[hinge_q] *= exaggeration
        if not keep_platform:
            for a, b in platform_q:
                scratch.qpos[a:b] = model.qpos0[a:b]
        if shaft_frame:
            scratch.qpos[h.spin_qpos] = 0.0
        mujoco.mj_kinematics(model, scratch)
        for b in bodies:
            trans[b][r] = scratch.xpos[b]
            quats[b][r] = _xyzw(scratch.xquat[b])
    return trans, quats


def _write(
    tmp: Path,
    sim: Simulation,
    data: dict[str, np.ndarray],
    exaggeration: float,
    pose_rate_hz: float | None,
    series_rate_hz: float,
    name: str,
    keep_platform: bool = False,
) -> None:
    model, h = sim.model, sim.h
    gimbals = sim.gyro.gimbal.count
    # a fresh random id: two runs, even of the same command, are two recordings (never spliced)
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
    rec.save(tmp, default_blueprint=blueprint(exaggeration, gimbals))
    rec.send_recording_name(name)
    t = np.asarray(data["time_s"], dtype=float)
    qpos = np.asarray(data["qpos"], dtype=float)
    spin = np.asarray(data["spin_rate_rad_s"], dtype=float)
    bodies = _log_geometry(rec, model, gimbals)

    # poses
    idx = _decimate(len(t), t, pose_rate_hz)
    dt_pose = float(np.median(np.diff(t[idx]))) if len(idx) > 1 else 0.0
    per_rev = 2 * math.pi / (abs(float(np.median(spin))) * dt_pose) if dt_pose > 0 and np.median(spin) else math.inf
    rec.log(
        "note",
        rr.TextDocument(_note(name, exaggeration, gimbals, per_rev), media_type="text/markdown"),
        static=True,
    )
    times = [rr.TimeColumn("time", duration=t[idx])]
    for view in VIEWS:
        trans, quats = _poses(sim, qpos[idx], exaggeration, bodies[view], view == "shaft_frame", keep_platform)
        for b in bodies[view]:
            rec.send_columns(
                f"{view}/{model.body(b).name}",
                indexes=times,
                columns=rr.Transform3D.columns(translation=trans[b], quaternion=quats[b]),
            )

    # signals
    idx = _decimate(len(t), t, series_rate_hz)
    times = [rr.TimeColumn("time", duration=t[idx])]
    ind, tru = data["indicated_rate_rad_s"][idx], data["true_rate_rad_s"][idx]
    series: dict[str, tuple[np.ndarray, str, list[int]]] = {
        "signals/tilt/x_mrad": (1e3 * data["tilt_rad"][idx, 0], "x", X_COLOUR),
        "signals/tilt/y_mrad": (1e3 * data["tilt_rad"][idx, 1], "y", Y_COLOUR),
        "signals/torque/Mx_uNm": (1e6 * data["torque_n_m"][idx, 0], "Mx", X_COLOUR),
        "signals/torque/My_uNm": (1e6 * data["torque_n_m"][idx, 1], "My", Y_COLOUR),
        "signals/spin/deviation_mrad_s": (1e3 * (spin[idx] - spin_command_rad_s(sim, data)), "spin - cmd", X_COLOUR),
    }
    for k, (ax, c, ct) in enumerate((("x", X_COLOUR, TRUE_X), ("y", Y_COLOUR, TRUE_Y))):
        series[f"signals/rate/{ax}_indicated_mrad_s"] = (1e3 * ind[:, k], f"{ax} ind.", c)
        series[f"signals/rate/{ax}_true_mrad_s"] = (1e3 * tru[:, k], f"{ax} true", ct)
        series[f"signals/drift/{ax}_deg_hr"] = (DEG_HR_PER_RAD_S * (ind[:, k] - tru[:, k]), ax, c)
    alpha = 1e3 * qpos[idx][:, h.inner_qpos]
    beta = 1e3 * qpos[idx][:, h.outer_qpos]
    mag = np.hypot(alpha, beta)
    series["signals/gimbal/summary/gimbal0_deflection_mrad"] = (mag[:, 0], "g0", [40, 90, 200])
    if gimbals > 1:
        series["signals/gimbal/summary/max_deflection_mrad"] = (mag.max(axis=1), "max", [120, 120, 120])
    for i in range(gimbals):
        series[f"signals/gimbal/each/gimbal{i}_inner_mrad"] = (alpha[:, i], f"g{i} in", X_COLOUR)
        series[f"signals/gimbal/each/gimbal{i}_outer_mrad"] = (beta[:, i], f"g{i} out", Y_COLOUR)
        series[f"signals/gimbal/each/gimbal{i}_deflection_mrad"] = (mag[:, i], f"g{i}", [40, 90, 200])
    for entity, (values, label, colour) in series.items():
        rec.log(entity, rr.SeriesLines(names=label, colors=[colour], widths=1.0), static=True)
        rec.send_columns(entity, indexes=times, columns=rr.Scalars.columns(scalars=np.asarray(values, float)))
    rec.flush()
    rec.disconnect()


def recordings(path: str | Path) -> list[tuple[str, str]]:
    """(recording id, recording name) of every recording in an .rrd file."""
    from rerun.chunk import RrdReader

    reader = RrdReader(str(path))
    out = []
    for entry in reader.recordings():
        name = ""
        for chunk in reader.stream(store=entry):
            if str(chunk.entity_path) == "/__properties":
                rb = chunk.to_record_batch()
                for col in rb.schema.names:
                    if col.endswith(":name"):
                        name = str(rb.column(col).to_pylist()[0][0])
        out.append((str(entry.recording_id), name))
    return out


def _chunks(path: str | Path, recording: str | None) -> Any:
    """The chunks of one recording of an .rrd: the first whose name contains `recording` (None:
    the file's first recording)."""
    from rerun.chunk import RrdReader

    reader = RrdReader(str(path))
    if recording is None:
        return reader.store().stream()
    names = dict(recordings(path))
    for entry in reader.recordings():
        if recording in names.get(str(entry.recording_id), ""):
            return reader.store(store=entry).stream()
    raise ReplayError(f"{path}: no recording named like {recording!r} (there are: {sorted(names.values())})")


def contents(path: str | Path, recording: str | None = None) -> tuple[set[str], set[str]]:
    """(entity paths, timeline names) stored in one recording of an .rrd file (_chunks)."""
    entities, timelines = set(), set()
    for chunk in _chunks(path, recording):
        entities.add(str(chunk.entity_path))
        timelines.update(chunk.timeline_names)
    return entities, timelines


def scalars(
    path: str | Path, prefix: str = "/signals/", recording: str | None = None
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Scalar series stored in one recording of an .rrd (_chunks): entity -> (time s, values),
    sorted by time."""
    parts: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    for chunk in _chunks(path, recording):
        entity = str(chunk.entity_path)
        if not entity.startswith(prefix) or "time" not in chunk.timeline_names:
            continue
        rb = chunk.to_record_batch()
        if "Scalars:scalars" not in rb.schema.names:
            continue
        t = rb.column("time").cast("int64").to_numpy() * 1e-9
        v = np.array([x[0] for x in rb.column("Scalars:scalars").to_pylist()], dtype=float)
        parts.setdefault(entity, []).append((t, v))
    out = {}
    for entity, chunks in parts.items():
        t = np.concatenate([c[0] for c in chunks])
        v = np.concatenate([c[1] for c in chunks])
        order = np.argsort(t, kind="stable")
        out[entity] = (t[order], v[order])
    return out
