"""The coned blade without lift in rotor mode against the geometrically exact beam (issue 24).

tests/fixtures/coned_no_lift.toml (5 m, 3° precone, 40 rad/s; the centrifugal load flattens it
by 4.9 % of its length) with a 1/rev cyclic pitch θ = 3° cos ψ and gravity on a shaft tilted
5°, no aero loads. The reference numbers are Exudyn 1.13.6's (ObjectBeamGeometricallyExact,
80 elements, h = 0.5 ms, 12 recorded revs; tests/peers/coned_blade_exudyn.py, case T, run on
2026-12-20): the mean and the 1/rev cosine and sine coefficients against ψ = Ω t of every
shaft load and tip output, and the spread of the 1/rev between the two halves of the record
(its uncertainty). About the undeformed blade the FMU's flap-side 1/rev was 10-200 times the
exact one (shaft.force[3] 316 N against 5.6 N); about the deflected reference each output is
within 5 % of the exact harmonic (vector difference) plus three times Exudyn's own
uncertainty, and each mean within 5 %.
"""
import math
import os
import subprocess

import numpy as np
import pytest

from conftest import CLI, ROOT, package

BLADE = os.path.join(ROOT, "tests", "fixtures", "coned_no_lift.toml")
OMEGA = 40.0
CYCLIC = math.radians(3.0)
TILT = math.radians(5.0)

# output: (mean, cos 1/rev, sin 1/rev, half-record spread of the 1/rev)
EXUDYN = {
    "shaft.force[1]": (232008.0, -8.9125, -1416.2, 3.0),
    "shaft.force[2]": (-0.742488, 1416.7, 76.522, 1.9),
    "shaft.force[3]": (-488.665, 0.11009, 5.5697, 2.8),
    "shaft.moment[1]": (-0.20727, -22.133, -1.1258, 0.32),
    "shaft.moment[2]": (4672.8, -0.032425, -20.669, 1.1),
    "shaft.moment[3]": (1.17716, 2761.9, 191.85, 4.9),
    "tip.disp[1]": (-0.00641732, 3.5066e-07, 1.1141e-06, 3.1e-06),
    "tip.disp[2]": (6.39816e-06, 0.0068777, 0.00051756, 1.7e-05),
    "tip.disp[3]": (-0.250122, 6.0236e-06, 5.4395e-05, 6.3e-05),
    "tip.rot[1]": (1.06124e-07, 0.0013937, 9.3813e-05, 4.7e-06),
    "tip.rot[2]": (0.0537613, -1.9742e-06, 9.3974e-06, 1.4e-05),
    "tip.rot[3]": (1.8672e-06, 0.0018244, 0.0001346, 4.8e-06),
}


def free_frequencies():
    """The blade's undamped frequencies about the deflected reference (Hz) and their ±1/rev
    sidebands (the cyclic pitch modulates them): the free vibration the fit must carry."""
    out = subprocess.run([CLI, "modes", BLADE, "--modes", "6"], check=True, capture_output=True, text=True).stdout
    f = [float(line.split()[1]) for line in out.splitlines() if line.strip()[:1].isdigit() and len(line.split()) > 4]
    rev = OMEGA / (2 * math.pi)
    return sorted({round(x, 6) for g in f for x in (g, abs(g - rev), g + rev) if x > 0.5 and abs(x - rev) > 0.3})


def run(fmu_path, reference, revs=40):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="coned")
    fmu.instantiate()
    fmu.setInteger([vr["hub.frame"], vr["structure.reference"]], [2, reference])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    g = [-9.81 * math.sin(TILT), 0.0, -9.81 * math.cos(TILT)]
    fmu.setReal([vr[f"rotor.gravity[{k}]"] for k in (1, 2, 3)], g)
    rotor = [vr[n] for n in ("rotor.speed", "rotor.azimuth", "rotor.pitch", "rotor.pitch_rate", "rotor.pitch_acc")]

    def pitch(t):
        psi = OMEGA * t
        c, s = math.cos(psi), math.sin(psi)
        w = OMEGA
        return [CYCLIC * c, -CYCLIC * w * s, -CYCLIC * w * w * c, CYCLIC * w ** 3 * s, CYCLIC * w ** 4 * c]

    def set_inputs(t):
        d = pitch(t)
        fmu.setReal(rotor, [OMEGA, OMEGA * t, d[0], d[1], d[2]])
        return d

    set_inputs(0.0)
    fmu.exitInitializationMode()
    names = list(EXUDYN)
    outs = [vr[n] for n in names]
    h = 1e-3
    steps = int(round(revs * 2 * math.pi / OMEGA / h))
    t_all, y_all = [], []
    for n in range(steps):
        t = n * h
        d = set_inputs(t)
        # the azimuth, pitch, rate and acceleration over the step: their derivatives
        fmu.setRealInputDerivatives([rotor[1], rotor[2], rotor[3], rotor[4]], [1] * 4, [OMEGA, d[1], d[2], d[3]])
        fmu.setRealInputDerivatives([rotor[2], rotor[3], rotor[4]], [2] * 3, [d[2], d[3], d[4]])
        t_all.append(t)
        y_all.append(fmu.getReal(outs))
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    fmu.terminate()
    fmu.freeInstance()
    return names, np.array(t_all), np.array(y_all)


def harmonics(t, y, free):
    """Least squares of mean + 1..3/rev + the free vibration at `free` (Hz): mean, cos1, sin1."""
    psi = OMEGA * t
    cols = [np.ones_like(t)]
    for k in (1, 2, 3):
        cols += [np.cos(k * psi), np.sin(k * psi)]
    for f in free:
        w = 2 * math.pi * f
        cols += [np.cos(w * t), np.sin(w * t)]
    a = np.stack(cols, axis=1)
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    return coef[0], coef[1], coef[2]


@pytest.fixture(scope="module")
def coned_fmu(tmp_path_factory):
    return package(tmp_path_factory.mktemp("coned"), BLADE, stations=10)


def compare(coned_fmu, reference):
    names, t, y = run(coned_fmu, reference)
    keep = t >= 4 * 2 * math.pi / OMEGA
    free = free_frequencies()
    rows = []
    for j, name in enumerate(names):
        mean, c, s = harmonics(t[keep], y[keep, j], free)
        m_e, c_e, s_e, u_e = EXUDYN[name]
        h_f, h_e = complex(c, -s), complex(c_e, -s_e)
        rows.append((name, mean, m_e, abs(h_f), abs(h_e), abs(h_f - h_e), 0.05 * abs(h_e) + 3 * u_e))
        print(f"{name}: mean {mean:.6g} (Exudyn {m_e:.6g}), |1/rev| {abs(h_f):.4g} ({abs(h_e):.4g}), "
              f"|ΔH| {abs(h_f - h_e):.3g} (allowed {0.05 * abs(h_e) + 3 * u_e:.3g})")
    return rows


def test_deflected_reference_matches_the_geometrically_exact_beam(coned_fmu):
    for name, mean, m_e, hf, he, dh, allowed in compare(coned_fmu, 1):
        scale = max(abs(m_e), he)
        assert abs(mean - m_e) <= 0.05 * scale, f"{name}: mean {mean} vs Exudyn {m_e}"
        assert dh <= allowed, f"{name}: 1/rev |H_FMU − H_Exudyn| = {dh:.3g} (|H_Exudyn| {he:.3g}, allowed {allowed:.3g})"


def test_undeformed_reference_is_the_one_that_fails(coned_fmu):
    # the same comparison can fail: about the undeformed blade the flap-side 1/rev is far off
    rows = {r[0]: r for r in compare(coned_fmu, 2)}
    for name in ("shaft.force[3]", "shaft.moment[1]", "shaft.moment[2]", "tip.disp[3]", "tip.rot[2]"):
        _, _, _, hf, he, dh, allowed = rows[name]
        assert dh > 5 * allowed, f"{name}: the undeformed reference should miss ({dh:.3g} vs allowed {allowed:.3g})"
