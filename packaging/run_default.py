"""Main job: the default FMU through fmpy at nominal speed with a 1 - cos gust on the lift.

Writes out/fmu_default.csv and out/fmu_default.png (root loads and tip deflections).
"""
import os
import sys

import numpy as np
import fmpy

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
fmu = os.path.join(root, "target", "fmu", "ffr_blade.fmu")
out_dir = os.path.join(root, "out")
os.makedirs(out_dir, exist_ok=True)

md = fmpy.read_model_description(fmu)
n = sum(1 for v in md.modelVariables if v.name.startswith("aero[") and v.name.endswith("].force[3]"))
s = {v.name: v for v in md.modelVariables}
# rotor mode (hub.frame = 2): the FMU derives the root motion from the shaft speed and the
# blade file's hub radius, precone and pitch (src/model/kinematics.rs)
t = np.linspace(0.0, 1.0, 1001)
names = ["rotor.speed"]
cols = [np.full_like(t, 44.4)]
gust = np.where((t > 0.2) & (t < 0.3), 0.25 * (1 - np.cos(2 * np.pi * (t - 0.2) / 0.1)), 0.0)
for i in range(1, n + 1):
    r = (i - 0.5) / n  # strip centres
    lift = 2500.0 * r * r * (1 + gust)
    names += ["aero[%d].force[%d]" % (i, k) for k in (1, 2, 3)] + ["aero[%d].moment[%d]" % (i, k) for k in (1, 2, 3)]
    cols += [0 * lift, -0.05 * lift, lift, 0 * lift, 0 * lift, 0 * lift]
signals = np.array(list(zip(t, *cols)), dtype=[("time", np.double)] + [(nm, np.double) for nm in names])
outputs = ["root.force[1]", "root.force[3]", "root.moment[1]", "root.moment[2]", "root.moment[3]", "tip.disp[2]", "tip.disp[3]", "tip.rot[1]"]
res = fmpy.simulate_fmu(fmu, start_time=0.0, stop_time=1.0, output_interval=0.001, input=signals, output=outputs, start_values={"hub.frame": 2})
csv = os.path.join(out_dir, "fmu_default.csv")
fmpy.util.write_csv(csv, res)
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    ax[0].plot(res["time"], 1e3 * res["tip.disp[3]"], label="tip flap (mm)")
    ax[0].plot(res["time"], 1e3 * res["tip.disp[2]"], label="tip lag (mm)")
    ax[0].plot(res["time"], 1e3 * res["tip.rot[1]"], label="tip twist (mrad)")
    ax[1].plot(res["time"], 1e-4 * res["root.force[1]"], label="radial force / 10 (kN)")
    ax[1].plot(res["time"], 1e-3 * res["root.force[3]"], label="flap shear (kN)")
    ax[1].plot(res["time"], 1e-3 * res["root.moment[2]"], label="flap moment (kN m)")
    ax[1].plot(res["time"], 1e-3 * res["root.moment[3]"], label="lag moment (kN m)")
    ax[1].plot(res["time"], 1e-3 * res["root.moment[1]"], label="torque (kN m)")
    ax[1].set_xlabel("time (s)")
    for a in ax:
        a.grid(True)
        a.legend(loc="upper right", fontsize=8)
    fig.suptitle("ffr_blade.fmu (default blade) under fmpy: 1 - cos gust at nominal speed")
    fig.savefig(os.path.join(out_dir, "fmu_default.png"), dpi=110)
except ImportError:
    print("matplotlib not installed: no plot", file=sys.stderr)
print("wrote %s (%d rows); root force x at t = 1 s: %.1f N" % (csv, len(res), res["root.force[1]"][-1]))
