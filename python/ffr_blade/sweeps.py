"""Load-case sweeps: many independent time runs of the blade in rotor mode on Dask, in batches.

A case is a row of parameters (every column optional; defaults below):

    blade           blade file (TOML or .bmi); empty or missing: the embedded default blade
    rpm             rotor speed (rpm; default the blade's nominal speed)
    collective      pitch input on top of the blade file's pitch_deg (rad, default 0)
    lift            lift per length at the tip (N/m, default 2500), growing as r² along the
                    span at every aero station, with a drag of 5 % of it (toward the trailing edge)
    gust_amplitude  a 1 − cos gust raising the lift by this fraction (default 0.5)
    gust_start      its start (s, default 0.2) and gust_length its length (s, default 0.1)
    duration        simulated time (s, default 1) and dt the communication step (s, default 1e-3)
    h_max           largest internal step (s, default 1e-3)
    modes           number of modes of the damping statistics (default 3)

Each case gives one row of statistics: peak, min and mean of the root loads in the rotating
shaft frame (shaft.force[1..3], shaft.moment[1..3]) and of the tip deflection (tip.disp[1..3],
tip.rot[1]), and frequency and damping of the first `modes` modes at the case's speed. A case
that fails (a bad blade file, a step that diverges, a bad parameter) is reported in its row
(`error`, the exception's text) and never stops the sweep.
"""
from __future__ import annotations

import math
import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np

DEFAULTS = {"blade": "", "rpm": float("nan"), "collective": 0.0, "lift": 2500.0, "gust_amplitude": 0.5,
            "gust_start": 0.2, "gust_length": 0.1, "duration": 1.0, "dt": 1e-3, "h_max": 1e-3, "modes": 3}
OUTPUTS = ["shaft.force[1]", "shaft.force[2]", "shaft.force[3]", "shaft.moment[1]", "shaft.moment[2]", "shaft.moment[3]",
           "tip.disp[1]", "tip.disp[2]", "tip.disp[3]", "tip.rot[1]"]


def _case(row: Mapping[str, Any]) -> dict:
    c = dict(DEFAULTS)
    for k, v in row.items():
        if k in DEFAULTS and not (isinstance(v, float) and math.isnan(v) and k != "rpm"):
            c[k] = v
    if c["blade"] is None or (isinstance(c["blade"], float) and math.isnan(c["blade"])):
        c["blade"] = ""
    return c


def run_case(row: Mapping[str, Any], timeseries: Optional[str] = None, index: int = 0) -> dict:
    """One load case: its statistics (and, with `timeseries` a directory, its time series in
    `timeseries/case_<index>.parquet`). Never raises: a failure is the row's `error`."""
    import ffr_blade
    c = _case(row)
    out: dict = {"case": index}
    try:
        blade = ffr_blade.Blade.load(c["blade"]) if c["blade"] else ffr_blade.Blade.default()
        speed = blade.nominal_speed if math.isnan(float(c["rpm"])) else float(c["rpm"]) * math.pi / 30.0
        n = int(round(float(c["duration"]) / float(c["dt"])))
        if n < 1:
            raise ValueError("duration %r s shorter than dt %r s" % (c["duration"], c["dt"]))
        t = np.arange(n + 1) * float(c["dt"])
        g0, gl = float(c["gust_start"]), float(c["gust_length"])
        gust = (g0, g0 + gl, float(c["gust_amplitude"])) if gl > 0 else None
        # the default load scenario at the blade's own aero stations (src/sim/scenario.rs)
        inputs = {"rotor.speed": speed, "rotor.pitch": float(c["collective"])}
        inputs.update(ffr_blade.lift_loads(blade, t, float(c["lift"]), gust))
        res = ffr_blade.simulate(blade, t, inputs=inputs, parameters={"hub.frame": 2, "solver.h_max": float(c["h_max"])}, outputs=OUTPUTS)
        for name in OUTPUTS:
            y = res[name]
            out[name + ".max"], out[name + ".min"], out[name + ".mean"] = float(y.max()), float(y.min()), float(y.mean())
        k = int(c["modes"])
        modes = blade.modes(rpm=speed * 30.0 / math.pi, n=k)
        for j in range(k):
            out["mode%d.label" % (j + 1)] = modes["labels"][j]
            out["mode%d.frequency_hz" % (j + 1)] = float(modes["frequency_hz"][j])
            out["mode%d.damping_ratio" % (j + 1)] = float(modes["damping_ratio"][j])
        if timeseries:
            import pandas as pd
            os.makedirs(timeseries, exist_ok=True)
            pd.DataFrame(res).to_parquet(os.path.join(timeseries, "case_%d.parquet" % index))
        out["error"] = ""
    except Exception as e:  # a failed case is a result, not the end of the sweep
        out["error"] = "%s: %s" % (type(e).__name__, e)
    return out


def run_batch(batch: Sequence[tuple], timeseries: Optional[str] = None) -> list:
    """Several cases, (index, row) each, one after the other in one task: their rows."""
    return [run_case(row, timeseries, index) for index, row in batch]


#: Tasks per worker when the cases are batched automatically: enough for the scheduler to
#: balance cases of unequal cost, few enough that Dask's own cost per task (a few ms) is
#: shared by many short cases.
TASKS_PER_WORKER = 16


def sweep(cases, client: Union[None, str, Any] = None, timeseries: Optional[str] = None,
          progress: bool = True, n_workers: int = 2, batch: Optional[int] = None):
    """Runs every case (a pandas DataFrame or a list of dicts of the columns above) on Dask
    and returns a pandas DataFrame: the case parameters, the statistics and `error`, one row
    per case in the order given.

    The cases go to the workers in batches, each batch one task run case after case:
    `batch` cases each, or (None) as many as make `TASKS_PER_WORKER` tasks per worker, so that
    Dask's cost per task stays small next to short cases while long ones still spread over
    every worker. `batch=1` is one task per case.

    `client`: None starts a `distributed.LocalCluster` of `n_workers` single-threaded worker
    processes on this machine (closed afterwards); a scheduler address ("tcp://host:8786")
    or a `distributed.Client` runs the same tasks on that cluster; "serial" runs them here, one
    after the other (the reference the parallel runs equal bit for bit). A task lost with a
    worker is run again elsewhere (Dask's own rescheduling, plus `retries`), so no case is
    lost. `progress`: Dask's progress bar.
    """
    import pandas as pd
    table = cases if isinstance(cases, pd.DataFrame) else pd.DataFrame(list(cases))
    rows = table.to_dict(orient="records")
    if isinstance(client, str) and client == "serial":
        results = [run_case(r, timeseries, i) for i, r in enumerate(rows)]
    else:
        from distributed import Client, LocalCluster
        own = None
        if client is None:
            own = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None)
            c = Client(own)
        elif isinstance(client, str):
            c = Client(client)
        else:
            c = client
        try:
            if batch is None:
                # every worker (scheduler_info() lists at most a few by default)
                workers = max(1, len(c.nthreads()))
                size = max(1, math.ceil(len(rows) / (TASKS_PER_WORKER * workers)))
            else:
                size = int(batch)
                if size < 1:
                    raise ValueError("batch must be at least 1 case, got %r" % (batch,))
            indexed = list(enumerate(rows))
            batches = [indexed[i:i + size] for i in range(0, len(indexed), size)]
            futures = c.map(run_batch, batches, [timeseries] * len(batches), pure=False, retries=3)
            if progress:
                from distributed import progress as bar
                bar(futures)
            results = [row for done in c.gather(futures) for row in done]
        finally:
            if client is None or isinstance(client, str):
                c.close()
            if own is not None:
                own.close()
    stats = pd.DataFrame(results).set_index("case").sort_index()
    return pd.concat([table.reset_index(drop=True), stats.reset_index(drop=True)], axis=1)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """`ffr-blade sweep CASES.csv --out RESULTS.parquet [--scheduler ADDRESS]`."""
    import argparse
    import pandas as pd
    p = argparse.ArgumentParser(prog="ffr-blade sweep", description="Load-case sweep on Dask: one time run per row of CASES.csv (columns: " + ", ".join(DEFAULTS) + ")")
    p.add_argument("cases", help="CSV of load cases, one per row")
    p.add_argument("--out", required=True, help="Parquet file of the per-case statistics")
    p.add_argument("--scheduler", help="Dask scheduler address (default: a local cluster on this machine)")
    p.add_argument("--workers", type=int, default=2, help="workers of the local cluster (default 2)")
    p.add_argument("--timeseries", help="directory for each case's time series (case_<i>.parquet)")
    a = p.parse_args(argv)
    cases = pd.read_csv(a.cases, keep_default_na=True)
    result = sweep(cases, client=a.scheduler, timeseries=a.timeseries, n_workers=a.workers)
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    result.to_parquet(a.out)
    failed = int((result["error"] != "").sum())
    print("%d cases, %d failed; wrote %s" % (len(result), failed, a.out))
    return 0
