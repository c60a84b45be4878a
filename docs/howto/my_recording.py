"""
An environment from my recording
================================

A 6-channel recording at the IMU (``time_s, W_x, W_y, W_z, f_x, f_y, f_z``, rad/s and m/s^2)
becomes an environment: Welch's cross-spectral density with its degrees of freedom, the lines kept
as lines; ``tdfg env estimate recording.csv -o my_env.csv`` does the same. Here the recording is
synthesised from the ``broadband`` preset (a 5-200 Hz band and a 60 Hz line), so the estimate
can be set beside the truth.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import tdfg
from tdfg import estimate, recording

truth = tdfg.load_environment("broadband")
real = truth.realise(20.0, 500.0, seed=3)  # 20 s at 500 Hz, one period of a periodic realisation
path = recording.write_recording(Path(tempfile.mkdtemp()) / "recording.csv", recording.recording_from_realisation(real))
rec = recording.read_recording(path)  # what `tdfg env estimate` reads
est = estimate.estimate(rec, segment=1024)  # 2 s segments: df 0.49 Hz
print(f"{est.dof:.0f} degrees of freedom, df = {est.df_hz:.3f} Hz")

# %%
# The estimate's f_z auto-spectrum beside the truth's (the band, and the line at 60 Hz):
fig, ax = plt.subplots(figsize=(6.5, 3.2))
f = est.frequency_hz
want = truth.csd_hz(f)[:, 5, 5].real
ax.semilogy(f, est.csd_hz[:, 5, 5].real, lw=0.8, label="estimate")
ax.semilogy(f, want, lw=1.2, label="truth")
ax.set_xlim(0, 200)
ax.set_ylim(want.max() * 1e-7, want.max() * 10)
ax.set_xlabel("frequency, Hz")
ax.set_ylabel("f_z, (m/s^2)^2 / Hz")
ax.legend()
fig.tight_layout()

# %%
# The estimate as an environment, and the error table from it beside the truth's:
env = est.environment("from my recording")
system = tdfg.load_system("sdg1")
got, want = (tdfg.predict_environment(system, e).in_units()["sensor_deg_hr"] for e in (env, truth))
for k in ("cross_coupling", "torquer_asymmetry"):
    print(f"{k:18s} estimate {np.round(got[k], 5)}  truth {np.round(want[k], 5)} deg/hr")
