"""Two-way coupling through a real importer (issue 21): ffr_blade.Rotor drives N instances of
the blade FMU under fmpy on a hub with its own dynamics.

Free shaft: N = 4 blades on a shaft of inertia J_h under a torque ramped smoothly (1 − cos over
T) to Q₀ from the nominal speed. Closed form, angular momentum of the rigid rotor:
ΔΩ(t) = ∫₀ᵗ Q dt / (J_h + N I_b), I_b the blade's rigid inertia about the shaft from the blade
file (uniform: I_b = m [(e + L cos β)³ − e³] / (3 cos β)). Checked from 0.5 s to 1 s, once the
ramp's small transient has decayed, to 0.5 % of ΔΩ, for J_h from 0.01 to 10 N I_b at 1 ms, with
the mass-augmented explicit master and with the loop-solving (Newton, directional derivative)
master.
"""
import math
import os

import numpy as np
import pytest

from conftest import ROOT, package

pytest.importorskip("fmpy")
rotor = pytest.importorskip("ffr_blade.rotor", reason="the Python package is not installed (packaging/test.sh installs it)")

N = 4
# tests/fixtures/free_shaft.toml
M, L, E, BETA = 8.0, 4.5, 0.3, math.radians(2.0)
I_B = M * ((E + L * math.cos(BETA)) ** 3 - E ** 3) / (3.0 * math.cos(BETA))
RAMP = 0.3


@pytest.fixture(scope="module")
def shaft_fmu(tmp_path_factory):
    return package(tmp_path_factory.mktemp("shaft"), os.path.join(ROOT, "tests", "fixtures", "free_shaft.toml"))


def torque(q0):
    return lambda t, _speed: q0 * (0.5 * (1.0 - math.cos(math.pi * t / RAMP)) if t < RAMP else 1.0)


def delta_speed(t, q0, j_total):
    # ∫ Q dt: ½ (t − T/π sin(π t/T)) q0 on the ramp, then q0 (t − T/2)
    w = np.where(t < RAMP, 0.5 * (t - RAMP / math.pi * np.sin(math.pi * t / RAMP)), t - 0.5 * RAMP)
    return q0 * w / j_total


def free_shaft(fmu, ratio, coupling, step=1e-3, duration=1.0):
    j_h = ratio * N * I_B
    j_total = j_h + N * I_B
    q0 = 2.0 * j_total / (duration - 0.5 * RAMP)  # ΔΩ(1 s) = 2 rad/s
    hub = rotor.Hub(inertia=j_h, torque=torque(q0))
    r = rotor.Rotor(fmu, blades=N, hub=hub, speed=40.0, step=step, coupling=coupling).run(duration)
    want = delta_speed(r.time, q0, j_total)
    late = r.time >= 0.5
    err = np.max(np.abs(r.speed[late] - 40.0 - want[late]) / want[late])
    return r, err


@pytest.mark.parametrize("coupling", ["augmented", "newton"])
@pytest.mark.parametrize("ratio", [0.01, 0.1, 1.0, 10.0])
def test_a_free_shaft_speeds_up_as_the_angular_momentum_says(shaft_fmu, ratio, coupling):
    r, err = free_shaft(shaft_fmu, ratio, coupling)
    assert np.all(np.isfinite(r.speed))
    print(f"J_h/(N I_b) = {ratio}, {coupling}: max |ΔΩ − closed form| / ΔΩ over [0.5, 1] s = {err:.2e}; "
          f"iterations {r.iterations.max()}")
    assert err < 5e-3, f"J_h/(N I_b) = {ratio}, {coupling}: {err:.2e} of ΔΩ off the angular-momentum closed form"
    if coupling == "newton":
        # the loop is linear in the accelerations: one Newton step solves it, the second confirms
        assert r.iterations.max() <= 2


@pytest.mark.parametrize("ratio", [0.001, 1.0])
def test_the_iterated_master_holds_below_the_explicit_envelope(shaft_fmu, ratio):
    # redoing each step from the saved FMU states until the hub equations hold at its end:
    # stable at any hub inertia (here a tenth of the explicit route's lower end)
    r, err = free_shaft(shaft_fmu, ratio, "iterated")
    print(f"J_h/(N I_b) = {ratio}, iterated: {err:.2e} of ΔΩ; steps per step {r.iterations.mean():.2f}")
    assert err < 5e-3
    assert r.iterations.mean() < 3.5, "the step's Jacobian is kept while Newton converges"


def test_the_rotor_plot(shaft_fmu, tmp_path):
    r, _ = free_shaft(shaft_fmu, 1.0, "augmented", duration=0.6)
    out = tmp_path / "rotor.png"
    r.plot(out)
    assert out.stat().st_size > 10_000
