"""The isolator mount: an IMU block on resilient isolators between the vehicle structure and the
gyros' case, as a 6 x 6 transmissibility T(w) (docs/mount.md, Mo-1 ... Mo-5).

The block is rigid (mass m, inertia J about its centre of mass c); each isolator i, at p_i in
mount axes (the vehicle axes, origin O the structure point the environment describes), is three
linear springs and dampers along the axes (k_i, c_i diagonal). Small motions, coordinates
q = (theta, x): the block's rotation and its centre of mass's displacement; the structure's
q_b = (theta_b, x_b) at O. With A_i = [-[r_i]x, 1] (r_i = p_i - c) and B_i = [-[p_i]x, 1] the
attachment displacements (Mo-1):

    M q'' + C q' + K q = K_b q_b + C_b q_b',   M = diag(J, m 1),
    K = sum A_i^T k_i A_i,  K_b = sum A_i^T k_i B_i  (C, C_b alike),

so q = H(w) q_b, H = (K - w^2 M + i w C)^-1 (K_b + i w C_b) (Mo-2). In the environment's channels
(angular rate W, specific force f; a vibration's specific force about its mean is its
acceleration) T = D H D^-1 with D = diag(i w, -w^2), carried to the case point s by the rigid
lever s - c (E-4): S_case = T S_structure T^H (Mo-3). The modes are the generalised eigenvalues
of (K, M) (Mo-4): with c at the mounts' elastic centre the translations decouple from the
rotations; off it, a linear structure input rocks the block.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg

from tdfg import environment as env_mod
from tdfg import tomlfile
from tdfg.environment import Environment
from tdfg.errors import TdfgValueError

MAX_ISOLATORS = 64


class MountError(TdfgValueError):
    """An invalid isolator mount description: the message names the key and the reason."""


def cross_matrix(r) -> np.ndarray:
    """[r]x (3, 3) with [r]x v = r x v."""
    r = np.asarray(r, float)
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


@dataclass(frozen=True)
class Isolator:
    """One isolator: its position (m, mount axes) and its stiffness (N/m) and damping (N s/m) along x, y, z."""

    position_m: tuple[float, float, float]
    stiffness_n_m: tuple[float, float, float]
    damping_n_s_m: tuple[float, float, float]


@dataclass(frozen=True)
class Mount:
    """An IMU block on isolators (module docstring, Mo-1).

    Parameters
    ----------
    isolators : tuple of Isolator
        at least one; together they must hold the block in all six degrees of freedom.
    mass_kg : float
        the block's mass (gyros, case and electronics).
    inertia_kg_m2 : (3, 3) tuple
        its inertia about its centre of mass, mount axes.
    centre_of_mass_m : (3,) tuple
        its centre of mass, m, from the structure point O.
    case_point_m : (3,) tuple or None, optional
        where the case motion is wanted (the gyros), m from O, fixed to the block (default the
        centre of mass).
    name : str, optional
        its name.
    """

    isolators: tuple[Isolator, ...]
    mass_kg: float
    inertia_kg_m2: tuple[tuple[float, float, float], ...]
    centre_of_mass_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    case_point_m: tuple[float, float, float] | None = None
    name: str = "mount"

    def __post_init__(self) -> None:
        if not self.isolators or len(self.isolators) > MAX_ISOLATORS:
            raise MountError(f"isolator: expected 1 to {MAX_ISOLATORS} isolators, got {len(self.isolators)}")
        if not (math.isfinite(self.mass_kg) and self.mass_kg > 0):
            raise MountError(f"mass_kg: must be positive and finite, got {self.mass_kg!r}")
        j = np.asarray(self.inertia_kg_m2, float)
        if j.shape != (3, 3) or not np.all(np.isfinite(j)) or not np.allclose(j, j.T, rtol=1e-12, atol=0):
            raise MountError("inertia_kg_m2: expected a symmetric 3 x 3 matrix of finite numbers")
        lam = np.linalg.eigvalsh(j)
        if lam[0] <= 0 or lam[0] + lam[1] < lam[2] * (1 - 1e-9):
            raise MountError(f"inertia_kg_m2: principal moments {lam.tolist()} are not a rigid body's (A + B >= C > 0)")
        for i, iso in enumerate(self.isolators):
            if min(iso.stiffness_n_m) < 0 or min(iso.damping_n_s_m) < 0:
                raise MountError(f"isolator[{i}]: stiffness and damping cannot be negative")
        k = self.stiffness_matrices()[0]
        lam_k = np.linalg.eigvalsh(k)
        if lam_k[0] <= 1e-9 * lam_k[-1]:
            raise MountError(
                "isolator: the isolators do not hold the block in all six degrees of freedom "
                f"(stiffness matrix eigenvalues {lam_k[0]:.3g} ... {lam_k[-1]:.3g}): add or spread them"
            )

    # ------------------------------------------------------------------ matrices (Mo-1)
    @property
    def case_m(self) -> np.ndarray:
        """(3,) the case point, m from O."""
        return np.asarray(self.centre_of_mass_m if self.case_point_m is None else self.case_point_m, float)

    def mass_matrix(self) -> np.ndarray:
        """M (6, 6): diag(J, m 1), coordinates (theta, x of the centre of mass)."""
        m = np.zeros((6, 6))
        m[:3, :3] = np.asarray(self.inertia_kg_m2, float)
        m[3:, 3:] = self.mass_kg * np.eye(3)
        return m

    def stiffness_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """K, C (block on fixed structure) and K_b, C_b (structure input), each (6, 6) (Mo-1)."""
        c = np.asarray(self.centre_of_mass_m, float)
        out = [np.zeros((6, 6)) for _ in range(4)]
        for iso in self.isolators:
            p = np.asarray(iso.position_m, float)
            a = np.hstack([-cross_matrix(p - c), np.eye(3)])
            b = np.hstack([-cross_matrix(p), np.eye(3)])
            for n, d in enumerate((iso.stiffness_n_m, iso.damping_n_s_m)):
                dm = np.diag(np.asarray(d, float))
                out[n] += a.T @ dm @ a
                out[2 + n] += a.T @ dm @ b
        return out[0], out[1], out[2], out[3]

    def modes(self) -> tuple[np.ndarray, np.ndarray]:
        """The undamped modes (Mo-4): frequencies (6,) Hz, increasing, and shapes (6, 6), columns
        (theta, x), M-normalised."""
        k = self.stiffness_matrices()[0]
        lam, vec = scipy.linalg.eigh(k, self.mass_matrix())
        return np.sqrt(np.maximum(lam, 0.0)) / (2 * math.pi), vec

    def displacement_transfer(self, w_rad_s, load=None) -> np.ndarray:
        """H(w) (k, 6, 6): the block's (theta, x_cm) per structure (theta_b, x_b at O) (Mo-2); with
        `load` (k, 3, 3), a torque on the block per unit block rate (mount axes) from bodies inside
        it that do not turn with it rigidly (Mo-8: J theta'' = ... + load i w theta)."""
        w = np.atleast_1d(np.asarray(w_rad_s, float))
        k, c, kb, cb = self.stiffness_matrices()
        m = self.mass_matrix()
        lhs = k[None] - (w**2)[:, None, None] * m[None] + 1j * w[:, None, None] * c[None]
        if load is not None:
            lhs = lhs.astype(complex)
            lhs[:, :3, :3] -= 1j * w[:, None, None] * np.asarray(load, complex)
        rhs = kb[None] + 1j * w[:, None, None] * cb[None]
        return np.linalg.solve(lhs, rhs)

    def transmissibility(self, f_hz, load=None) -> np.ndarray:
        """T(f) (k, 6, 6) from the structure's (W, f) at O to the case's (W, f) at the case point (Mo-3).

        Parameters
        ----------
        f_hz : (k,) array_like of float
            frequencies, Hz, positive.
        load : (k, 3, 3) array_like of complex or None, optional
            the torque on the block per unit block rate (N m per rad/s, mount axes) of bodies that
            do not turn with it rigidly: the gyros' reaction (tdfg.mountreaction, Mo-8).

        Returns
        -------
        (k, 6, 6) ndarray of complex
            channels CHANNELS on both sides.

        Raises
        ------
        MountError
            for frequencies that are not positive and finite.
        """
        f = np.atleast_1d(np.asarray(f_hz, float))
        if not np.all(np.isfinite(f) & (f > 0)):
            raise MountError("f_hz: the transmissibility needs positive finite frequencies")
        w = 2 * math.pi * f
        h = self.displacement_transfer(w, load)
        t = np.empty_like(h)
        iw = (1j * w)[:, None, None]
        t[:, :3, :3] = h[:, :3, :3]
        t[:, :3, 3:] = h[:, :3, 3:] / iw  # (i w) H (-1 / w^2) = H / (i w) (Mo-3)
        t[:, 3:, :3] = iw * h[:, 3:, :3]
        t[:, 3:, 3:] = h[:, 3:, 3:]
        lever = self.case_m - np.asarray(self.centre_of_mass_m, float)
        if np.any(lever):
            out = np.tile(np.eye(6, dtype=complex), (len(f), 1, 1))
            out[:, 3:, :3] = -iw * cross_matrix(lever)
            t = out @ t
        return t

    def resonance_grid_hz(self, points_per_width: int = 10, widths: float = 10.0) -> np.ndarray:
        """Frequencies (Hz) that resolve every mode's resonance: points_per_width per half-power
        width 2 zeta f_n (zeta from the modal damping) over +- `widths` widths."""
        fn, vec = self.modes()
        c = self.stiffness_matrices()[1]
        pts = []
        for j, f in enumerate(fn):
            wn = 2 * math.pi * f
            zeta = max(float(vec[:, j] @ c @ vec[:, j]) / (2 * wn), 1e-4) if wn > 0 else 0.0
            half = 2 * zeta * f
            g = f + half * np.linspace(-widths, widths, int(2 * widths * points_per_width) + 1)
            pts.append(g[g > 0])
        return np.unique(np.concatenate(pts))


# --------------------------------------------------------------------------- the mounted environment


@dataclass(frozen=True)
class MountedEnvironment(Environment):
    """The environment at the case of a mounted IMU: the structure's environment (at the mount's
    point O) through the mount's transmissibility, S_case = T S T^H (Mo-3). Its lines are the
    structure's peaks through T; a realisation is the structure's with every line's phasor
    multiplied by T (the steady state of the block, exact for a linear mount: Mo-5).

    Parameters
    ----------
    name : str
        its name.
    structure : Environment or None
        the structure's environment (at O: its lever arm is the mount's position).
    mount : Mount or None
        the mount.
    load : callable or None, optional
        f_hz (k,) -> (k, 3, 3): the reaction on the block of the gyros it carries (Mo-8,
        tdfg.mountreaction.system_load); None: a rigid block.
    """

    structure: Environment | None = field(default=None, compare=False)
    mount: Mount | None = field(default=None, compare=False)
    load: Any = field(default=None, compare=False)

    def _parts(self) -> tuple[Environment, Mount]:
        if self.structure is None or self.mount is None:
            raise MountError("MountedEnvironment: needs a structure environment and a mount (use mounted())")
        return self.structure, self.mount

    def _t(self, f: np.ndarray) -> np.ndarray:
        env, mount = self._parts()
        f = np.maximum(f, 1e-9)
        return mount.transmissibility(f, None if self.load is None else self.load(f))

    def csd_hz(self, f_hz: np.ndarray) -> np.ndarray:
        env, _ = self._parts()
        f = np.atleast_1d(np.asarray(f_hz, float))
        t = self._t(f)
        return _flush(t @ env.csd_hz(f) @ np.conj(np.swapaxes(t, 1, 2)))

    def line_csd_hz(self, f_hz: np.ndarray) -> list[np.ndarray]:
        env, _ = self._parts()
        f = np.atleast_1d(np.asarray(f_hz, float))
        t = self._t(f)
        th = np.conj(np.swapaxes(t, 1, 2))
        return [_flush(t @ s @ th) for s in env.line_csd_hz(f)]

    def grid_hz(self) -> np.ndarray:
        env, mount = self._parts()
        g = np.unique(np.concatenate([env.grid_hz(), mount.resonance_grid_hz()]))
        g = g[g >= env_mod.MIN_FREQUENCY_HZ]
        # the modes' grids overlap (equal frequencies): points closer than 1e-9 of themselves merge,
        # the structure's own edge pairs (1e-9 apart) kept
        keep = np.concatenate([[True], np.diff(g) > 1e-10 * g[1:]])
        return g[keep]

    def band_csd_hz(self, lo_hz: float = 0.0, hi_hz: float = math.inf) -> np.ndarray:
        """integral_lo^hi S_case df: each peak as T(f0) (its exact band mass) T(f0)^H (a line narrower
        than the mount's resonances), the rest by the trapezoid rule on grid_hz (Mo-3)."""
        env, mount = self._parts()
        out = np.zeros((6, 6), complex)
        for p in env.parts:
            shape = p.shape
            if not isinstance(shape, env_mod.Peak):
                continue
            mass = float(shape.cumulative(np.array([hi_hz]))[0] - shape.cumulative(np.array([lo_hz]))[0])
            if mass > 0:  # the structure's own lever arm (E-4), then the mount
                f0 = shape.frequency_hz
                t = self._t(np.array([f0]))[0] @ (np.eye(6) + 2j * math.pi * f0 * env._lever)
                out += mass * t @ p.matrix @ np.conj(t.T)
        g = self.grid_hz()
        g = np.unique(np.concatenate([[lo_hz, min(hi_hz, g[-1])], g[(g > lo_hz) & (g < hi_hz)]]))
        g = g[(g > 0) & (g >= lo_hz) & (g <= hi_hz)]
        if len(g) >= 2:
            rest = self.csd_hz(g) - sum(self.line_csd_hz(g), start=np.zeros((len(g), 6, 6), complex))
            out += np.einsum("k,kij->ij", env_mod.trapezoid_weights(g), rest)
        return out

    def angular_accel_covariance(self, lo_hz: float = 0.0, hi_hz: float = math.inf) -> np.ndarray:
        g = self.grid_hz() if self.structure is not None else np.array([1.0, 2.0])
        g = g[(g >= lo_hz) & (g <= hi_hz)]
        if self.structure is None or len(g) < 2:
            return np.zeros((3, 3))
        s = np.real(self.csd_hz(g)[:, :3, :3]) * ((2 * math.pi * g) ** 2)[:, None, None]
        return np.einsum("k,kij->ij", env_mod.trapezoid_weights(g), s)

    def realise(
        self,
        duration_s: float,
        sample_rate_hz: float,
        seed: int,
        *,
        max_frequency_hz: float | None = None,
        gaussian: bool = False,
    ) -> env_mod.Realisation:
        """The structure's realisation (same seed, same phases) with each line's phasor through T (Mo-5),
        at the case point (its lever arm zero: the mount's lever is inside T); arguments and refusals as
        Environment.realise."""
        env, mount = self._parts()
        real = env.realise(duration_s, sample_rate_hz, seed, max_frequency_hz=max_frequency_hz, gaussian=gaussian)
        return mounted_realisation(real, mount, self.name, self.load)


#: An auto-spectrum below this (SI^2 per Hz) is zero: a peak's far tail, where T S T^H underflows
#: unevenly, would otherwise leave a cross-spectrum beside a silent channel.
SILENT_PSD = 1e-200


def _flush(s: np.ndarray) -> np.ndarray:
    """s (k, 6, 6) with the rows and columns of channels whose auto-spectrum is below SILENT_PSD
    zeroed (a principal submatrix of a PSD matrix stays PSD; a line part's auto-spectrum never
    exceeds the whole's, so the lines stay a part of the values)."""
    silent = np.real(np.einsum("kii->ki", s)) < SILENT_PSD
    if np.any(silent):
        s = s.copy()
        s[silent[:, :, None] & np.ones((1, 1, 6), bool)] = 0.0
        s[silent[:, None, :] & np.ones((1, 6, 1), bool)] = 0.0
    return s


def mounted_realisation(real: env_mod.Realisation, mount: Mount, name: str = "", load=None) -> env_mod.Realisation:
    """A structure realisation's steady state at the mounted case: each line's phasor Z_k through
    T(f_k) (Mo-5); the structure's quadratic lever-arm term is not carried (second order)."""
    n = len(real.time_s)
    k = np.rint(real.frequency_hz * real.period_s).astype(int)
    z = real.phasors
    if len(k):
        f = real.frequency_hz
        z = np.einsum("kij,kj->ki", mount.transmissibility(f, None if load is None else load(f)), z)
    return env_mod.Realisation.from_phasors(n, real.sample_rate_hz, k, z, (0.0, 0.0, 0.0), real.seed, name or real.name)


def mounted(env: Environment, mount: Mount, load=None) -> MountedEnvironment:
    """The environment at the case of `mount` on a structure vibrating as `env` (Mo-3).

    Parameters
    ----------
    env : Environment
        the structure's environment at the mount's point O.
    mount : Mount
        the mount.
    load : callable or None, optional
        f_hz (k,) -> (k, 3, 3): the gyros' reaction on the block (Mo-8,
        ``lambda f: tdfg.mountreaction.system_load(system, f)``); None: a rigid block.

    Returns
    -------
    MountedEnvironment
        an Environment (tdfg sepp, tdfg trade and the multibody system take it as any other).

    Raises
    ------
    MountError
        for an `env` that is not an Environment or a `mount` that is not a Mount.
    """
    if not isinstance(env, Environment) or isinstance(env, MountedEnvironment):
        raise MountError(f"env: expected a structure Environment, got {type(env).__name__}")
    if not isinstance(mount, Mount):
        raise MountError(f"mount: expected a tdfg.mount.Mount, got {type(mount).__name__}")
    desc = f"{env.description or env.name} on {mount.name}"
    return MountedEnvironment(
        name=f"{env.name} on {mount.name}",
        parts=env.parts,
        table=env.table,
        description=desc,
        source=env.source,
        rotor_frequency_hz=env.rotor_frequency_hz,
        accept_band_loss=env.accept_band_loss,
        structure=env,
        mount=mount,
        load=load,
    )


# --------------------------------------------------------------------------- description (TOML)

_TOP = {"name", "mass_kg", "inertia_kg_m2", "centre_of_mass_m", "case_point_m", "isolator"}
_ISO = {"position_m", "stiffness_n_m", "damping_n_s_m"}


def _inertia(value: Any) -> tuple[tuple[float, float, float], ...]:
    if isinstance(value, list) and len(value) == 3 and all(not isinstance(v, list) for v in value):
        d = tomlfile.triple("inertia_kg_m2", value, MountError)
        return ((d[0], 0.0, 0.0), (0.0, d[1], 0.0), (0.0, 0.0, d[2]))
    if not (isinstance(value, list) and len(value) == 3):
        raise MountError(f"inertia_kg_m2: expected [Ixx, Iyy, Izz] or a 3 x 3 matrix, got {value!r}")
    return tuple(tomlfile.triple(f"inertia_kg_m2[{i}]", row, MountError) for i, row in enumerate(value))


def mount_from_dict(data: dict[str, Any], source: str = "") -> Mount:
    """A Mount from a parsed TOML document (docs/mount.md, the mount file).

    Parameters
    ----------
    data : dict
        name, mass_kg, inertia_kg_m2 ([Ixx, Iyy, Izz] or 3 x 3), centre_of_mass_m, case_point_m
        (optional) and [[isolator]] tables (position_m, stiffness_n_m, damping_n_s_m: x, y, z).
    source : str, optional
        where it was read from.

    Returns
    -------
    Mount

    Raises
    ------
    MountError
        naming the key and the reason.
    """
    tomlfile.check_keys("", data, sorted(_TOP), MountError)
    for key in ("mass_kg", "inertia_kg_m2", "isolator"):
        if key not in data:
            raise MountError(f"{key}: required key is missing")
    items = data["isolator"]
    if not isinstance(items, list) or not items:
        raise MountError("isolator: expected an array of tables ([[isolator]]), at least one")
    isos = []
    for i, t in enumerate(items):
        key = f"isolator[{i}]"
        tomlfile.check_keys(key, t, sorted(_ISO), MountError)
        for k in sorted(_ISO):
            if k not in t:
                raise MountError(f"{key}.{k}: required key is missing")
        isos.append(
            Isolator(
                *(
                    tomlfile.triple(f"{key}.{k}", t[k], MountError)
                    for k in ("position_m", "stiffness_n_m", "damping_n_s_m")
                )
            )
        )
    cm = tomlfile.triple("centre_of_mass_m", data.get("centre_of_mass_m", [0.0, 0.0, 0.0]), MountError)
    case = data.get("case_point_m")
    name = data.get("name", Path(source).stem if source else "mount")
    if not isinstance(name, str) or not name:
        raise MountError("name: expected a non-empty string")
    return Mount(
        tuple(isos),
        tomlfile.real("mass_kg", data["mass_kg"], MountError, positive=True),
        _inertia(data["inertia_kg_m2"]),
        cm,
        None if case is None else tomlfile.triple("case_point_m", case, MountError),
        name,
    )


def load_mount(path: str | Path) -> Mount:
    """A Mount from its TOML file (mount_from_dict); MountError naming the key for a file that cannot
    be read or a description that is invalid."""
    data, source = tomlfile.read(path, (), "mount", MountError)
    return mount_from_dict(data, source)


def four_point_mount(
    *,
    mass_kg: float,
    inertia_kg_m2: tuple[float, float, float],
    half_span_m: tuple[float, float],
    frequency_hz: float,
    damping_ratio: float,
    offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
    name: str = "",
) -> Mount:
    """Four identical isotropic isolators at (+-a, +-b, 0), the block's centre of mass at `offset_m`
    from their centroid (their elastic centre: Mo-4), each isolator's stiffness chosen so that the
    translation frequency sqrt(4 k / m) / 2 pi is frequency_hz and its damping c = 2 zeta sqrt(k m / 4).

    Parameters
    ----------
    mass_kg : float
        the block's mass.
    inertia_kg_m2 : (3,) tuple of float
        its principal inertias about its centre of mass (mount axes).
    half_span_m : (2,) tuple of float
        a, b: the isolators' half spacing along x and y, m.
    frequency_hz : float
        the uncoupled translation frequency, Hz.
    damping_ratio : float
        zeta of that translation mode.
    offset_m : (3,) tuple of float, optional
        the centre of mass from the isolators' centroid, m.
    name : str, optional
        its name (default one stating the frequency and offset).

    Returns
    -------
    Mount

    Raises
    ------
    MountError
        for a mass, span, frequency or damping that is not positive.
    """
    for key, v in (("mass_kg", mass_kg), ("frequency_hz", frequency_hz), ("damping_ratio", damping_ratio)):
        if not (math.isfinite(v) and v > 0):
            raise MountError(f"{key}: must be positive and finite, got {v!r}")
    a, b = half_span_m
    if not (a > 0 and b > 0):
        raise MountError(f"half_span_m: both half spans must be positive, got {half_span_m!r}")
    k = mass_kg * (2 * math.pi * frequency_hz) ** 2 / 4
    c = 2 * damping_ratio * math.sqrt(k * mass_kg / 4)
    isos = tuple(Isolator((sx * a, sy * b, 0.0), (k, k, k), (c, c, c)) for sx in (1, -1) for sy in (1, -1))
    j = inertia_kg_m2
    label = name or f"{frequency_hz:g} Hz mount, CM offset ({offset_m[0]:g}, {offset_m[1]:g}, {offset_m[2]:g}) m"
    cm = (float(offset_m[0]), float(offset_m[1]), float(offset_m[2]))
    return Mount(isos, mass_kg, ((j[0], 0.0, 0.0), (0.0, j[1], 0.0), (0.0, 0.0, j[2])), cm, None, label)
