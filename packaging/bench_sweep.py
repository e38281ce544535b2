"""Sweep throughput: the same 200 load cases (0.1 s each of the default blade in rotor mode,
2 ms communication step) as ffr_blade.sweep on a LocalCluster of 1 and of 2 workers, in
series in this process, and as plain fmpy runs of the packaged FMU in a Python loop.
Prints cases per second and the ratios. Run: .venv/bin/python packaging/bench_sweep.py
(after packaging/test.sh, or packaging/build-fmu.sh and packaging/wheel.sh + pip install)."""
import os
import time

import numpy as np
import pandas as pd

import ffr_blade
from ffr_blade.sweeps import OUTPUTS

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
N = 200
CASES = pd.DataFrame([{"rpm": 300.0 + 2.0 * (i % 60), "collective": 0.002 * (i % 7), "lift": 1500.0 + 10.0 * i, "duration": 0.1, "dt": 2e-3, "gust_start": 0.02, "gust_length": 0.04} for i in range(N)])


def fmpy_loop():
    import fmpy
    fmu = os.path.join(ROOT, "target", "fmu", "ffr_blade.fmu")
    md = fmpy.read_model_description(fmu)
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    t = np.arange(51) * 2e-3
    for _, c in CASES.iterrows():
        u = np.zeros(len(t), dtype=[("time", float)] + [(n, float) for n in names])
        u["time"], u["rotor.speed"], u["rotor.pitch"] = t, c["rpm"] * np.pi / 30, c["collective"]
        g = np.where((t >= 0.02) & (t < 0.06), 0.5 * (1 - np.cos(2 * np.pi * (t - 0.02) / 0.04)), 0.0)
        for i in range(1, 11):
            r = (i - 0.5) / 10
            u["aero[%d].force[3]" % i] = c["lift"] * (1 + 0.5 * g) * r * r
            u["aero[%d].force[2]" % i] = -0.05 * c["lift"] * (1 + 0.5 * g) * r * r
        res = fmpy.simulate_fmu(fmu, stop_time=t[-1], output_interval=2e-3, input=u, start_values={"hub.frame": 2}, output=OUTPUTS, model_description=md)
        [(res[n].max(), res[n].min(), res[n].mean()) for n in OUTPUTS]


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


if __name__ == "__main__":
    from distributed import Client, LocalCluster
    rows = []
    serial = timed(lambda: ffr_blade.sweep(CASES, client="serial", progress=False))
    rows.append(("ffr_blade.sweep, serial (this process)", serial))
    for w in (1, 2):
        with LocalCluster(n_workers=w, threads_per_worker=1, processes=True, dashboard_address=None) as cl, Client(cl) as c:
            c.wait_for_workers(w)
            rows.append(("ffr_blade.sweep, LocalCluster %d worker%s (cluster already up)" % (w, "s" if w > 1 else ""), timed(lambda: ffr_blade.sweep(CASES, client=c, progress=False))))
    rows.append(("fmpy.simulate_fmu loop (statistics only, no modes)", timed(fmpy_loop)))
    print("%d load cases, 0.1 s simulated each; 2 cores" % N)
    print("| how | wall (s) | cases/s | vs serial sweep |")
    print("|---|---|---|---|")
    for name, wall in rows:
        print("| %s | %.2f | %.1f | %.2f |" % (name, wall, N / wall, serial / wall))
