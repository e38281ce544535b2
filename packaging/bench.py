"""Prints one table of measured ratios (run through packaging/bench)."""
import contextlib
import io
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DECK = os.path.join(ROOT, "tests", "fixtures", "bmodes", "03_rotating_uniform_blade", "rotating_blade.bmi")
CLI = os.path.join(ROOT, "target", "release", "ffr-blade")
REPS = int(os.environ.get("BENCH_REPS", "7"))
PYBMODES = r'''
import sys, numpy as np
from pybmodes.campbell import campbell_sweep
deck, top, n, modes, out = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
rpm = np.linspace(0.0, top, n)
res = campbell_sweep(deck, rpm, n_blade_modes=modes, n_tower_modes=0, track_by_mac=False)
with open(out, "w") as f:
    f.write("rpm,mode,frequency_hz\n")
    for i, r in enumerate(res.omega_rpm):
        for k in range(res.frequencies.shape[1]):
            f.write("%r,%d,%r\n" % (float(r), k + 1, float(res.frequencies[i, k])))
'''


def timed(cmd, env=None):
    walls = []
    for _ in range(REPS):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, env=env)
        walls.append(time.perf_counter() - t)
    return min(walls), statistics.median(walls), max(walls)


def read(path, col):
    rows = {}
    with open(path) as f:
        head = f.readline().strip().split(",")
        ir, ifr = head.index("rpm"), head.index(col)
        for line in f:
            p = line.strip().split(",")
            rows.setdefault(round(float(p[ir]), 4), []).append(float(p[ifr]))
    return {k: sorted(v) for k, v in rows.items()}


def refined_deck(tmp, elements):
    """The uniform-blade deck (tests/fixtures/bmodes/01_uniform_blade) with `elements` equal
    elements: pyBModes takes its mesh from the deck."""
    src = os.path.join(ROOT, "tests", "fixtures", "bmodes", "01_uniform_blade")
    out = os.path.join(tmp, "uniform_%d" % elements)
    os.makedirs(out, exist_ok=True)
    shutil.copy(os.path.join(src, "uniform_blade_sec_props.dat"), out)
    lines = []
    for line in open(os.path.join(src, "uniform_blade.bmi")):
        if "nselt:" in line:
            line = "%d        nselt:     number of beam elements (-)\n" % elements
        elif line.startswith("0.00 0.05"):
            line = " ".join("%.8f" % (k / elements) for k in range(elements + 1)) + "\n"
        lines.append(line)
    deck = os.path.join(out, "uniform_blade.bmi")
    open(deck, "w").write("".join(lines))
    return deck


def first_six(path, col="frequency_hz"):
    return {k: v[:6] for k, v in read(path, col).items()}


def campbell_against_pybmodes(tmp, script):
    """Issue 22's Campbell bar: the uniform blade, 13 speeds 0-20 rpm x 8 modes, ours at 60
    elements (deflected reference, the default, and undeformed, the problem pyBModes solves)
    against pyBModes at 120, whole process; each one's largest error of the first six
    frequencies against the converged answer (ours at 480 elements, undeformed)."""
    top, n, modes = 20.0, 13, 8
    deck60 = os.path.join(ROOT, "tests", "fixtures", "bmodes", "01_uniform_blade", "uniform_blade.bmi")
    deck120 = refined_deck(tmp, 120)
    env1 = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    conv = os.path.join(tmp, "conv.csv")
    subprocess.run([CLI, "campbell", deck60, "--elements", "480", "--reference", "undeformed", "--rpm", "0:%r:%d" % (top, n), "--modes", str(modes), "--csv", conv], check=True, capture_output=True)
    converged = first_six(conv)
    py_csv = os.path.join(tmp, "py120.csv")
    py = timed([sys.executable, script, deck120, repr(top), str(n), str(modes), py_csv], env=env1)

    def error(path):
        got = first_six(path)
        return max(abs(x - y) / y for rpm in converged for x, y in zip(got[min(got, key=lambda k: abs(k - rpm))], converged[rpm]))

    rows = []
    for ref in ("deflected", "undeformed"):
        ours_csv = os.path.join(tmp, "ours60_%s.csv" % ref)
        ours = timed([CLI, "campbell", deck60, "--elements", "60", "--reference", ref, "--rpm", "0:%r:%d" % (top, n), "--modes", str(modes), "--csv", ours_csv])
        rows.append((ref, ours, error(ours_csv)))
    for ref, ours, err in rows:
        print("| Campbell, uniform blade, 13 speeds x 8 modes, ours 60 elements (%s reference) against pyBModes 120 | %.1f / %.1f / %.1f ms (first 6 frequencies within %.1e of converged) | pyBModes %.0f / %.0f / %.0f ms (within %.1e) | %.1fx faster |" % (
            ref, 1e3 * ours[0], 1e3 * ours[1], 1e3 * ours[2], err, 1e3 * py[0], 1e3 * py[1], 1e3 * py[2], error(py_csv), py[1] / ours[1]))


def main():
    tmp = tempfile.mkdtemp()
    top, n, modes = 114.59156, 13, 10  # 0..12 rad/s, the Wright table's range
    ours_csv, py_csv, script = os.path.join(tmp, "ours.csv"), os.path.join(tmp, "py.csv"), os.path.join(tmp, "pybm.py")
    open(script, "w").write(PYBMODES)
    env1 = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    ours = timed([CLI, "campbell", DECK, "--rpm", "0:%r:%d" % (top, n), "--modes", str(modes), "--csv", ours_csv])
    py = timed([sys.executable, script, DECK, repr(top), str(n), str(modes), py_csv], env=env1)
    a, b = read(ours_csv, "frequency_hz"), read(py_csv, "frequency_hz")
    worst = 0.0
    for rpm in a:
        key = min(b, key=lambda k: abs(k - rpm))
        for x, y in zip(a[rpm][:6], b[key][:6]):
            worst = max(worst, abs(x - y) / y)
    print("machine: %d cores; %d repetitions, wall time of the whole process (min / median / max)" % (os.cpu_count(), REPS))
    print()
    print("| measurement | ffr-blade | peer | ratio (median) |")
    print("|---|---|---|---|")
    print("| Campbell, Wright deck, 13 speeds x 10 modes, 20 elements | %.1f / %.1f / %.1f ms | pyBModes %.0f / %.0f / %.0f ms | %.1fx faster |" % (
        1e3 * ours[0], 1e3 * ours[1], 1e3 * ours[2], 1e3 * py[0], 1e3 * py[1], 1e3 * py[2], py[1] / ours[1]))
    print("| first 6 frequencies, every speed, same deck and mesh | max difference %.2e relative to pyBModes (ours includes Coriolis coupling and rotary inertia, pyBModes neither) | | |" % worst)
    campbell_against_pybmodes(tmp, script)
    # the FMU under fmpy: wall time per simulated second, and the share of it spent inside
    # the FMU's C functions (timed around every call fmpy makes to doStep/setReal/getReal;
    # includes ctypes' own marshalling, so it is an upper bound of the FMU's share)
    import fmpy
    from fmpy.fmi2 import FMU2Slave
    fmu = os.path.join(ROOT, "target", "fmu", "ffr_blade.fmu")
    md = fmpy.read_model_description(fmu)
    unzipped = fmpy.extract(fmu)
    stop, h = 10.0, 0.01
    for label, sv in (("nodal, 20 elements", {}), ("modal, 10 modes", {"solver.modal": True, "solver.modes": 10})):
        t = np.array([0.0, stop])
        u = np.array([(x, 44.4) for x in t], dtype=[("time", float), ("hub.omega[3]", float)])
        walls, inside = [], []
        for _ in range(3):
            inst = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
            inst.instantiate()
            spent = [0.0]
            for name in ("doStep", "setReal", "getReal"):
                call = getattr(inst, name)

                def timed_call(*a, _call=call, **k):
                    t1 = time.perf_counter()
                    r = _call(*a, **k)
                    spent[0] += time.perf_counter() - t1
                    return r
                setattr(inst, name, timed_call)
            t0 = time.perf_counter()
            with contextlib.redirect_stdout(io.StringIO()):  # fmpy warns about inputs left at 0
                fmpy.simulate_fmu(fmu, stop_time=stop, output_interval=h, input=u, start_values=sv, output=["root.force[1]", "tip.disp[3]"], fmu_instance=inst, model_description=md)
            walls.append(time.perf_counter() - t0)
            inside.append(spent[0])
            inst.freeInstance()
        w = statistics.median(walls)
        share = statistics.median(inside) / w
        steps = stop / h
        print("| FMU under fmpy, %s, 10 ms communication step | %.3f s wall per simulated s (%.0f us per step, %.0f us of it in fmpy) | FMU calls %.0f %% of the wall time | %.0fx faster than real time |" % (
            label, w / stop, 1e6 * w / steps, 1e6 * (w - statistics.median(inside)) / steps, 100 * share, stop / w))
    out = subprocess.run([os.path.join(ROOT, "target", "release", "examples", "fmu_speed")], capture_output=True, text=True, check=True).stdout
    for line in out.strip().splitlines()[1:]:
        print("| FMU's own computation (C API in-process): %s | | | |" % line.strip())
    print()
    print(subprocess.run([os.path.join(ROOT, "target", "release", "examples", "scaling")], capture_output=True, text=True, check=True).stdout)


if __name__ == "__main__":
    main()
