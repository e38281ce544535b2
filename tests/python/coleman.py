"""Ground resonance of N ≥ 3 articulated blades on a hub on isotropic in-plane springs, in
multiblade coordinates (Coleman & Feingold, NACA TR-1351): constant coefficients, derived here
from the blades' hinge equations and the hub's, solved with numpy. Written for ffr-blade's tests.

Blade k at azimuth ψ_k = Ω t + 2π k / N lags by ζ_k about a hinge at e from the shaft (positive
with the rotation); about the hinge its mass m_b, first moment S and inertia I, a spring K_ζ and
a damper C_ζ. Linearised hinge moment (the hub's acceleration seen along the blade's in-plane
normal, the centrifugal restoring moment e S Ω² ζ):

    I ζ̈_k + C_ζ ζ̇_k + (K_ζ + e S Ω²) ζ_k + S (ÿ cos ψ_k − ẍ sin ψ_k) = 0

and the hub, mass M without the blades, springs K_h, dampers C_h:

    (M + N m_b) ẍ + C_h ẋ + K_h x = S Σ_k d²/dt² (ζ_k sin ψ_k),   ÿ likewise with −cos ψ_k.

With ζ_1c = (2/N) Σ ζ_k cos ψ_k and ζ_1s = (2/N) Σ ζ_k sin ψ_k the hub couples to the cyclic
lag alone, with constant coefficients (state [x, y, ζ_1c, ζ_1s] and their rates).
"""
import numpy as np


def multiblade_matrix(n, m_b, s, i, e, speed, k_zeta, c_zeta, hub_mass, k_h, c_h):
    """The 8 × 8 first-order system matrix A (q̇ = A q, q = [x, y, ζ_1c, ζ_1s, ẋ, ẏ, ζ̇_1c, ζ̇_1s])."""
    w = speed
    mt = hub_mass + n * m_b
    kbar = k_zeta + e * s * w * w
    # second-order form M q̈ + C q̇ + K q = 0 in (x, y, ζc, ζs); from
    #   Σ_k ζ_k sin ψ_k = (N/2) ζ_1s,  Σ_k ζ_k cos ψ_k = (N/2) ζ_1c, and the transforms of the
    #   hinge equations multiplied by (2/N) cos ψ_k, (2/N) sin ψ_k and summed:
    #   ζ_k = ζ_1c cos ψ_k + ζ_1s sin ψ_k (+ collective and differential parts, uncoupled)
    M = np.array([
        [mt, 0.0, 0.0, -0.5 * n * s],
        [0.0, mt, 0.5 * n * s, 0.0],
        [0.0, s, i, 0.0],
        [-s, 0.0, 0.0, i],
    ])
    C = np.array([
        [c_h, 0.0, 0.0, 0.0],
        [0.0, c_h, 0.0, 0.0],
        [0.0, 0.0, c_zeta, 2.0 * i * w],
        [0.0, 0.0, -2.0 * i * w, c_zeta],
    ])
    K = np.array([
        [k_h, 0.0, 0.0, 0.0],
        [0.0, k_h, 0.0, 0.0],
        [0.0, 0.0, kbar - i * w * w, c_zeta * w],
        [0.0, 0.0, -c_zeta * w, kbar - i * w * w],
    ])
    minv = np.linalg.inv(M)
    return np.block([[np.zeros((4, 4)), np.eye(4)], [-minv @ K, -minv @ C]])


def eigenvalues(*args):
    """The 8 eigenvalues, least stable first."""
    lam = np.linalg.eigvals(multiblade_matrix(*args))
    return lam[np.argsort(-lam.real)]


def quartic_roots(n, m_b, s, i, e, speed, k_zeta, c_zeta, hub_mass, k_h, c_h):
    """The same from the complex form z = x + i y, p = ζ_1s − i ζ_1c:
    (M_t λ² + C_h λ + K_h)(I (λ − iΩ)² + C_ζ (λ − iΩ) + K̄) = (N/2) S² λ⁴ (4 roots; with their
    conjugates the 8 eigenvalues)."""
    w, mt = speed, hub_mass + n * m_b
    kbar = k_zeta + e * s * w * w
    hub = np.array([mt, c_h, k_h], dtype=complex)
    # I (λ − iΩ)² + C (λ − iΩ) + K̄ in powers of λ
    lag = np.array([i, -2j * i * w + c_zeta, -i * w * w - 1j * c_zeta * w + kbar])
    poly = np.polymul(hub, lag)
    poly[0] -= 0.5 * n * s * s
    return np.roots(poly)
