"""Hover trim in a closed aeroelastic loop: the blade FMU with quasi-steady strip theory.

One blade of an N-bladed rotor in hover, driven through fmpy's FMU2Slave API in rotor mode
(hub.frame = rotor) with the station loads in the rotating shaft frame (aero.frame = shaft).
At every communication step the script reads where each aero station is, how fast it moves
and how its section is turned (aero[i].shaft_pos/shaft_vel/shaft_chord/shaft_normal), computes
the lift per length with a 2 pi lift slope in the flow it sees (rotation, uniform induced
inflow from momentum theory, the blade's own motion), sets it as aero[i].force at the
station's load point (the aero centre, the blade file's [aero] offset) with the section's
pitching moment c_m0 q c^2 as aero[i].moment, and moves the collective (rotor.pitch, on top
of the blade file's pitch_deg) with an integral controller until the rotor thrust is the
target. Usage:

    python examples/hover_trim.py [--fmu target/fmu/ffr_blade.fmu] [--thrust 12000] [--plot out/hover_trim.png]

Numbers are for the embedded default blade (tip radius 4.9 m, 44.4 rad/s); the chord, the
blade count, c_d0 and the air density are this script's assumptions, not blade-file data.
With that blade try --chord 0.28: its soft outer torsion (GJ = 6.1 kN m^2 at the tip) with
the aero centre 2 cm ahead of the axis is then past the static divergence dynamic pressure
of the outer span, and the elastic twist grows until the step fails. The lag mode (0.67/rev,
structural damping 0.09 %, profile drag the only aero lag damping) rings for seconds after
the collective settles.
"""
import argparse
import os

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(fmu=os.path.join(ROOT, "target", "fmu", "ffr_blade.fmu"), thrust=12e3, blades=4, chord=0.14, radius=4.9,
        speed=44.4, rho=1.225, cd0=0.01, cm0=0.0, duration=3.0, step=2e-3, gain=0.15):
    """Runs the loop; returns the time histories as a dict of numpy arrays (SI units, rad)."""
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    n = sum(1 for v in md.modelVariables if v.name.endswith("].shaft_pos[1]"))
    refs = lambda name: [vr["aero[%d].%s[%d]" % (i, name, k)] for i in range(1, n + 1) for k in (1, 2, 3)]
    pos, vel, chd, nrm, force, moment = (refs(x) for x in ("shaft_pos", "shaft_vel", "shaft_chord", "shaft_normal", "force", "moment"))
    shaft = [vr["shaft.force[%d]" % k] for k in (1, 2, 3)] + [vr["shaft.moment[%d]" % k] for k in (1, 2, 3)]
    twist = [vr["aero[%d].rot[1]" % i] for i in range(1, n + 1)]
    f = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="blade")
    f.instantiate()
    f.setInteger([vr["hub.frame"], vr["aero.frame"]], [2, 2])  # rotor inputs, shaft-frame loads
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.setReal([vr["rotor.speed"]], [speed])
    f.exitInitializationMode()
    area, theta, t = np.pi * radius**2, 0.0, 0.0
    hist = {}
    while t < duration - 1e-9:
        get = lambda r: np.array(f.getReal(r)).reshape(-1, 3)
        p, v, c, nn = get(pos), get(vel), get(chd), get(nrm)
        fs, ms = get(shaft)
        rotor_thrust = blades * fs[2]
        vi = np.sqrt(max(rotor_thrust, 0.0) / (2 * rho * area))  # momentum theory, hover
        w = np.array([0.0, 0.0, -vi]) - v  # air velocity relative to each load point
        wc, wn = np.sum(w * c, axis=1), np.sum(w * nn, axis=1)  # in the section plane
        u = np.hypot(wc, wn)
        alpha = np.arctan2(wn, -wc)  # angle of attack: flow from the leading edge, from below
        q = 0.5 * rho * u**2
        lift, drag = q * chord * 2 * np.pi * alpha, q * chord * cd0
        # lift across the flow in the section plane, profile drag along it
        F = ((lift[:, None] * (wn[:, None] * c - wc[:, None] * nn) + drag[:, None] * (wc[:, None] * c + wn[:, None] * nn)) / u[:, None])
        f.setReal(force, F.ravel())
        f.setReal(moment, ((q * chord**2 * cm0)[:, None] * np.cross(c, nn)).ravel())
        # shaft.moment is about the hub centre: its z component is minus the blade's torque
        for key, val in (("time", t), ("collective", theta), ("thrust", rotor_thrust), ("inflow", vi),
                         ("induced_power", rotor_thrust * vi), ("shaft_power", -blades * speed * ms[2]),
                         ("coning", np.arctan2(p[-1, 2], p[-1, 0])), ("tip_twist", f.getReal([twist[-1]])[0]),
                         ("flap_moment", ms[1]), ("lag_moment", ms[2])):
            hist.setdefault(key, []).append(val)
        theta += step * gain * (thrust - rotor_thrust) / thrust  # integral control of collective
        f.setReal([vr["rotor.pitch"]], [theta])
        f.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        t += step
    f.terminate()
    f.freeInstance()
    return {k: np.array(x) for k, x in hist.items()}


def plot(h, path, thrust):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True, constrained_layout=True)
    t = h["time"]
    ax[0, 0].plot(t, 1e-3 * h["thrust"], label="rotor thrust")
    ax[0, 0].axhline(1e-3 * thrust, color="k", ls="--", lw=0.8, label="target")
    ax[0, 0].set_ylabel("thrust (kN)")
    ax[0, 1].plot(t, np.degrees(h["collective"]), label="collective input (on top of pitch_deg)")
    ax[0, 1].set_ylabel("collective (deg)")
    ax[1, 0].plot(t, np.degrees(h["coning"]), label="coning of the outer station (precone included)")
    ax[1, 0].plot(t, np.degrees(h["tip_twist"]), label="elastic twist, outer station")
    ax[1, 0].set_ylabel("angle (deg)")
    ax[1, 1].plot(t, 1e-3 * h["flap_moment"], label="flap moment (about the hub centre, shaft y)")
    ax[1, 1].plot(t, 1e-3 * h["lag_moment"], label="lag moment (shaft z: minus the torque)")
    ax[1, 1].set_ylabel("moment per blade (kN m)")
    for a in ax.ravel():
        a.grid(True)
        a.legend(fontsize=8, loc="best")
    for a in ax[1]:
        a.set_xlabel("time (s)")
    fig.suptitle("Hover trim, closed aeroelastic loop: ffr_blade FMU + quasi-steady strip theory, uniform momentum inflow")
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "ffr_blade.fmu"), help="the blade FMU (default: the packaged default blade)")
    ap.add_argument("--thrust", type=float, default=12e3, help="target rotor thrust, N (default 12000)")
    ap.add_argument("--blades", type=int, default=4, help="number of blades (default 4)")
    ap.add_argument("--chord", type=float, default=0.14, help="chord, m (default 0.14; see the note above on 0.28)")
    ap.add_argument("--duration", type=float, default=4.0, help="simulated time, s (default 4)")
    ap.add_argument("--plot", default=os.path.join(ROOT, "out", "hover_trim.png"), help="PNG to write (default out/hover_trim.png)")
    a = ap.parse_args()
    h = run(a.fmu, thrust=a.thrust, blades=a.blades, chord=a.chord, duration=a.duration)
    os.makedirs(os.path.dirname(os.path.abspath(a.plot)), exist_ok=True)
    plot(h, a.plot, a.thrust)
    last = slice(-int(0.5 / (h["time"][1] - h["time"][0])), None)  # the last 0.5 s
    print("trimmed: thrust %.0f N (target %.0f), collective %+.3f deg on top of pitch_deg, coning %.3f deg, "
          "outer-station elastic twist %+.4f deg" % (h["thrust"][last].mean(), a.thrust, np.degrees(h["collective"][-1]),
                                                     np.degrees(h["coning"][last].mean()), np.degrees(h["tip_twist"][last].mean())))
    print("shaft power %.1f kW, ideal induced power T v_i %.1f kW; wrote %s" % (1e-3 * h["shaft_power"][last].mean(), 1e-3 * h["induced_power"][last].mean(), a.plot))
