"""The same scenarios through fmpy, libcosim (libcosimpy), ecos (ecospy) and
fmu-manipulation-toolbox's checker: a spin-up to nominal speed with a time-varying aero load
given as root-frame motion (hub.frame = root), and the same in rotor mode (hub.frame = rotor,
aero.frame = shaft) with a 1/rev cyclic pitch and the shaft-frame outputs. Outputs must
agree with fmpy's to 1e-9 of each output's peak at common communication points (libcosim
counts time in integer nanoseconds, so its step sizes differ from 1 ms in the last bits;
ecos accumulates time in floating point, so its communication points drift by ulps)."""
import math
import shutil
import subprocess
import sys

import fmpy
import pytest
from fmpy.fmi2 import FMU2Slave

H, N = 0.001, 1000
OUTPUTS = ["root.force[1]", "root.moment[2]", "tip.disp[3]", "shaft.force[3]", "shaft.moment[3]", "aero[10].shaft_vel[3]", "aero[10].shaft_chord[3]"]
# the Integer parameters of each scenario
PARAMS = {"root": {}, "rotor": {"hub.frame": 2, "aero.frame": 2}}


def inputs_at(t, names, mode):
    u = dict.fromkeys(names, 0.0)
    speed, accel = 44.4 * min(1.0, t / 0.5), (44.4 / 0.5 if t < 0.5 else 0.0)
    if mode == "root":
        u["hub.omega[3]"], u["hub.omega_dot[3]"] = speed, accel
    else:
        u["rotor.speed"], u["rotor.speed_dot"] = speed, accel
        u["rotor.azimuth"] = 44.4 * (t * t / 1.0 if t < 0.5 else t - 0.25)
        u["rotor.pitch"] = 0.03 * math.sin(u["rotor.azimuth"])
        u["rotor.pitch_rate"] = 0.03 * math.cos(u["rotor.azimuth"]) * speed
        u["rotor.gravity[3]"] = -9.81
    for i in range(1, 11):
        u["aero[%d].force[3]" % i] = 1000.0 * (i / 10) ** 2 * (1.0 + 0.5 * math.sin(2 * math.pi * 5 * t))
    return u


@pytest.fixture(scope="module", params=["root", "rotor"])
def reference(default_fmu, tmp_path_factory, request):
    mode = request.param
    md = fmpy.read_model_description(default_fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    d = fmpy.extract(default_fmu, unzipdir=str(tmp_path_factory.mktemp("ref")))
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="ffr_blade", instanceName="ref")
    s.instantiate()
    for n, x in PARAMS[mode].items():
        s.setInteger([vr[n]], [x])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    u = inputs_at(0.0, names, mode)
    s.setReal([vr[n] for n in names], [u[n] for n in names])
    s.exitInitializationMode()
    rows = []
    for k in range(N):
        u = inputs_at(k * H, names, mode)
        s.setReal([vr[n] for n in names], [u[n] for n in names])
        s.doStep(k * H, H)
        rows.append(s.getReal([vr[n] for n in OUTPUTS]))
    s.terminate()
    s.freeInstance()
    return names, vr, rows, mode


def agree(rows, ref, mode, tol=1e-9):
    assert len(rows) == len(ref)
    for j, name in enumerate(OUTPUTS):
        peak = max(abs(r[j]) for r in ref)
        worst = max(abs(a[j] - b[j]) for a, b in zip(rows, ref))
        print("%s mode: %-22s max |diff| / peak = %.2e" % (mode, name, worst / peak))
        assert peak > 0 and worst <= tol * peak, (name, worst / peak)


def test_libcosim(default_fmu, reference):
    cosim = pytest.importorskip("libcosimpy.CosimExecution")
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    names, vr, ref, mode = reference
    ex = cosim.CosimExecution.from_step_size(step_size=1_000_000)  # ns
    idx = ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=default_fmu, instance_name="blade"))
    assert idx >= 0
    man, obs = CosimManipulator.create_override(), CosimObserver.create_last_value()
    assert ex.add_manipulator(manipulator=man) and ex.add_observer(observer=obs)
    for n, x in PARAMS[mode].items():
        assert ex.integer_initial_value(idx, vr[n], x)
    u0 = inputs_at(0.0, names, mode)
    for n in names:
        assert ex.real_initial_value(idx, vr[n], u0[n])
    rows = []
    for k in range(N):
        u = inputs_at(k * H, names, mode)
        assert man.slave_real_values(idx, [vr[n] for n in names], [u[n] for n in names])
        assert ex.step()
        rows.append(obs.last_real_values(idx, [vr[n] for n in OUTPUTS]))
    assert ex.status().current_time == N * 1_000_000
    ex.stop()
    agree(rows, ref, mode)


def test_ecos(default_fmu, reference):
    try:
        from ecospy import EcosLib, EcosSimulationStructure, EcosSimulation
    except (ImportError, OSError) as e:  # needs Debian's libtbb12 (.ci/run installs it)
        pytest.skip("ecospy unavailable: %s" % e)
    names, vr, ref, mode = reference
    EcosLib.set_log_level("warn")
    rows, times = [], []
    with EcosSimulationStructure() as ss:
        ss.add_model("blade", default_fmu)
        with EcosSimulation(structure=ss, step_size=H) as sim:
            for n, x in PARAMS[mode].items():
                sim.set_integer("blade::" + n, x)
            u0 = inputs_at(0.0, names, mode)
            for n in names:
                sim.set_real("blade::" + n, u0[n])
            assert sim.init(start_time=0.0)
            for k in range(N):
                u = inputs_at(k * H, names, mode)
                for n in names:
                    sim.set_real("blade::" + n, u[n])
                times.append(sim.step(1))
                rows.append([sim.get_real("blade::" + n) for n in OUTPUTS])
            sim.terminate()
    drift = max(abs(t - (k + 1) * H) for k, t in enumerate(times))
    print("ecos communication points drift from k*h by up to %.1e s" % drift)
    assert drift < 1e-12
    agree(rows, ref, mode)


def test_fmutool_check_reports_no_error(default_fmu):
    exe = shutil.which("fmutool") or shutil.which("fmutool", path=str(__import__("pathlib").Path(sys.executable).parent))
    if exe is None:
        pytest.skip("fmu-manipulation-toolbox not installed")
    r = subprocess.run([exe, "-check", "-input", default_fmu], capture_output=True, text=True)
    out = r.stdout + r.stderr
    print(out)
    assert r.returncode == 0, out
    assert "No semantic error" in out and "compliant with FMI-2.0" in out
    assert "ERROR" not in out.upper().replace("NO SEMANTIC ERROR", "")
