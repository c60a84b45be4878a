"""
My own gyro: its closed forms and its tuned speed, measured
===========================================================

A gyro of your own is a TOML file (:doc:`/gyro_file`), or a preset changed in Python. Here the
SDG-1 with two gimbals and stiffer flexures: its closed forms, then the tuning experiment of
``tdfg tune`` — the case held still, the rotor released with a small tilt at five spin speeds —
and its precession rate against speed crossing zero at the tuned speed. For the whole spec sheet
run ``tdfg lab all --gyro my_gyro.toml``.
"""

import matplotlib.pyplot as plt

import tdfg

base = tdfg.load_gyro("sdg1")
gyro = base.with_gimbal_count(2).replace(
    name="my_gyro", flexure={"inner_stiffness_n_m_per_rad": 1.1e-2, "outer_stiffness_n_m_per_rad": 1.1e-2}
)
tuned = tdfg.theory.tuned_speed_exact_rad_s(gyro)
print(f"tuned speed (exact linear): {tuned:.3f} rad/s; the motor runs at {gyro.motor.spin_rate_rad_s:g}")
gyro = gyro.replace(motor={"spin_rate_rad_s": round(tuned, 1)})  # run it near tune

# %%
# The tuning experiment, the shortest runs it takes (``tdfg tune`` runs 0.2 s per speed):
res = tdfg.tune_sweep(gyro, duration_s=0.02)
print(f"simulated {res.tuned_speed_simulated_rad_s:.3f} rad/s, analytic {res.tuned_speed_analytic_rad_s:.3f} rad/s")
fig, ax = plt.subplots(figsize=(6, 3))
ax.plot(res.spin_rates_rad_s, res.precession_simulated_rad_s, "o", label="simulated")
ax.plot(res.spin_rates_rad_s, res.precession_analytic_rad_s, "-", label="closed form")
ax.axvline(res.tuned_speed_analytic_rad_s, color="k", lw=0.5)
ax.set_xlabel("spin rate, rad/s")
ax.set_ylabel("precession, rad/s")
ax.legend()
fig.tight_layout()
