"""The README's fmpy example runs as printed, without fmpy warnings, and its radial root
force is the blade's centrifugal force Ω² ∫ m r dx, with the mass and its first moment
integrated here from the stations of src/io/default_blade.toml (mass per length linear
between stations, exact for the polyline)."""
import contextlib
import io
import os
import re
import tomllib

import numpy as np

from conftest import ROOT


def readme_example():
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    m = re.search(r"Example with fmpy.*?```python\n(.*?)```", text, re.S)
    assert m, "README: no fmpy example"
    return m.group(1)


def test_the_readme_example_runs_without_warnings(default_fmu):
    out = io.StringIO()
    scope = {}
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out):
            exec(readme_example(), scope)
    finally:
        os.chdir(cwd)
    assert "Warning" not in out.getvalue(), out.getvalue()
    r = scope["r"]
    # steady spin with a 1 kN/m lift on the outer strip: the radial pull in the shaft frame is
    # the centrifugal force Ω² Σ m (e + x cos β_p) (the lift adds none radially), to the
    # blade's small elastic stretch and deflection (0.5 %)
    blade = tomllib.load(open(os.path.join(ROOT, "src", "io", "default_blade.toml"), "rb"))
    e, beta = blade["rotor"]["hub_radius"], np.radians(blade["rotor"]["precone_deg"])
    st = blade["station"]
    x = np.array([s["x"] for s in st])
    y = np.array([s.get("y", 0.0) for s in st])
    m = np.array([s["mass"] for s in st])
    ds = np.hypot(np.diff(x), np.diff(y))
    # ∫ m and ∫ m x over the piecewise-linear mass along the polyline (exact for linear m, x)
    mass = np.sum(ds * (m[1:] + m[:-1]) / 2)
    moment = np.sum(ds * (m[:-1] * (2 * x[:-1] + x[1:]) + m[1:] * (x[:-1] + 2 * x[1:])) / 6)
    pm = blade.get("point_mass", [])
    mass += sum(p["mass"] for p in pm)
    moment += sum(p["mass"] * np.interp(p["s"], np.concatenate([[0], np.cumsum(ds)]), x) for p in pm)
    expected = 44.4**2 * (mass * e + moment * np.cos(beta))
    got = r["shaft.force[1]"][-1]
    print("shaft.force[1] = %.1f N, Ω² ∫ m r dx = %.1f N" % (got, expected))
    assert abs(got - expected) < 5e-3 * expected
