"""
Getting started: a gyro, an environment, the error table
========================================================

The whole chain in a few lines: the built-in Teledyne SDG-1, its closed forms, a short
closed-loop run of the multibody gyro, and the error table of the report's two-gyro strapdown
system in the CH-46C helicopter environment. SI units and radians inside; deg/hr at the edges.
"""

# %%
# The gyro and its closed forms
# -----------------------------
# ``load_gyro`` reads a preset or a TOML file (:doc:`/gyro_file`); ``tdfg.theory`` gives the
# closed forms the simulation is checked against.
import math

import matplotlib.pyplot as plt
import numpy as np

import tdfg

gyro = tdfg.load_gyro("sdg1")
print(f"{gyro.name}: {gyro.gimbal.count} gimbals, spin {gyro.motor.spin_rate_rad_s:g} rad/s")
print(f"tuned speed (exact linear): {tdfg.theory.tuned_speed_exact_rad_s(gyro):.4f} rad/s")
print(f"nutation: {tdfg.theory.nutation_rate_rad_s(gyro) / (2 * math.pi):.1f} Hz")

# %%
# A closed-loop run
# -----------------
# The rebalance loop holds the rotor at null on a case turning at 0.1 rad/s about x; the
# indicated rate is the torque it takes. A twentieth of a second of simulated time (after the
# loop's settling) reads the scale factor to 1e-4.
loop = tdfg.load_loop("25hz", gyro)
run = tdfg.ClosedLoop(gyro, loop).run(tdfg.ConstantRate((0.1, 0.0, 0.0)), duration_s=0.05)
print(f"scale-factor error x: {run.stats.scale_factor_error[0]:.2e}")

# %%
# The error table of a strapdown system
# -------------------------------------
# An environment is a 6 x 6 cross-spectral density of angular rates and specific forces
# (:doc:`/environment_file`); the system is two gyros, a computer and perfect accelerometers.
# ``predict_environment`` gives the numbers ``tdfg sepp`` prints.
env = tdfg.load_environment("ch46c")
system = tdfg.load_system("sdg1")
prediction = tdfg.predict_environment(system, env)
print(prediction.table(vehicle=env.description, gyro=gyro.name))

# %%
# The sensor-level drift per mechanism and vehicle axis, as a figure:
rows = prediction.in_units()["sensor_deg_hr"]
names = [k for k, v in rows.items() if np.any(np.abs(v) >= 5e-4)]
values = np.array([rows[k] for k in names])
fig, ax = plt.subplots(figsize=(7, 3.2))
for i, axis in enumerate("xyz"):
    ax.bar(np.arange(len(names)) + (i - 1) * 0.27, values[:, i], width=0.27, label=axis)
ax.set_xticks(np.arange(len(names)), [n.replace("_", " ") for n in names], rotation=20, ha="right")
ax.set_ylabel("drift, deg/hr")
ax.set_title("CH-46C, SDG-1 system, 25 Hz loops: sensor-level drift")
ax.axhline(0.0, color="k", lw=0.5)
ax.legend(title="vehicle axis")
fig.tight_layout()
