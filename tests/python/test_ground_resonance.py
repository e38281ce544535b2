"""Ground resonance without iteration (issue 21): four blade FMUs with lag hinges on a hub on
isotropic in-plane springs, coupled by ffr_blade.Rotor's mass-augmented explicit master under
fmpy, against the constant-coefficient multiblade eigenproblem of Coleman & Feingold (NACA
TR-1351; tests/python/coleman.py derives and solves it with numpy) and the Deutsch criterion.

Blade (tests/fixtures/ground_resonance.toml): uniform, m_b = 30 kg over L = 4.5 m from the hinge
at e = 0.225 m, S = m L²/2, I = m L³/3, ν_ζ = √(3e/2L) = 0.2739, elastically rigid (its first
bending mode near 1320 rad/s). Hub: M = 5 and 0.5 times the blades' total mass, springs giving
√(K_h / (M + N m_b)) = 20 rad/s. The exponents of the hub's whirl x + i y are fitted (matrix
pencil) and the one at the least-stable eigenvalue's frequency compared with its real part
(5 %), inside and outside the unstable range; the damped range's ends by the sign of the
co-simulated growth 2 % inside and outside them.

The light hub (0.5 N m_b) needs solver.rho_inf = 0.5 with 1 ms steps: at ρ∞ = 0.8 the blade's
in-plane bending mode (ω h = 1.3) rings across steps and hands its carried mass back to the
hub one step late (docs/fmu.md, "Two-way coupling").
"""
import math
import os

import numpy as np
import pytest

import coleman
from conftest import ROOT, package

pytest.importorskip("fmpy")
rotor = pytest.importorskip("ffr_blade.rotor", reason="the Python package is not installed (packaging/test.sh installs it)")

N, M_B, L, E = 4, 30.0, 4.5, 0.225
MASS = M_B / L
S = MASS * L * L / 2.0
I = MASS * L ** 3 / 3.0
NU = math.sqrt(E * S / I)
OMEGA_H = 20.0
FIXTURE = os.path.join(ROOT, "tests", "fixtures", "ground_resonance.toml")


def blade_fmu(tmp_path_factory, lag_damping=0.0):
    text = open(FIXTURE).read()
    if lag_damping:
        text = text.replace('root = "hinged"', f'root = "hinged"\nlag_hinge = {{ damping = {lag_damping!r} }}')
    d = tmp_path_factory.mktemp("gr")
    path = d / "blade.toml"
    path.write_text(text)
    return package(d, str(path))


@pytest.fixture(scope="module")
def undamped(tmp_path_factory):
    return blade_fmu(tmp_path_factory)


def hub(hub_mass, zeta_h=0.0):
    mt = hub_mass + N * M_B
    k_h = OMEGA_H ** 2 * mt
    return k_h, 2.0 * zeta_h * mt * OMEGA_H


def least_stable(speed, hub_mass, c_h=0.0, c_zeta=0.0):
    k_h, _ = hub(hub_mass)
    return coleman.eigenvalues(N, M_B, S, I, E, speed, 0.0, c_zeta, hub_mass, k_h, c_h)[0]


def whirl(fmu, speed, hub_mass, c_h=0.0, duration=2.0, rho_inf=None):
    """The hub centre's in-plane motion z = x + i y (every 1 ms) after a push of 1 cm/s."""
    k_h, _ = hub(hub_mass)
    h = rotor.Hub(inertia=1e12, mass=hub_mass, stiffness=k_h, damping=c_h)
    params = {} if rho_inf is None else {"solver.rho_inf": rho_inf}
    r = rotor.Rotor(fmu, blades=N, hub=h, speed=speed, step=1e-3, coupling="augmented", parameters=params)
    res = r.run(duration, hub_velocity=(0.01, 0.0))
    return res.time, res.hub_position[:, 0] + 1j * res.hub_position[:, 1]


def poles(t, z, order=4, start=0.5, every=5):
    """The exponents λ of z(t) ≈ Σ c_k exp(λ_k t), k ≤ order, by the matrix pencil method
    (Hua & Sarkar 1990) on the samples from `start` on: z of the linear hub–blade system holds
    the 4 roots of the complex multiblade form (its other motions do not reach the hub)."""
    sel = t >= start
    y, dt = z[sel][::every], (t[1] - t[0]) * every
    n = len(y)
    m = n // 2
    hankel = np.array([y[i:i + m + 1] for i in range(n - m)])
    _, _, vh = np.linalg.svd(hankel, full_matrices=False)
    v = vh[:order].conj().T
    return np.log(np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:]).astype(complex)) / dt


def growth(fmu, speed, hub_mass, c_h=0.0, c_zeta=0.0, duration=2.0, rho_inf=None):
    """The co-simulated real part of the mode the multiblade eigenproblem calls least stable
    (identified by its frequency: the pole nearest to it), and that eigenvalue."""
    want = least_stable(speed, hub_mass, c_h, c_zeta)
    t, z = whirl(fmu, speed, hub_mass, c_h, duration, rho_inf)
    p = poles(t, z)
    near = p[np.argmin(np.minimum(np.abs(p - want), np.abs(p - np.conj(want))))]
    return near.real, want.real


def test_the_multiblade_eigenproblem_is_the_coleman_quartic():
    # the two forms of the same eigenproblem agree, and the classic case's numbers hold
    for hub_mass in [5 * N * M_B, 0.5 * N * M_B]:
        k_h, c_h = hub(hub_mass, 0.1)
        for speed in [12.0, 28.7, 40.0]:
            lam = coleman.eigenvalues(N, M_B, S, I, E, speed, 0.0, 300.0, hub_mass, k_h, c_h)
            q = coleman.quartic_roots(N, M_B, S, I, E, speed, 0.0, 300.0, hub_mass, k_h, c_h)
            both = np.concatenate([q, np.conj(q)])
            for x in lam:
                assert np.min(np.abs(both - x)) < 1e-8 * (1.0 + abs(x))
    assert abs(NU - 0.27386) < 1e-4


@pytest.mark.parametrize("hub_mass, speed, rho_inf", [(5 * N * M_B, 28.73, None), (0.5 * N * M_B, 32.6, 0.5), (0.5 * N * M_B, 20.0, 0.5)])
def test_the_growth_rate_inside_the_unstable_range(undamped, hub_mass, speed, rho_inf):
    got, want = growth(undamped, speed, hub_mass, rho_inf=rho_inf)
    print(f"hub {hub_mass:.0f} kg, Ω = {speed}: Coleman Re λ = {want:.4f} 1/s, co-simulated {got:.4f} 1/s ({got / want - 1:+.2%})")
    assert want > 1.0
    assert abs(got - want) < 0.05 * want


def unstable_range(hub_mass, c_h=0.0, c_zeta=0.0):
    grid = np.linspace(5.0, 70.0, 1301)
    re = np.array([least_stable(w, hub_mass, c_h, c_zeta).real for w in grid])
    inside = np.where(re > 1e-9)[0]
    lo, hi = grid[inside[0]], grid[inside[-1]]

    def crossing(a, b):
        fa = least_stable(a, hub_mass, c_h, c_zeta).real
        for _ in range(60):
            m = 0.5 * (a + b)
            fm = least_stable(m, hub_mass, c_h, c_zeta).real
            if (fm > 1e-9) == (fa > 1e-9):
                a, fa = m, fm
            else:
                b = m
        return 0.5 * (a + b)

    return crossing(lo - 0.05, lo), crossing(hi, hi + 0.05)


def test_the_unstable_range_with_dampers(tmp_path_factory):
    # heavy hub with a lag damper and hub dampers: the eigenvalues put the range's ends where the
    # least-stable real part crosses zero; the co-simulation grows 2 % inside and decays 2 % outside
    hub_mass, c_zeta = 5 * N * M_B, 1500.0
    _, c_h = hub(hub_mass, 0.02)
    fmu = blade_fmu(tmp_path_factory, lag_damping=c_zeta)
    lo, hi = unstable_range(hub_mass, c_h, c_zeta)
    print(f"unstable range with dampers: {lo:.3f} … {hi:.3f} rad/s")
    assert 12.0 < lo < hi < 45.0
    for speed, unstable in [(10.0, False), (lo * 0.98, False), (lo * 1.02, True), (28.7, True), (hi * 0.98, True), (hi * 1.02, False), (50.0, False)]:
        got, want = growth(fmu, speed, hub_mass, c_h, c_zeta, duration=3.0)
        print(f"Ω = {speed:.3f}: Coleman Re λ = {want:+.4f}, co-simulated {got:+.4f}")
        assert (want > 0) == unstable
        assert (got > 0) == unstable, f"Ω = {speed:.3f}: co-simulated growth {got:+.4f}, Coleman {want:+.4f}"
        assert abs(got - want) < 0.05 * abs(want), f"Ω = {speed:.3f}: co-simulated growth {got:+.4f}, Coleman {want:+.4f}"


def test_the_deutsch_criterion(tmp_path_factory):
    # at the crossing Ω_c (1 − ν_ζ) = ω_h, K_ζ = 0: stable iff C_h C_ζ > N S² ω_h² (1 − ν_ζ) / (2 ν_ζ)
    hub_mass = 5 * N * M_B
    _, c_h = hub(hub_mass, 0.3)
    speed = OMEGA_H / (1.0 - NU)
    threshold = N * S * S * OMEGA_H ** 2 * (1.0 - NU) / (2.0 * NU) / c_h
    for factor, stable in [(1.5, True), (0.5, False)]:
        c_zeta = factor * threshold
        fmu = blade_fmu(tmp_path_factory, lag_damping=c_zeta)
        got, want = growth(fmu, speed, hub_mass, c_h, c_zeta, duration=3.0)
        print(f"C_ζ = {factor} × Deutsch ({c_zeta:.1f} N·m·s/rad): Coleman Re λ = {want:+.4f}, co-simulated {got:+.4f}")
        assert (want < 0) == stable
        assert (got < 0) == stable
        assert abs(got - want) < 0.05 * abs(want)
