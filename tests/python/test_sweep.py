"""Load-case sweeps on Dask (ffr_blade.sweep): 200 cases on a LocalCluster of 2 workers,
every case present once, equal bit for bit to a serial run of the same cases, a diverging
case and a bad blade file reported in their rows while the rest complete, and a worker
killed mid-sweep losing no case."""
import os
import signal
import threading
import time

import numpy as np
import pytest

ffr_blade = pytest.importorskip("ffr_blade", reason="the Python package is not installed: packaging/test.sh installs it")
pd = pytest.importorskip("pandas")
distributed = pytest.importorskip("distributed")


def cases():
    rows = [{"rpm": 300.0 + 2.0 * (i % 60), "collective": 0.002 * (i % 7), "lift": 1500.0 + 10.0 * i, "gust_amplitude": 0.3 + 0.001 * i,
             "gust_start": 0.02, "gust_length": 0.04, "duration": 0.1, "dt": 2e-3} for i in range(198)]
    rows.insert(50, {"lift": 1e12, "duration": 0.1, "dt": 2e-3})          # diverges
    rows.insert(120, {"blade": "/nonexistent/blade.toml", "duration": 0.1})  # bad blade file
    return pd.DataFrame(rows)


def test_a_sweep_of_200_cases_on_two_workers_survives_a_killed_worker():
    table = cases()
    serial = ffr_blade.sweep(table, client="serial", progress=False)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        client.wait_for_workers(2)
        pids = list(client.run(os.getpid).values())
        out = {}
        th = threading.Thread(target=lambda: out.setdefault("r", ffr_blade.sweep(table, client=client, progress=False)))
        th.start()
        time.sleep(1.0)
        alive_at_kill = th.is_alive()
        os.kill(pids[0], signal.SIGKILL)  # the nanny starts a new worker; its tasks run again
        th.join(timeout=300)
        assert alive_at_kill, "the sweep ended before the worker was killed: the test needs longer cases"
        parallel = out["r"]
    finally:
        client.close()
        cluster.close()
    assert len(parallel) == len(table) == 200
    errors = parallel["error"]
    assert errors.iloc[50].startswith("SimulationError") and "diverged" in errors.iloc[50], errors.iloc[50]
    assert errors.iloc[120].startswith("BladeError") and "/nonexistent/blade.toml" in errors.iloc[120], errors.iloc[120]
    assert (errors.drop([50, 120]) == "").all()
    # bit for bit the serial results, row for row
    num = serial.select_dtypes("number").columns
    a, b = serial[num].to_numpy(), parallel[num].to_numpy()
    assert np.array_equal(np.isnan(a), np.isnan(b)) and np.array_equal(a[~np.isnan(a)], b[~np.isnan(b)])
    assert (serial["error"] == parallel["error"]).all()
    # and the statistics are those of the blade: a higher lift gives a higher peak thrust
    ok = parallel[parallel["error"] == ""]
    assert (ok["shaft.force[3].max"] > ok["shaft.force[3].mean"]).all()
    assert np.corrcoef(ok["lift"], ok["shaft.force[3].max"])[0, 1] > 0.99


def test_the_sweep_command_writes_parquet(tmp_path):
    import subprocess
    import sys
    csv = tmp_path / "cases.csv"
    pd.DataFrame([{"rpm": 400.0, "duration": 0.05}, {"rpm": 420.0, "duration": 0.05, "collective": 0.02}]).to_csv(csv, index=False)
    exe = os.path.join(os.path.dirname(sys.executable), "ffr-blade")
    out = subprocess.run([exe, "sweep", str(csv), "--out", str(tmp_path / "r.parquet"), "--timeseries", str(tmp_path / "ts")], capture_output=True, text=True, check=True)
    assert "2 cases, 0 failed" in out.stdout, out.stdout + out.stderr
    r = pd.read_parquet(tmp_path / "r.parquet")
    assert list(r["rpm"]) == [400.0, 420.0] and (r["error"] == "").all()
    ts = pd.read_parquet(tmp_path / "ts" / "case_1.parquet")
    assert len(ts) == 51 and "shaft.force[3]" in ts
