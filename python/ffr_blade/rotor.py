"""A rotor master: N instances of the blade FMU at azimuth offsets on a hub with its own
dynamics (shaft rotation, in-plane hub translation), coupled two ways through fmpy.

The hub equations, in the non-rotating hub frame H (z up the shaft), unknowns the shaft's
angular acceleration and the hub centre's in-plane acceleration a = (dΩ/dt, d²x/dt², d²y/dt²):

    J_h dΩ/dt = Q(t, Ω) + Σ_b shaft.moment_b[3]
    M_h d²x/dt² + C_h dx/dt + K_h x = Σ_b (R_z(ψ_b) shaft.force_b)_x    (and y)

shaft.force/moment being what blade b exerts on the hub, in its rotating shaft frame. Three
ways to close the loop at each communication point t_{n+1} (docs/fmu.md, "Two-way
coupling"; the hub's own velocities and positions by the trapezoidal rule, so the hub is
implicit in its own terms whichever the route):

- "augmented" (explicit, mass-augmented): the blade loads are affine in the accelerations,
  [F; M]_S = [F; M]_free − M_S [a_S; α_S] (shaft.force_free/moment_free and shaft.mass_*),
  so the hub equations with the blades' interface mass added are one linear solve: stable
  at any hub inertia the FMU's outputs allow (README);
- "newton" (loop-solving): the same loop solved by Newton on the hub residual with the
  Jacobian from fmi2GetDirectionalDerivative (one iteration converges: the loop is linear);
- "iterated" (implicit co-simulation): each step redone from the blades' saved states
  (fmi2GetFMUstate/SetFMUstate) until the hub equations hold at its end, Newton with the
  step's Jacobian by differences: the only route stable at any hub inertia, since the
  blade's stiff modes (ω h ≫ 1) follow an acceleration input within the step and so act on
  the hub as inertia one step late in the other routes (docs/fmu.md, "Two-way coupling");
- "explicit" (plain Gauss–Seidel, for comparison): the loads read with the last
  accelerations, not solved with them; unstable for light hubs.

The inputs are interpolated over each step through fmi2SetRealInputDerivatives (azimuth to
second order, speed and the accelerations to first order, the accelerations' rate
extrapolated from the last two points).
"""
from __future__ import annotations

import math
import os
import shutil
import tempfile
from dataclasses import dataclass
from typing import Callable, List, Optional, Union

import numpy as np

Torque = Union[float, Callable[[float, float], float]]
COUPLINGS = ("augmented", "newton", "iterated", "explicit")


@dataclass
class Hub:
    """The hub a rotor's blades sit on.

    inertia: J_h, shaft, hub and drive train about the rotor axis, without the blades (kg·m²).
    torque: the applied shaft torque Q (N·m), a number or a function of (t, Ω).
    governor: (gain, speed): Q += −gain (Ω − speed), a proportional governor (N·m·s/rad, rad/s).
    mass: M_h, the hub's in-plane translating mass without the blades (kg); None keeps the hub
    centre fixed. stiffness, damping: isotropic in-plane springs K_h (N/m) and dampers C_h (N·s/m).
    """

    inertia: float
    torque: Torque = 0.0
    governor: Optional[tuple] = None
    mass: Optional[float] = None
    stiffness: float = 0.0
    damping: float = 0.0

    def applied_torque(self, t: float, speed: float) -> float:
        q = self.torque(t, speed) if callable(self.torque) else float(self.torque)
        if self.governor is not None:
            gain, target = self.governor
            q -= gain * (speed - target)
        return q


@dataclass
class RotorResult:
    """Time histories of a rotor run (SI units; hub loads in the non-rotating hub frame H)."""

    time: np.ndarray
    azimuth: np.ndarray
    speed: np.ndarray
    speed_dot: np.ndarray
    hub_position: np.ndarray  # (n, 2)
    hub_acceleration: np.ndarray  # (n, 2)
    hub_force: np.ndarray  # (n, 3), Σ_b R_z(ψ_b) shaft.force_b
    hub_moment: np.ndarray  # (n, 3)
    iterations: np.ndarray

    def plot(self, path: Union[str, os.PathLike], title: str = "rotor on a moving hub") -> None:
        """Hub motion and hub loads against time, to an image file (matplotlib)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(4, 1, sharex=True, figsize=(8, 9))
        ax[0].plot(self.time, self.speed)
        ax[0].set_ylabel("Ω (rad/s)")
        ax[1].plot(self.time, 1e3 * self.hub_position[:, 0], label="x")
        ax[1].plot(self.time, 1e3 * self.hub_position[:, 1], label="y")
        ax[1].set_ylabel("hub (mm)")
        ax[1].legend(loc="upper right")
        for k, n in enumerate("xyz"):
            ax[2].plot(self.time, self.hub_force[:, k], label=n)
        ax[2].set_ylabel("hub force (N)")
        ax[2].legend(loc="upper right")
        ax[3].plot(self.time, self.hub_moment[:, 2])
        ax[3].set_ylabel("shaft moment z (N·m)")
        ax[3].set_xlabel("t (s)")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)


def _trapezoid(psi, speed, x, v, a_n, a, h):
    """The hub a step h on by the trapezoidal rule from accelerations a_n to a = (Ω̇, ẍ, ÿ):
    azimuth, speed, in-plane position and velocity."""
    return (psi + h * speed + 0.25 * h * h * (a_n[0] + a[0]), speed + 0.5 * h * (a_n[0] + a[0]),
            x + h * v + 0.25 * h * h * (a_n[1:] + a[1:]), v + 0.5 * h * (a_n[1:] + a[1:]))


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class Rotor:
    """N blade FMUs on one hub (see the module documentation).

    fmu: path of the blade FMU. blades: N, at azimuths ψ + 2π b / N. hub: the [Hub].
    speed: Ω at t = 0 (default: the FMU's blade's nominal speed is not known here, so give it).
    step: the communication step (s). coupling: "augmented", "newton" or "explicit".
    parameters: FMU parameters by name (e.g. {"solver.h_max": 5e-4}); hub.frame = 2 always.
    pitch: a function (t, ψ_b) -> (θ, dθ/dt, d²θ/dt²), blade pitch on top of the file's.
    """

    def __init__(self, fmu: Union[str, os.PathLike], blades: int, hub: Hub, speed: float, step: float = 1e-3,
                 coupling: str = "augmented", parameters: Optional[dict] = None,
                 pitch: Optional[Callable[[float, float], tuple]] = None):
        if coupling not in COUPLINGS:
            raise ValueError(f"coupling = {coupling!r}: one of {', '.join(COUPLINGS)}")
        if blades < 1:
            raise ValueError("blades must be at least 1")
        self.fmu, self.n, self.hub, self.speed0, self.h = str(fmu), int(blades), hub, float(speed), float(step)
        self.coupling, self.parameters, self.pitch = coupling, dict(parameters or {}), pitch

    def run(self, duration: float, hub_velocity=(0.0, 0.0)) -> RotorResult:
        """Runs from t = 0 (blades in their steady state at Ω = speed, the hub centre at rest at
        its springs' origin or moving in-plane at `hub_velocity`, m/s) for `duration` seconds."""
        self._v0 = np.array(hub_velocity, dtype=float)
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        md = read_model_description(self.fmu)
        vr = {v.name: v.valueReference for v in md.modelVariables}
        vec = lambda name: [vr[f"{name}[{k}]"] for k in (1, 2, 3)]  # noqa: E731
        v_in = dict(azimuth=vr["rotor.azimuth"], speed=vr["rotor.speed"], speed_dot=vr["rotor.speed_dot"],
                    pitch=vr["rotor.pitch"], pitch_rate=vr["rotor.pitch_rate"], pitch_acc=vr["rotor.pitch_acc"])
        v_hub_acc = vec("rotor.hub_acc")
        v_load = vec("shaft.force") + vec("shaft.moment")
        v_free, v_mass = [], []
        if self.coupling == "augmented":
            v_free = vec("shaft.force_free") + vec("shaft.moment_free")
            v_mass = [vr[f"shaft.mass_{b}[{k}]"] for b in ("tt", "tr", "rt", "rr") for k in range(1, 10)]
        unzip = extract(self.fmu, tempfile.mkdtemp(prefix="ffr-rotor-"))
        slaves: List = []
        try:
            for b in range(self.n):
                s = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier,
                              instanceName=f"blade{b + 1}")
                s.instantiate()
                s.setupExperiment(startTime=0.0)
                s._ffr_step = self.h
                s.setInteger([vr["hub.frame"]], [2])
                for name, value in self.parameters.items():
                    v = md.modelVariables[[x.name for x in md.modelVariables].index(name)]
                    if v.type == "Real":
                        s.setReal([v.valueReference], [float(value)])
                    elif v.type == "Boolean":
                        s.setBoolean([v.valueReference], [bool(value)])
                    else:
                        s.setInteger([v.valueReference], [int(value)])
                slaves.append(s)
            return self._run(slaves, duration, v_in, v_hub_acc, v_load, v_free, v_mass, self._v0)
        finally:
            for s in slaves:
                try:
                    s.terminate()
                except Exception:
                    pass
                s.freeInstance()
            shutil.rmtree(unzip, ignore_errors=True)

    # -- one run -----------------------------------------------------------------------------

    def _run(self, slaves, duration, v_in, v_hub_acc, v_load, v_free, v_mass, v0) -> RotorResult:
        n, h, hub = self.n, self.h, self.hub
        moves = hub.mass is not None
        psi, speed = 0.0, self.speed0
        x = np.zeros(2)
        v = v0.copy() if moves else np.zeros(2)
        a = np.zeros(3)  # dΩ/dt, d²x/dt², d²y/dt²
        a_prev = a.copy()

        def blade_inputs(s, b, t, psi, speed, a, rates=None):
            psi_b = psi + 2.0 * math.pi * b / n
            vals = {"azimuth": psi_b, "speed": speed, "speed_dot": a[0]}
            if self.pitch is not None:
                th, thd, thdd = self.pitch(t, psi_b)
                vals.update(pitch=th, pitch_rate=thd, pitch_acc=thdd)
            s.setReal([v_in[k] for k in vals] + v_hub_acc, list(vals.values()) + [a[1], a[2], 0.0])
            if rates is not None:
                da = rates
                s.setRealInputDerivatives([v_in["azimuth"], v_in["speed"], v_in["speed_dot"]] + v_hub_acc[:2],
                                          [1, 1, 1, 1, 1], [speed, a[0], da[0], da[1], da[2]])
                s.setRealInputDerivatives([v_in["azimuth"], v_in["speed"]], [2, 2], [a[0], da[0]])
            return psi_b

        # initialisation: every blade in its steady state at Ω, the hub at rest
        for b, s in enumerate(slaves):
            s.enterInitializationMode()
            blade_inputs(s, b, 0.0, psi, speed, a)
            s.exitInitializationMode()
        a, _ = self._solve(slaves, 0.0, psi, speed, a, a, x, v, v_load, v_free, v_mass, v_in, v_hub_acc, initial=True)
        a_prev = a.copy()
        steps = int(round(duration / h))
        rec = {k: [] for k in ("t", "psi", "speed", "acc", "x", "xdd", "F", "M", "it")}

        def record(t, psi, speed, a, x, iters):
            F, M = self._hub_loads(slaves, psi, v_load)
            rec["t"].append(t)
            rec["psi"].append(psi)
            rec["speed"].append(speed)
            rec["acc"].append(a[0])
            rec["x"].append(x.copy())
            rec["xdd"].append(a[1:].copy())
            rec["F"].append(F)
            rec["M"].append(M)
            rec["it"].append(iters)

        record(0.0, psi, speed, a, x, 0)
        jac = None
        for k in range(steps):
            t = k * h
            guess = a + (a - a_prev) if k > 0 else a.copy()
            if self.coupling == "iterated":
                a_new, iters, jac = self._iterate(slaves, t, psi, speed, x, v, a, guess, jac, blade_inputs, v_load, v_in,
                                                  v_hub_acc)
            else:
                rates = (a - a_prev) / h
                for b, s in enumerate(slaves):
                    blade_inputs(s, b, t, psi, speed, a, rates)
                    self._do_step(s, b, t)
                # the hub at t_{n+1} as a function of the new accelerations (trapezoidal rule),
                # the blades' position inputs from the extrapolated accelerations
                a_new, iters = self._solve(slaves, t + h, psi, speed, a, guess, x, v, v_load, v_free, v_mass, v_in, v_hub_acc)
            a_prev, a = a, a_new
            psi, speed, x, v = _trapezoid(psi, speed, x, v, a_prev, a, h)
            # the blades see the final inputs at t_{n+1} (for the loads recorded)
            for b, s in enumerate(slaves):
                blade_inputs(s, b, t + h, psi, speed, a)
            record(t + h, psi, speed, a, x, iters)
        return RotorResult(
            time=np.array(rec["t"]), azimuth=np.array(rec["psi"]), speed=np.array(rec["speed"]),
            speed_dot=np.array(rec["acc"]), hub_position=np.array(rec["x"]), hub_acceleration=np.array(rec["xdd"]),
            hub_force=np.array(rec["F"]), hub_moment=np.array(rec["M"]), iterations=np.array(rec["it"]))

    @staticmethod
    def _do_step(s, b, t):
        try:
            s.doStep(currentCommunicationPoint=t, communicationStepSize=s._ffr_step)
        except Exception as e:  # fmpy raises on fmi2Discard / fmi2Error
            raise RuntimeError(f"blade {b + 1}: fmi2DoStep failed at t = {t:.4f} s ({e})") from e

    def _iterate(self, slaves, t, psi, speed, x, v, a_n, guess, jac, blade_inputs, v_load, v_in, v_hub_acc):
        """The "iterated" route: each step redone from the FMU states saved at t_n
        (fmi2GetFMUstate/SetFMUstate) with the accelerations ramped from a_n to a trial a_{n+1},
        Newton on the hub residual at t_{n+1} with the step's Jacobian by differences (kept while
        it converges). Returns (a_{n+1}, steps taken, Jacobian)."""
        n, h, hub = self.n, self.h, self.hub
        moves = hub.mass is not None
        dofs = 3 if moves else 1
        saved = [s.getFMUstate() for s in slaves]
        taken = 0
        scale = [1.0]

        def residual(a_end):
            nonlocal taken
            taken += 1
            for b, s in enumerate(slaves):
                s.setFMUstate(saved[b])
                blade_inputs(s, b, t, psi, speed, a_n, (a_end - a_n) / h)
                self._do_step(s, b, t)
            ps, sp, xx, vv = _trapezoid(psi, speed, x, v, a_n, a_end, h)
            for b, s in enumerate(slaves):
                blade_inputs(s, b, t + h, ps, sp, a_end)
            sizes = [0.0]
            f_h, m = self._hub_loads(slaves, ps, v_load, sizes)
            r = np.zeros(dofs)
            q = hub.applied_torque(t + h, sp)
            r[0] = hub.inertia * a_end[0] - q - m[2]
            scale[0] = 1.0 + abs(q) + sizes[0] + hub.inertia * abs(a_end[0])
            if moves:
                r[1:] = hub.mass * a_end[1:] + hub.damping * vv + hub.stiffness * xx - f_h[:2]
                scale[0] += np.max(np.abs(f_h[:2])) + hub.mass * np.max(np.abs(a_end[1:]))
            return r

        try:
            a = guess.copy()
            if not moves:
                a[1:] = 0.0
            r = residual(a)
            for it in range(8):
                if jac is None:
                    jac = np.zeros((dofs, dofs))
                    for j in range(dofs):
                        d = 1e-3 * max(1.0, abs(a[j]))
                        e = a.copy()
                        e[j] += d
                        jac[:, j] = (residual(e) - r) / d
                da = np.zeros(3)
                da[:dofs] = np.linalg.solve(jac, -r)
                a = a + da
                r_new = residual(a)
                if np.max(np.abs(r_new)) <= 1e-10 * scale[0] or np.max(np.abs(da)) <= 1e-12 * (1.0 + np.max(np.abs(a))):
                    return a, taken, jac
                if np.max(np.abs(r_new)) > 0.1 * np.max(np.abs(r)):
                    jac = None  # converging slowly: a fresh Jacobian
                r = r_new
            raise RuntimeError(f"t = {t:.4f} s: the coupled step did not converge (residual {np.max(np.abs(r)):.3e})")
        finally:
            for b, s in enumerate(slaves):
                s.freeFMUstate(saved[b])

    def _hub_loads(self, slaves, psi, v_load, sizes=None):
        """Σ_b R_z(ψ_b) [F; M]_b in H; `sizes` (a list) receives Σ_b |F_b| + |M_b| (the
        scale the sums' rounding is relative to)."""
        F, M = np.zeros(3), np.zeros(3)
        for b, s in enumerate(slaves):
            y = np.array(s.getReal(v_load))
            r = _rot_z(psi + 2.0 * math.pi * b / self.n)
            F += r @ y[:3]
            M += r @ y[3:]
            if sizes is not None:
                sizes[0] += np.abs(y).sum()
        return F, M

    def _solve(self, slaves, t1, psi, speed, a_n, guess, x_n, v_n, v_load, v_free, v_mass, v_in, v_hub_acc, initial=False):
        """The accelerations at t1 = t_n + h: hub equations with the blade loads of `coupling`.
        Returns (a, iterations)."""
        n, h, hub = self.n, self.h, self.hub
        moves = hub.mass is not None
        # the hub at t1 for accelerations a: speed, azimuth, position and velocity (trapezoid);
        # at the initial point (t1 = 0) the state itself
        step = 0.0 if initial else h
        c1, c2 = 0.5 * step, 0.25 * step * step
        # position/velocity inputs at t1 from the guess; for "explicit" the accelerations too
        ps, sp, _, _ = _trapezoid(psi, speed, x_n, v_n, a_n, guess, step)
        held = a_n if self.coupling == "explicit" else guess
        for b, s in enumerate(slaves):
            psi_b = ps + 2.0 * math.pi * b / n
            vals = [psi_b, sp, held[0]]
            s.setReal([v_in["azimuth"], v_in["speed"], v_in["speed_dot"]] + v_hub_acc, vals + [held[1], held[2], 0.0])
            if self.pitch is not None:
                th, thd, thdd = self.pitch(t1, psi_b)
                s.setReal([v_in["pitch"], v_in["pitch_rate"], v_in["pitch_acc"]], [th, thd, thdd])
        q = hub.applied_torque(t1, sp)

        def residual_parts(loads_of_blade):
            """Hub residual r(a) = A a − rhs(loads), the loads given per blade in H."""
            f_h = np.zeros(3)
            m_z = 0.0
            for b in range(n):
                f, m = loads_of_blade(b)
                f_h += f
                m_z += m[2]
            return f_h, m_z

        def hub_matrix():
            """A a: the hub's own inertia, with the trapezoidal velocity and position terms."""
            A = np.zeros((3, 3))
            A[0, 0] = hub.inertia
            if moves:
                A[1, 1] = A[2, 2] = hub.mass + c1 * hub.damping + c2 * hub.stiffness
            else:
                A[1, 1] = A[2, 2] = 1.0
            return A

        def hub_rhs(f_h, m_z):
            r = np.zeros(3)
            r[0] = q + m_z
            if moves:
                # the part of the position and velocity at t1 the new accelerations do not move
                _, _, x0, v0 = _trapezoid(psi, speed, x_n, v_n, a_n, np.zeros(3), step)
                r[1:] = f_h[:2] - hub.damping * v0 - hub.stiffness * x0
            return r

        rot = [_rot_z(ps + 2.0 * math.pi * b / n) for b in range(n)]
        A = hub_matrix()
        if self.coupling == "explicit":
            def loads(b):
                y = np.array(slaves[b].getReal(v_load))
                return rot[b] @ y[:3], rot[b] @ y[3:]
            a = np.linalg.solve(A, hub_rhs(*residual_parts(loads)))
            if not moves:
                a[1:] = 0.0
            return a, 1
        if self.coupling == "augmented":
            # [F; M]_S = free − M_S [a_S; α_S], a_S = R_bᵀ (ẍ, ÿ, 0), α_S = Ω̇ z (hub not rotating)
            f_h, m_z = np.zeros(3), 0.0
            for b, s in enumerate(slaves):
                y = np.array(s.getReal(v_free))
                mm = np.array(s.getReal(v_mass))
                ms = np.zeros((6, 6))
                for blk, (r0, c0) in enumerate([(0, 0), (0, 3), (3, 0), (3, 3)]):
                    ms[r0:r0 + 3, c0:c0 + 3] = mm[9 * blk:9 * blk + 9].reshape(3, 3)
                # the map (Ω̇, ẍ, ÿ) -> (a_S; α_S) of this blade
                G = np.zeros((6, 3))
                if moves:
                    G[0:3, 1:3] = rot[b].T[:, 0:2]
                G[5, 0] = 1.0
                L = ms @ G  # the loads' slope, shaft frame
                f_h += rot[b] @ y[:3]
                m_z += (rot[b] @ y[3:])[2]
                A[0, :] += (rot[b] @ L[3:6])[2]
                if moves:
                    A[1:3, :] += (rot[b] @ L[0:3])[0:2]
            a = np.linalg.solve(A, hub_rhs(f_h, m_z))
            if not moves:
                a[1:] = 0.0
            return a, 1
        # newton: r(a) = A a − rhs(loads(a)); loads read at a, their Jacobian by directional
        # derivatives on (speed_dot, hub_acc[1], hub_acc[2])
        a = guess.copy()
        if not moves:
            a[1:] = 0.0
        knowns = [v_in["speed_dot"]] + v_hub_acc[:2]
        for it in range(1, 6):
            f_h, m_z = np.zeros(3), 0.0
            J = np.zeros((3, 3))
            for b, s in enumerate(slaves):
                s.setReal([v_in["speed_dot"]] + v_hub_acc, [a[0], a[1], a[2], 0.0])
                y = np.array(s.getReal(v_load))
                f_h += rot[b] @ y[:3]
                m_z += (rot[b] @ y[3:])[2]
                for j in range(3 if moves else 1):
                    dy = np.array(s.getDirectionalDerivative(v_load, [knowns[j]], [1.0]))
                    # d(loads in H)/d a_j: hub_acc is given in H (the FMU turns it), speed_dot about z
                    J[0, j] += (rot[b] @ dy[3:])[2]
                    J[1:3, j] += (rot[b] @ dy[:3])[0:2]
            r = A @ a - hub_rhs(f_h, m_z)
            jac = A - J
            if not moves:
                r[1:] = 0.0
                jac[1:, :] = 0.0
                jac[1:, 1:] = np.eye(2)
            da = np.linalg.solve(jac, -r)
            a = a + da
            if np.all(np.abs(da) <= 1e-10 * (1.0 + np.abs(a))):
                return a, it
        return a, 5
