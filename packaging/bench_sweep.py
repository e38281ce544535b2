"""Sweep throughput against the worker count (issue 22): ffr_blade.sweep on a LocalCluster of 1
and of 2 workers against the same cases run in series in this process, for short cases (200
cases of 0.1 s of the default blade in rotor mode, 2 ms communication step), batched (the
default: 16 tasks per worker) and one task per case, and for long ones (40 cases of 2 s).
Dask's cost per case is the 1-worker sweep's excess over the serial one. Prints the wall time
(min / median / max of REPS runs), cases per second and the ratios; also plain fmpy runs of the
packaged FMU in a Python loop for the short cases. Run: .venv/bin/python
packaging/bench_sweep.py (after packaging/test.sh, or packaging/build-fmu.sh and
packaging/wheel.sh + pip install)."""
import os
import statistics
import time

import numpy as np
import pandas as pd

import ffr_blade
from ffr_blade.sweeps import OUTPUTS

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPS = int(os.environ.get("BENCH_REPS", "3"))


def table(n, duration, dt):
    return pd.DataFrame([{"rpm": 300.0 + 2.0 * (i % 60), "collective": 0.002 * (i % 7), "lift": 1500.0 + 10.0 * i, "duration": duration, "dt": dt,
                          "gust_start": 0.2 * duration, "gust_length": 0.4 * duration} for i in range(n)])


SHORT, LONG = table(200, 0.1, 2e-3), table(40, 2.0, 2e-3)


def fmpy_loop(cases):
    import fmpy
    fmu = os.path.join(ROOT, "target", "fmu", "ffr_blade.fmu")
    md = fmpy.read_model_description(fmu)
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    for _, c in cases.iterrows():
        t = np.arange(int(round(c["duration"] / c["dt"])) + 1) * c["dt"]
        u = np.zeros(len(t), dtype=[("time", float)] + [(n, float) for n in names])
        u["time"], u["rotor.speed"], u["rotor.pitch"] = t, c["rpm"] * np.pi / 30, c["collective"]
        g0, gl = c["gust_start"], c["gust_length"]
        g = np.where((t >= g0) & (t < g0 + gl), 0.5 * (1 - np.cos(2 * np.pi * (t - g0) / gl)), 0.0)
        for i in range(1, 11):
            r = (i - 0.5) / 10
            u["aero[%d].force[3]" % i] = c["lift"] * (1 + 0.5 * g) * r * r
            u["aero[%d].force[2]" % i] = -0.05 * c["lift"] * (1 + 0.5 * g) * r * r
        res = fmpy.simulate_fmu(fmu, stop_time=t[-1], output_interval=c["dt"], input=u, start_values={"hub.frame": 2}, output=OUTPUTS, model_description=md)
        [(res[n].max(), res[n].min(), res[n].mean()) for n in OUTPUTS]


def walls(f):
    out = []
    for _ in range(REPS):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out), statistics.median(out), max(out)


if __name__ == "__main__":
    from distributed import Client, LocalCluster
    print("sweep throughput, %d cores, %d runs each (wall s min / median / max); clusters started before the timing" % (os.cpu_count(), REPS))
    print("| cases | how | wall (s) | cases/s (median) | vs serial (median) |")
    print("|---|---|---|---|---|")
    for label, cases in (("200 x 0.1 s", SHORT), ("40 x 2 s", LONG)):
        serial = walls(lambda: ffr_blade.sweep(cases, client="serial", progress=False))
        rows = [("serial, this process", serial)]
        for w in (1, 2):
            with LocalCluster(n_workers=w, threads_per_worker=1, processes=True, dashboard_address=None) as cl, Client(cl) as c:
                c.wait_for_workers(w)
                ffr_blade.sweep(cases.head(2 * w), client=c, progress=False)  # workers import the package once
                for bname, batch in (("batched", None), ("one task per case", 1)):
                    if batch == 1 and cases is LONG:
                        continue
                    rows.append(("%d worker%s, %s" % (w, "s" if w > 1 else "", bname), walls(lambda: ffr_blade.sweep(cases, client=c, progress=False, batch=batch))))
        if cases is SHORT:
            rows.append(("fmpy.simulate_fmu loop (statistics only, no modes)", walls(lambda: fmpy_loop(cases))))
        n = len(cases)
        for name, w in rows:
            print("| %s | %s | %.2f / %.2f / %.2f | %.1f | %.2f |" % (label, name, w[0], w[1], w[2], n / w[1], serial[1] / w[1]))
        one = dict(rows).get("1 worker, batched")
        if one:
            print("| %s | Dask's cost per case, batched (1 worker over serial) | %.1f %% | | |" % (label, 100 * (one[1] / serial[1] - 1)))
