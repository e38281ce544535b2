"""ffr-blade for Python: helicopter rotor blades as floating-frame FE beams.

    import ffr_blade, numpy as np
    blade = ffr_blade.Blade.load("blade.toml")        # TOML or a BModes .bmi deck
    m = blade.modes(rpm=424, n=8)                        # frequencies, damping, labels, shapes
    c = ffr_blade.campbell(blade, rpm=np.linspace(0, 500, 11))
    r = ffr_blade.simulate(blade, time=np.arange(0, 1, 1e-3), inputs={"rotor.speed": 44.4},
                           parameters={"hub.frame": 2})
    r = ffr_blade.simulate_rotor(blade, time=np.arange(0, 1, 1e-3), speed=44.4,
                                 pitch=0.03 * np.cos(44.4 * np.arange(0, 1, 1e-3)))

Units are SI (m, kg, s, N, rad, rad/s) except the `rpm` arguments. The computations are
the library's own (the same code as the `ffr-blade` command line and the FMU), run with the
GIL released.
"""
from __future__ import annotations

import os
from typing import Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from . import _ffr_blade
from ._ffr_blade import BladeError, SimulationError

__all__ = ["Blade", "BladeError", "SimulationError", "campbell", "lift_loads", "simulate", "simulate_rotor", "sweep"]

def _rad_per_s(rpm):
    # rpm · π / 30 in this order, as the command line computes it (bit for bit)
    return rpm * np.pi / 30.0


def _speed(blade: "Blade", rpm: Optional[float]) -> float:
    return blade.nominal_speed if rpm is None else _rad_per_s(float(rpm))


class Blade:
    """A blade: its data and the file it came from.

    `Blade.load(path)` reads a TOML blade file (docs/blade-format.md) or a BModes `.bmi` deck;
    a file that is not a valid blade raises `BladeError` with `.file`, `.line`, `.field` of
    the first problem and `.problems` (every problem as (file, line, message)).
    `Blade.default()` is the embedded default blade.
    """

    def __init__(self, inner: _ffr_blade.Blade):
        self._b = inner

    @staticmethod
    def load(path: Union[str, os.PathLike]) -> "Blade":
        return Blade(_ffr_blade.Blade.load(os.fspath(path)))

    @staticmethod
    def default() -> "Blade":
        return Blade(_ffr_blade.Blade.default())

    name = property(lambda self: self._b.name, doc="the blade file's name")
    path = property(lambda self: self._b.path, doc="the file it was read from (None: embedded)")
    warnings = property(lambda self: self._b.warnings, doc="what the file accepts but a user should be told")
    nominal_speed = property(lambda self: self._b.nominal_speed, doc="nominal rotor speed (rad/s)")
    hub_radius = property(lambda self: self._b.hub_radius, doc="root distance from the rotor axis (m)")
    precone = property(lambda self: self._b.precone, doc="precone (rad)")
    pitch = property(lambda self: self._b.pitch, doc="pitch built into the geometry (rad)")
    aero_stations = property(lambda self: self._b.aero_stations, doc="number of aero stations")

    def __repr__(self) -> str:
        return repr(self._b)

    def modes(self, rpm: Optional[float] = None, n: int = 10, inertial_loads: str = "complemented",
              geometric_stiffness: str = "full", elements: Optional[int] = None,
              reference: str = "deflected") -> dict:
        """The first `n` modes at rotor speed `rpm` (default: the blade's nominal speed),
        linearised about `reference`: "deflected" (the steady deflected shape under the
        centrifugal load, solved geometrically nonlinear; the default) or "undeformed".

        Returns a dict of numpy arrays: `frequency_hz` (damped, Hz), `natural_hz`,
        `damping_ratio`, `labels` (list of "flap 1", "torsion 1", ...), `fractions` (n x 4:
        flap, lag, torsion, axial kinetic-energy shares), `shapes` (n x nodes x 6, complex:
        ux, uy, uz, θx, θy, θz at each node, root frame, largest entry 1), `node_position`
        (nodes x 3, m) and `speed` (rad/s). `inertial_loads`: "complemented" or
        "translational"; `geometric_stiffness`: "full" or "axial"; `elements`: override the
        blade file's element count.
        """
        return self._b._modes(_speed(self, rpm), int(n), inertial_loads, geometric_stiffness, elements, reference)

    def package_fmu(self, path: Union[str, os.PathLike], stations: Optional[int] = None,
                    binary: Optional[Union[str, os.PathLike]] = None) -> str:
        """Writes the FMI 2.0 co-simulation FMU of this blade (`stations` aero stations at the
        centres of equal strips; default: the file's layout) and returns its GUID. `binary`:
        the FMU's shared library (default: the one shipped in this package, or
        target/release/libffr_blade.so of the source tree)."""
        return self._b._package_fmu(os.fspath(path), stations, os.fspath(binary or _fmu_binary()))


def _fmu_binary() -> str:
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.path.join(here, "libffr_blade.so"),
                  os.path.join(here, "..", "..", "target", "release", "libffr_blade.so")]
    for c in candidates:
        if os.path.exists(c):
            return c
    raise FileNotFoundError("no FMU binary in this installation (the wheel of packaging/wheel.sh ships one): "
                            "pass binary= the libffr_blade.so of `cargo build --release`")


def campbell(blade: Blade, rpm: Union[Sequence[float], np.ndarray], modes: int = 10,
             inertial_loads: str = "complemented", geometric_stiffness: str = "full",
             elements: Optional[int] = None, reference: str = "deflected") -> dict:
    """Campbell diagram: the first `modes` modes at each rotor speed of `rpm` (increasing),
    followed across the speeds by their MAC, each speed linearised about `reference`
    ("deflected": its steady deflected shape, the default; or "undeformed").

    Returns a dict: `rpm` and `speed` (rad/s) of the speeds, and per line (rows) and speed
    (columns) `frequency_hz`, `damping_ratio`, `mac`, `fractions` (lines x speeds x 4), the
    line names `lines` and the per-point `labels` (list of lists). The same numbers as
    `ffr-blade campbell --csv`, bit for bit.
    """
    r = np.ascontiguousarray(rpm, dtype=float)
    out = _ffr_blade._campbell(blade._b, _rad_per_s(r), int(modes), inertial_loads, geometric_stiffness, elements, reference)
    out["rpm"] = r
    return out


def simulate(blade: Blade, time: Union[Sequence[float], np.ndarray],
             inputs: Optional[Mapping[str, Union[float, Sequence[float], np.ndarray]]] = None,
             parameters: Optional[Mapping[str, Union[float, int, bool]]] = None,
             outputs: Optional[Iterable[str]] = None, stations: Optional[int] = None) -> dict:
    """Time integration in-process, through the FMU's own state machine (no shared library,
    no zip): the same numbers as the packaged FMU driven the same way.

    `time`: the communication points (s, increasing). `inputs`: FMU input names ("rotor.speed",
    "aero[3].force[3]", "hub.omega[3]", ...) to a value or an array of one value per
    communication point, set there and held over the step that starts there (as fmpy's
    `simulate_fmu` does). `parameters`: FMU parameters ({"hub.frame": 2, "solver.h_max":
    5e-4, ...}). `outputs`: names (default: every output). `stations`: aero stations at strip
    centres (default: the blade file's layout). Returns a dict of arrays, `time` and one per
    output, the outputs at each communication point (the first after initialisation).
    Raises `SimulationError` when a step diverges or a value is refused.
    """
    t = np.ascontiguousarray(time, dtype=float)
    series = [(k, np.ascontiguousarray(np.broadcast_to(np.asarray(v, dtype=float), t.shape))) for k, v in (inputs or {}).items()]
    params = list((parameters or {}).items())
    return _ffr_blade._simulate(blade._b, stations, t, series, params, list(outputs) if outputs is not None else None)


_ROTOR_INPUTS = ["azimuth", "speed", "speed_dot", "pitch", "pitch_rate", "pitch_acc"]
_ROTOR_VECTORS = ["hub_acc", "hub_omega", "hub_omega_dot", "gravity"]


def simulate_rotor(blade: Blade, time: Union[Sequence[float], np.ndarray], speed, azimuth=None, speed_dot=0.0,
                   pitch=0.0, pitch_rate=0.0, pitch_acc=0.0, hub_acc=None, hub_omega=None, hub_omega_dot=None,
                   gravity=None, force=None, moment=None, loads_frame: str = "root", h_max: float = 1e-3,
                   rho_inf: float = 0.8, modes: Optional[int] = None, initial_state: str = "steady",
                   reference: str = "undeformed") -> dict:
    """Time integration in rotor mode with typed inputs (the library's rotor signals, the
    same derivation of the root motion as the FMU's hub.frame = 2 and `ffr-blade simulate
    --rotor`).

    Each input is a value or one value per communication point of `time` (s, increasing),
    taken linearly between the points at every internal step: `speed` Ω (rad/s),
    `azimuth` ψ (rad; default ∫Ω dt from 0), `speed_dot` Ω̇, `pitch` (rad, on top of the blade
    file's pitch_deg, collective + cyclic) with `pitch_rate` and `pitch_acc`; `hub_acc`,
    `hub_omega`, `hub_omega_dot`, `gravity`: 3-vectors (or (len(time), 3)) in the
    non-rotating hub frame (z up the shaft). `force`, `moment`: station loads per length,
    (stations, 3) or (len(time), stations, 3), in root-frame components or, with
    `loads_frame="shaft"`, in the rotating shaft frame. `modes`: the modal form with that many
    modes (default nodal); `initial_state`: "steady" or "rest"; `reference`: "undeformed"
    (the default, as the FMU's) or "deflected" (the steady deflected shape under the inputs at
    the first point, as the FMU's `structure.reference = 1`; the undeformed blade where none is
    found).

    Returns a dict of arrays: `time`; (len(time), 3) `shaft_force`, `shaft_moment` (about the
    hub centre), `root_force`, `root_moment`, `tip_disp`, `tip_rot`; (len(time), stations, 3)
    `station_position`, `station_velocity`, `station_chord`, `station_normal` (shaft frame).
    Raises `SimulationError` when a step diverges.
    """
    t = np.ascontiguousarray(time, dtype=float)
    n, ns = len(t), blade.aero_stations
    scalar = lambda v: np.broadcast_to(np.asarray(v, dtype=float), t.shape)
    vector = lambda v: np.broadcast_to(np.asarray(0.0 if v is None else v, dtype=float), (n, 3))
    values = {k: scalar(v) for k, v in zip(_ROTOR_INPUTS[1:], [speed, speed_dot, pitch, pitch_rate, pitch_acc])}
    if azimuth is None:
        w = values["speed"]
        azimuth = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
    values["azimuth"] = scalar(azimuth)
    rotor = np.column_stack([values[k] for k in _ROTOR_INPUTS] + [vector(v) for v in (hub_acc, hub_omega, hub_omega_dot, gravity)])
    loads = lambda v: np.ascontiguousarray(np.broadcast_to(np.asarray(0.0 if v is None else v, dtype=float), (n, ns, 3)))
    return _ffr_blade._simulate_rotor(blade._b, t, np.ascontiguousarray(rotor), loads(force), loads(moment), loads_frame,
                                      float(h_max), float(rho_inf), modes, initial_state, reference)


def lift_loads(blade: Blade, time: Union[Sequence[float], np.ndarray], lift: float = 2500.0,
               gust: Optional[tuple] = (0.2, 0.3, 0.5)) -> dict:
    """The default load scenario (the one definition of `ffr-blade scenario` and `simulate`):
    lift per length growing as r² to `lift` (N/m) at the tip at each aero station of the
    blade, a drag of 5 % of it, and a 1 − cos gust `(start, end, amplitude)` (None: none).
    Returns a dict of FMU input names (`aero[i].force[2]`, `aero[i].force[3]`) to arrays at
    the times `time`, as `simulate` takes them."""
    return _ffr_blade._lift_loads(blade._b, np.ascontiguousarray(time, dtype=float), float(lift), gust)


def sweep(cases, client=None, timeseries=None, progress=True, n_workers=2, batch=None):
    """Load-case sweep on Dask: see ffr_blade.sweeps.sweep (needs the `sweep` extra: dask,
    distributed, pandas, pyarrow)."""
    from .sweeps import sweep as run
    return run(cases, client=client, timeseries=timeseries, progress=progress, n_workers=n_workers, batch=batch)
