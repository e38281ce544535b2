"""The packaged FMU driven through fmpy (issue 4). Expected values from closed forms
(../shared/reference/README.md §2, §5) or from the FMU's own definition files."""
import os
import shutil
import zipfile

import numpy as np
import pytest
import fmpy
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import package, ROOT

# fixture blade (tests/fixtures/fmu_uniform.toml)
L, M, EI, E = 5.0, 7.0, 2.0e4, 0.5


def vrs(md):
    return {v.name: v.valueReference for v in md.modelVariables}


def inputs(md, t):
    """Structured input array for simulate_fmu: every input, zero until set."""
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    dtype = [("time", np.double)] + [(n, np.double) for n in names]
    a = np.zeros(len(t), dtype=dtype)
    a["time"] = t
    return a


def test_validate_and_layout(default_fmu, uniform_fmu):
    for f in (default_fmu, uniform_fmu):
        assert validate_fmu(f) == [], validate_fmu(f)
        names = zipfile.ZipFile(f).namelist()
        assert "modelDescription.xml" in names
        assert "binaries/linux64/ffr_blade.so" in names
        assert "documentation/index.html" in names
        assert any(n.startswith("resources/") for n in names)
    md = fmpy.read_model_description(default_fmu)
    cs = md.coSimulation
    assert cs.modelIdentifier == "ffr_blade"
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions
    assert md.defaultExperiment is not None
    doc = zipfile.ZipFile(default_fmu).read("documentation/index.html").decode()
    assert "hub.omega[3]" in doc and "aero[10].rot[1]" in doc


def test_station_count_follows_the_package_option(tmp_path):
    f = package(tmp_path, os.path.join(ROOT, "tests", "fixtures", "fmu_uniform.toml"), stations=13)
    md = fmpy.read_model_description(f)
    names = vrs(md)
    assert "aero[13].force[3]" in names and "aero[14].force[3]" not in names
    assert validate_fmu(f) == []
    # the station positions are read-only variables at the strip centres
    r = fmpy.simulate_fmu(f, stop_time=0.01, step_size=0.01, output=["aero[1].s", "aero[13].s"])
    assert r["aero[1].s"][-1] == pytest.approx(L * 0.5 / 13, rel=1e-12)
    assert r["aero[13].s"][-1] == pytest.approx(L * 12.5 / 13, rel=1e-12)


def test_constant_spin_gives_the_centrifugal_root_force(uniform_fmu):
    md = fmpy.read_model_description(uniform_fmu)
    omega = 40.0
    t = np.array([0.0, 1.0])
    u = inputs(md, t)
    u["hub.omega[3]"] = omega
    u["hub.acc[1]"] = -omega ** 2 * E  # centripetal acceleration of the root at hub radius E
    r = fmpy.simulate_fmu(uniform_fmu, stop_time=0.2, step_size=0.002, input=u, output=["root.force[1]"])
    expected = omega ** 2 * M * (E * L + L * L / 2)
    assert r["root.force[1]"][-1] == pytest.approx(expected, rel=5e-3)


def test_rotor_mode_spin_gives_the_centrifugal_force_in_the_shaft_frame(uniform_fmu):
    # hub.frame = 2: only the shaft speed is given; the FMU derives the root motion from the
    # blade file's hub radius (no precone, no pitch here), and the shaft-frame radial force
    # is Ω² ∫ m (e + x) dx like the root-frame one fed by hand above
    md = fmpy.read_model_description(uniform_fmu)
    omega = 40.0
    t = np.array([0.0, 1.0])
    u = inputs(md, t)
    u["rotor.speed"] = omega
    r = fmpy.simulate_fmu(uniform_fmu, stop_time=0.2, step_size=0.002, input=u, output=["root.force[1]", "shaft.force[1]"],
                          start_values={"hub.frame": 2})
    expected = omega ** 2 * M * (E * L + L * L / 2)
    assert r["shaft.force[1]"][-1] == pytest.approx(expected, rel=5e-3)
    assert r["shaft.force[1]"][-1] == pytest.approx(r["root.force[1]"][-1], rel=1e-12)


def test_aero_load_step_settles_to_the_static_deflection(uniform_fmu):
    md = fmpy.read_model_description(uniform_fmu)
    p = 60.0
    t = np.array([0.0, 10.0])
    u = inputs(md, t)
    for i in range(1, 9):
        u["aero[%d].force[3]" % i] = p
    # five times the file's structural damping: the first flap mode (7.5 rad/s) decays in 0.4 s
    r = fmpy.simulate_fmu(uniform_fmu, stop_time=6.0, step_size=0.005, input=u, output=["tip.disp[3]"],
                          start_values={"initial_state": 1, "structure.damping_scale": 5.0})
    assert r["tip.disp[3]"][-1] == pytest.approx(p * L ** 4 / (8 * EI), rel=5e-3)
    # it started at rest and moved there
    assert abs(r["tip.disp[3]"][0]) < 1e-12


def test_communication_steps_that_are_not_multiples_of_the_internal_step(uniform_fmu):
    md = fmpy.read_model_description(uniform_fmu)
    t = np.array([0.0, 10.0])
    u = inputs(md, t)
    u["hub.omega[3]"] = 30.0
    u["aero[8].force[3]"] = 200.0
    runs = {}
    for dt in (0.001, 0.0013):
        runs[dt] = fmpy.simulate_fmu(uniform_fmu, stop_time=0.26, output_interval=dt, input=u, output=["tip.disp[3]"],
                                     start_values={"solver.h_max": 0.001, "initial_state": 1})
    a, b = runs[0.001], runs[0.0013]
    # common points every 13 ms; both resolve the dynamics with h <= 1 ms (tolerance: 1 % of peak)
    ta = {round(x, 9): y for x, y in zip(a["time"], a["tip.disp[3]"])}
    peak = max(abs(a["tip.disp[3]"]))
    common = [(ta[round(x, 9)], y) for x, y in zip(b["time"], b["tip.disp[3]"]) if round(x, 9) in ta]
    assert len(common) >= 20
    assert max(abs(x - y) for x, y in common) < 1e-2 * peak
    # and the time grid does not drift
    assert b["time"][-1] == pytest.approx(0.26, abs=1e-12)


def slave(path, tmp_path, guid=None, name="inst"):
    md = fmpy.read_model_description(path)
    d = fmpy.extract(path, unzipdir=str(tmp_path / ("x_" + name)))
    s = FMU2Slave(guid=guid or md.guid, unzipDirectory=d, modelIdentifier="ffr_blade", instanceName=name)
    return md, s


def test_state_get_set_and_serialise_resume_bitwise(default_fmu, tmp_path):
    md, s = slave(default_fmu, tmp_path)
    v = vrs(md)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([v["hub.omega[3]"]], [44.4])
    s.exitInitializationMode()
    out = [v["root.force[1]"], v["root.moment[2]"], v["tip.disp[3]"], v["aero[5].rot[1]"]]
    t, h = 0.0, 0.002
    for k in range(50):
        s.setReal([v["aero[10].force[3]"]], [1000.0 * np.sin(0.3 * k)])
        s.doStep(t, h)
        t += h
    st = s.getFMUstate()
    blob = s.serializeFMUstate(st)

    def run(t):
        res = []
        for k in range(50, 100):
            s.setReal([v["aero[10].force[3]"]], [1000.0 * np.sin(0.3 * k)])
            s.doStep(t, h)
            t += h
            res.append(s.getReal(out))
        return res

    first = run(t)
    s.setFMUstate(st)
    second = run(t)
    st2 = s.deSerializeFMUstate(blob)
    s.setFMUstate(st2)
    third = run(t)
    assert first == second == third  # bitwise
    s.freeFMUstate(st)
    s.freeFMUstate(st2)
    s.terminate()
    s.freeInstance()


def test_negative_cases(default_fmu, tmp_path):
    md, s = slave(default_fmu, tmp_path, guid="{00000000-0000-4000-8000-000000000000}", name="wrongguid")
    with pytest.raises(Exception):
        s.instantiate()
    md, s = slave(default_fmu, tmp_path, name="neg")
    v = vrs(md)
    s.instantiate()
    with pytest.raises(FMICallException):
        s.doStep(0.0, 0.001)  # before initialisation: illegal call sequence
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.getReal([99999])  # unknown value reference
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.setReal([v["hub.omega[3]"]], [float("nan")])
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.doStep(0.0, 0.0)  # step size <= 0
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    st = s.getFMUstate()
    blob = bytearray(s.serializeFMUstate(st))
    blob[40] ^= 0xFF
    with pytest.raises(FMICallException):
        s.deSerializeFMUstate(bytes(blob))
    with pytest.raises(FMICallException):
        s.deSerializeFMUstate(b"not a state at all")
    s.freeInstance()


def test_resource_path_with_spaces_and_percent(uniform_fmu, tmp_path):
    weird = tmp_path / "dir with space %20 and %"
    weird.mkdir()
    md = fmpy.read_model_description(uniform_fmu)
    d = fmpy.extract(uniform_fmu, unzipdir=str(weird / "fmu"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="ffr_blade", instanceName="w")
    s.instantiate()  # fmpy passes a percent-encoded file URI of this directory
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    # the blade came from the resources (8 stations at strip centres of 5 m)
    assert s.getReal([vrs(md)["aero[8].s"]])[0] == pytest.approx(L * 7.5 / 8)
    s.terminate()
    s.freeInstance()


def test_a_bmodes_deck_packages_and_runs(tmp_path):
    deck = os.path.join(ROOT, "tests", "fixtures", "bmodes", "03_rotating_uniform_blade", "rotating_blade.bmi")
    f = package(tmp_path, deck, stations=6)
    assert validate_fmu(f) == []
    names = zipfile.ZipFile(f).namelist()
    assert "resources/rotating_blade.bmi" in names and "resources/rotating_blade_sec_props.dat" in names
    md = fmpy.read_model_description(f)
    t = np.array([0.0, 1.0])
    u = inputs(md, t)
    u["hub.omega[3]"] = 6.0
    r = fmpy.simulate_fmu(f, stop_time=0.05, step_size=0.005, input=u, output=["root.force[1]"])
    # Ω² m L² / 2 for the Wright blade (hub radius 0): 36 · 100 · 31.623² / 2
    assert r["root.force[1]"][-1] == pytest.approx(36 * 100 * 31.623 ** 2 / 2, rel=5e-3)
