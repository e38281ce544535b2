"""The Python package (pip install . of pyproject.toml; python/): the same numbers as the
command line (bit for bit for Campbell frequencies of the same mesh) and as the packaged
FMU driven through fmpy (1e-12 of peak), blade-file errors as exceptions with file, line and
field, the GIL released while the library computes."""
import csv
import io
import os
import subprocess
import threading

import numpy as np
import pytest

from conftest import CLI, ROOT, package

ffr_blade = pytest.importorskip("ffr_blade", reason="the Python package is not installed: .venv/bin/pip install . (packaging/test.sh does)")


def test_campbell_equals_the_command_line_bit_for_bit():
    out = subprocess.run([CLI, "campbell", "--rpm", "0:400:5", "--modes", "6"], capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    c = ffr_blade.campbell(ffr_blade.Blade.default(), rpm=[0.0, 100.0, 200.0, 300.0, 400.0], modes=6)
    assert c["frequency_hz"].shape == (6, 5)
    for r in rows:
        line, speed = int(r["mode"]) - 1, [0.0, 100.0, 200.0, 300.0, 400.0].index(float(r["rpm"]))
        assert float(r["frequency_hz"]) == c["frequency_hz"][line, speed], r
        assert float(r["damping_ratio"]) == c["damping_ratio"][line, speed], r
        assert r["line"] == c["lines"][line] and r["label"] == c["labels"][line][speed]


def test_modes_match_the_command_line_table():
    out = subprocess.run([CLI, "modes", "--rpm", "300", "--modes", "5"], capture_output=True, text=True, check=True).stdout
    table = [l.split() for l in out.splitlines()[3:8]]
    m = ffr_blade.Blade.default().modes(rpm=300, n=5)
    for row, f, label in zip(table, m["frequency_hz"], m["labels"]):
        assert row[1] == "%.5f" % f and " ".join(row[4:6]) == label
    # the shapes: n x nodes x 6, unit largest entry, zero at the clamped root
    s = m["shapes"]
    assert s.shape[0] == 5 and s.shape[2] == 6
    assert np.allclose(np.abs(s).reshape(5, -1).max(axis=1), 1.0) and np.all(s[:, 0, :] == 0)


def test_simulate_equals_the_fmu_under_fmpy(default_fmu):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    t = np.round(np.arange(0, 201) * 1e-3, 12)
    lift = 1000.0 * (1 + 0.5 * np.sin(2 * np.pi * 5 * t))
    outputs = ["root.force[1]", "root.moment[2]", "tip.disp[3]", "shaft.moment[3]", "aero[10].shaft_vel[3]"]
    r = ffr_blade.simulate(ffr_blade.Blade.default(), t, inputs={"rotor.speed": 44.4, "aero[10].force[3]": lift},
                           parameters={"hub.frame": 2}, outputs=outputs)
    md = read_model_description(default_fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f = FMU2Slave(guid=md.guid, unzipDirectory=extract(default_fmu), modelIdentifier="ffr_blade", instanceName="api")
    f.instantiate()
    f.setInteger([vr["hub.frame"]], [2])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    rows = []
    for k in range(len(t)):
        if k > 0:
            f.doStep(t[k - 1], t[k] - t[k - 1])
        f.setReal([vr["rotor.speed"], vr["aero[10].force[3]"]], [44.4, lift[k]])
        if k == 0:
            f.exitInitializationMode()
        rows.append(f.getReal([vr[n] for n in outputs]))
    f.terminate()
    f.freeInstance()
    rows = np.array(rows)
    for j, n in enumerate(outputs):
        peak = np.abs(rows[:, j]).max()
        diff = np.abs(r[n] - rows[:, j]).max()
        print("%-22s Python API vs FMU: max |diff| / peak = %.1e" % (n, diff / peak))
        assert diff <= 1e-12 * peak


def test_blade_file_errors_carry_file_line_and_field(tmp_path):
    text = open(os.path.join(ROOT, "src", "io", "default_blade.toml")).read()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("mass = 11.0", "mass = -11.0", 1))
    # a station's validation problem is placed on its [[station]] line, as the CLI reports it
    line = 1 + text[: text.index("[[station]]")].count("\n")
    with pytest.raises(ffr_blade.BladeError) as e:
        ffr_blade.Blade.load(bad)
    assert e.value.file == str(bad) and e.value.line == line and e.value.field == "mass"
    assert "must be positive" in str(e.value) and e.value.problems[0][1] == line
    with pytest.raises(ffr_blade.SimulationError, match="rotor.pitch"):
        ffr_blade.simulate(ffr_blade.Blade.default(), [0.0, 1e-3], inputs={"rotor.pitch": 2.0}, parameters={"hub.frame": 2})
    with pytest.raises(ValueError, match="no FMU variable `rotor.sped`"):
        ffr_blade.simulate(ffr_blade.Blade.default(), [0.0, 1e-3], inputs={"rotor.sped": 2.0})


def test_package_fmu_gives_the_command_line_fmu(tmp_path):
    blade = os.path.join(ROOT, "tests", "fixtures", "fmu_uniform.toml")
    by_cli = package(tmp_path, blade, stations=6, name="cli.fmu")
    binary = os.path.join(ROOT, "target", "release", "libffr_blade.so")
    guid = ffr_blade.Blade.load(blade).package_fmu(tmp_path / "api.fmu", stations=6, binary=binary)
    import fmpy
    assert fmpy.read_model_description(by_cli).guid == guid
    assert fmpy.read_model_description(str(tmp_path / "api.fmu")).guid == guid


def test_the_gil_is_released_while_the_library_computes():
    count = [0]
    done = threading.Event()

    def tick():
        while not done.is_set():
            count[0] += 1

    th = threading.Thread(target=tick)
    th.start()
    try:
        before = count[0]
        ffr_blade.campbell(ffr_blade.Blade.default(), rpm=np.linspace(0, 500, 9), modes=8, elements=40)
        during = count[0] - before  # read at once: the main thread holds the GIL again
    finally:
        done.set()
        th.join()
    assert during > 1000, "another Python thread ran %d times during the computation" % during


def test_the_wheel_ships_the_command_line():
    exe = os.path.join(os.path.dirname(os.path.realpath(__import__("sys").executable)), "ffr-blade")
    if not os.path.exists(exe):
        exe = os.path.join(os.path.dirname(__import__("sys").executable), "ffr-blade")
    out = subprocess.run([exe, "check"], capture_output=True, text=True, check=True).stdout
    assert "valid" in out and "10 aero stations" in out
