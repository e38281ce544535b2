"""The shipped closed-loop example (examples/hover_trim.py): the blade FMU in rotor mode with
quasi-steady strip theory and uniform momentum inflow, trimmed to a thrust. Expected values
from momentum theory and the profile-power integral, closed forms independent of the blade
model: in a steady hover the shaft power equals T v_i + N_b ∫ ½ ρ c c_d0 |w|³ dr, with
v_i = √(T / 2ρA) and |w|² = (Ωr)² + v_i², whatever the structure does."""
import importlib.util
import os

import numpy as np

from conftest import package, ROOT


def example():
    spec = importlib.util.spec_from_file_location("hover_trim", os.path.join(ROOT, "examples", "hover_trim.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def test_hover_trim_meets_the_thrust_and_momentum_theory(tmp_path):
    # tests/fixtures/fmu_uniform.toml: a straight untwisted blade (L = 5 m, hub radius 0.5 m),
    # so the sections see the full rotational speed; 20 stations
    fmu = package(tmp_path, os.path.join(ROOT, "tests", "fixtures", "fmu_uniform.toml"), stations=20)
    nb, rho, c, cd0, w, e, R, T = 4, 1.225, 0.25, 0.01, 40.0, 0.5, 5.5, 10e3
    h = example().run(fmu, thrust=T, blades=nb, chord=c, radius=R, speed=w, rho=rho, cd0=cd0, duration=6.0)
    last = slice(-500, None)  # the last second
    thrust, power = h["thrust"][last].mean(), h["shaft_power"][last].mean()
    vi = np.sqrt(T / (2 * rho * np.pi * R**2))
    r = np.linspace(e, R, 20001)
    f = ((w * r) ** 2 + vi**2) ** 1.5
    p0 = nb * 0.5 * rho * c * cd0 * np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(r))
    print("thrust %.2f N (target %.0f); shaft power %.1f W, T v_i + P0 = %.1f + %.1f = %.1f W" % (thrust, T, power, T * vi, p0, T * vi + p0))
    assert abs(thrust - T) < 1e-3 * T
    assert abs(power - (T * vi + p0)) < 5e-3 * (T * vi + p0)
    # the rigid-blade collective of blade-element theory with the same inflow, beside the
    # trimmed one: the loop needs more, by about the nose-down elastic twist (propeller moment)
    rigid = (T / (nb * 0.5 * rho * c * 2 * np.pi * w**2) + vi / w * (R**2 - e**2) / 2) / ((R**3 - e**3) / 3)
    print("collective %.5f rad, rigid blade-element value %.5f rad, outer-station elastic twist %.5f rad" % (h["collective"][-1], rigid, h["tip_twist"][last].mean()))
    assert h["tip_twist"][last].mean() < 0 < h["collective"][-1] - rigid


def test_the_example_runs_as_a_script_on_the_default_fmu(default_fmu, tmp_path):
    import subprocess
    import sys
    png = tmp_path / "hover.png"
    out = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "hover_trim.py"), "--fmu", default_fmu, "--duration", "3", "--plot", str(png)], capture_output=True, text=True, check=True)
    assert "trimmed" in out.stdout and png.stat().st_size > 10000
