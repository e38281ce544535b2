#!/usr/bin/env python3
# Peer check of the coned blade without lift (issue 24, tests/fixtures/coned_no_lift.toml); not run
# by CI (minutes per case on 2 cores). Venv: pip install exudyn==1.13.6 numpy scipy fmpy==0.3.32.
#   python tests/peers/coned_blade_exudyn.py --ffr /work/baseline/ffr-blade           # all cases
#   python tests/peers/coned_blade_exudyn.py --fmu-only --ffr NEW --fmu-param structure.reference=2
"""Geometrically exact reference (Exudyn 1.13.6, ObjectBeamGeometricallyExact, 2-node elements
with Euler-parameter rigid-body nodes, shear made very stiff -> Euler-Bernoulli) for a uniform
5 m blade at 3 deg precone and 40 rad/s, flattened by the centrifugal load (tip -0.24 m), and the
same cases run through the ffr-blade FMU (fmpy FMU2Slave, step by step) for comparison.

Frames (docs/fmu.md "Frames", docs/theory.md 1): H non-rotating hub frame (z up the shaft),
S = Rz(psi) H (shaft frame), root frame P: R_HP = Rz(psi) Ry(-beta_p) Rx(theta), root at
Rz(psi) e e_x. Section axes = node axes: x spanwise, y chordwise (leading edge), z flapwise;
BeamSection stiffness diag(EA, GA, GA, GJ, EI_flap, EI_lag) (kappa_y bends in z = flap), inertia
about the axis tr(J) I - J = diag(m_xixi + m_etaeta, m_etaeta, m_xixi) as the earlier peers.

Cases
 S  static steady state in the rotating frame (Exudyn SolveStatic, root clamped to ground; nodal
    centrifugal forces m Omega^2 (x, y, 0) consistent with the linear interpolation, and the
    section gyroscopic moment -w x (R J R^T w) lumped per node, updated from the current
    configuration by a fixed-point loop). Root loads = sum of the applied loads (free body, sign
    free of any Exudyn output convention), root frame, about the root, blade on hub.
 M  linearised rotating-frame eigenproblem about S (hub on a revolute joint at constant speed;
    the linearisation transformed into the rotating frame M x'' + (D + 2 M T') x' + (K + dM/dq a
    + D T' + M T'') x = 0, projected into the constraint nullspace; the swept_strip_exudyn.py
    --linrot idea). Mode type by kinetic-energy shares (flap w, lag v, axial u, twist phi).
 T  rotor: psi = Omega t, theta = 3 deg cos(psi) about the root x axis (a rigid body whose six
    Rxyz coordinates are prescribed by coordinate constraints carries the root clamp), gravity
    g_H = 9.81 (-sin 5 deg, 0, -cos 5 deg). Start: S turned by theta(0). Start-up transient damped
    by section strain-rate damping D = beta diag(0,0,0,GJ,EIf,EIl): beta0 for --damp-hold revs,
    then halved every rev for --damp-revs revs, then zero for the --rec-revs recorded revs. Outputs as the FMU:
    shaft.force/moment (rotating shaft frame, about the hub centre, blade on hub; from the clamp
    reaction, sign calibrated on a clamped rigid body under the same solver), tip.disp/rot (root
    frame, rot = log(R_HP^T R_tip)). Mean and harmonics by least squares: c + sum_k=1..3 (a_k cos
    k psi + b_k sin k psi) + free sinusoids at the blade's own frequencies (frequencies fitted
    jointly on all channels, so a residual free vibration does not leak into the 1/rev).
 T2 (started from its own static steady state with the lift) as T plus lift f_z(s) = frac * m Omega^2 (e + s cos beta) sin beta along the pitched root
    frame z, given at the FMU's aero stations (aero[i].s read from the FMU) and spread as the
    FMU does (linear between stations, constant outside); consistent nodal loads.
Results: OUT/exudyn_*.json (cache), OUT/fmu_*.json, OUT/summary.md. --fmu-only re-runs only the
FMU side against the cached Exudyn JSON.
"""
import argparse, json, math, os, subprocess, sys, time, shutil
import numpy as np

p = argparse.ArgumentParser()
p.add_argument('--ffr', default='target/release/ffr-blade', help='ffr-blade binary')
p.add_argument('--ffr-so', default='', help='FMU binary for `package --binary` (default: none; needed for a '
               'binary without libffr_blade.so beside it, e.g. the .so of its own ffr_blade.fmu)')
p.add_argument('--blade', default='tests/fixtures/coned_no_lift.toml')
p.add_argument('--fmu-param', action='append', default=[], help='NAME=VALUE extra FMU parameter (repeatable)')
p.add_argument('--fmu-only', action='store_true', help='use the cached Exudyn JSON, run only the FMU')
p.add_argument('--cases', nargs='+', default=['S', 'M', 'T', 'T2'])
p.add_argument('--ne', nargs='+', type=int, default=[40, 80], help='meshes (S, M); T runs --ne-t')
p.add_argument('--ne-t', nargs='+', type=int, default=[40])
p.add_argument('--h', nargs='+', type=float, default=[1e-3, 5e-4], help='Exudyn steps for T/T2')
p.add_argument('--lift', nargs='+', type=float, default=[1.0], help='T2 lift fractions')
p.add_argument('--damp-hold', type=int, default=4, help='revs at --beta0 before the halving')
p.add_argument('--damp-revs', type=int, default=10, help='revs with beta halved every rev')
p.add_argument('--beta0', type=float, default=0.4, help='initial strain-rate damping factor [s]')
p.add_argument('--rec-revs', type=int, default=12)
p.add_argument('--fmu-revs', type=int, default=40, help='FMU: revs run (the first 4 dropped)')
p.add_argument('--rho', type=float, default=0.5, help='Exudyn generalised-alpha rho_inf (0.8: a ~200 Hz mode grows under rotation)')
p.add_argument('--GA', type=float, default=1e10)
p.add_argument('--out', default='out/peer24')
args = p.parse_args()
os.makedirs(args.out, exist_ok=True)

# ----------------------------------------------------------------------------- data (SI)
m, mxx, mee = 10.0, 0.1, 0.002
EA, EIf, EIl, GJ = 1e10, 3e4, 1.91e6, 2.4e4
L, e, beta, Om = 5.0, 0.4, math.radians(3.0), 40.0
TH0, TILT, G0 = math.radians(3.0), math.radians(5.0), 9.81
gH = np.array([-G0 * math.sin(TILT), 0., -G0 * math.cos(TILT)])
Jsec = np.diag([mxx + mee, mee, mxx])
Trev = 2 * math.pi / Om
ex_, ez_ = np.array([1., 0, 0]), np.array([0, 0, 1.])
CH = ['shaft.force[%d]' % k for k in (1, 2, 3)] + ['shaft.moment[%d]' % k for k in (1, 2, 3)] + \
     ['tip.disp[%d]' % k for k in (1, 2, 3)] + ['tip.rot[%d]' % k for k in (1, 2, 3)]

def Rx(a):
    c, s = math.cos(a), math.sin(a); return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])

def Ry(a):
    c, s = math.cos(a), math.sin(a); return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])

def Rz(a):
    c, s = math.cos(a), math.sin(a); return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])

RC = Ry(-beta)                    # coned frame C in S: x_C = (cos b, 0, sin b)

def logm3(R):
    """rotation vector of a rotation matrix"""
    c = max(-1., min(1., 0.5 * (np.trace(R) - 1)))
    a = math.acos(c)
    w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * (a / math.sin(a) if a > 1e-8 else 1.0)

def pitch(t):
    """theta, theta', theta'', theta''', theta'''' of the 1/rev cyclic"""
    c, s = math.cos(Om * t), math.sin(Om * t)
    return TH0 * np.array([c, -Om * s, -Om ** 2 * c, Om ** 3 * s, Om ** 4 * c])

def strip_load(sst):
    """f_z(s) of full lift as the FMU spreads station values: linear between stations, held outside"""
    fst = m * Om ** 2 * (e + sst * math.cos(beta)) * math.sin(beta)
    return lambda s: np.interp(s, sst, fst)

def nodal_line_load(ne, f):
    """consistent nodal loads of a line load f(s) (linear shape functions), Gauss 8 per element"""
    xg, wg = np.polynomial.legendre.leggauss(8)
    Fn = np.zeros(ne + 1); le = L / ne
    for k in range(ne):
        for sub in range(4):                         # split: exact for the station breakpoints to ~1e-9
            a = k * le + sub * le / 4; sg = a + (xg + 1) * le / 8; w = wg * le / 8
            fv = f(sg); N1 = (sg - k * le) / le
            Fn[k] += np.sum(w * fv * (1 - N1)); Fn[k + 1] += np.sum(w * fv * N1)
    return Fn

# ------------------------------------------------------------------------------------ FMU side
def build_fmu():
    path = os.path.join(args.out, 'coned.fmu')
    cmd = [args.ffr, 'package', args.blade, '--stations', '10', '--out', path] + (['--binary', args.ffr_so] if args.ffr_so else [])
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return path

class FMU:
    def __init__(self, path):
        from fmpy import read_model_description, extract
        self.md = read_model_description(path); self.unz = extract(path)
        self.var = {v.name: v for v in self.md.modelVariables}

    def open(self, params):
        from fmpy.fmi2 import FMU2Slave
        f = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unz, modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName='b')
        f.instantiate(); f.setupExperiment(startTime=0.0)
        for k, v in params.items():
            var = self.var[k]; vr = [var.valueReference]
            if var.type == 'Real': f.setReal(vr, [float(v)])
            elif var.type == 'Boolean': f.setBoolean(vr, [str(v).lower() in ('1', 'true')])
            else: f.setInteger(vr, [int(float(v))])
        return f

    def vr(self, names):
        return [self.var[n].valueReference for n in names]

def fmu_params(extra=()):
    P = {'hub.frame': 2, 'aero.frame': 1, 'initial_state': 2, 'solver.h_max': 1e-3}
    for kv in list(args.fmu_param) + list(extra):
        k, v = kv.split('=', 1); P[k] = v
    return P

def fmu_stations(F):
    f = F.open(fmu_params()); f.enterInitializationMode(); f.exitInitializationMode()
    n = f.getInteger(F.vr(['aero.count']))[0]
    s = np.array(f.getReal(F.vr(['aero[%d].s' % i for i in range(1, n + 1)])))
    f.terminate(); f.freeInstance()
    return s

def fmu_run(F, sst, pitch_on, grav_on, lift, revs, hc=1e-3, outs=CH):
    """step-by-step run: inputs at t_n (+ their 1st/2nd derivatives for the step), outputs read at
    t_n after the inputs at t_n are set (the loads feed through the current inputs)."""
    f = F.open(fmu_params())
    nst = len(sst); fz = lift * strip_load(sst)(sst)
    IN = ['rotor.speed', 'rotor.speed_dot', 'rotor.azimuth', 'rotor.pitch', 'rotor.pitch_rate', 'rotor.pitch_acc'] + \
         ['rotor.gravity[%d]' % k for k in (1, 2, 3)] + ['aero[%d].force[3]' % i for i in range(1, nst + 1)]
    vin, vout = F.vr(IN), F.vr(outs)
    g = gH if grav_on else np.zeros(3)

    def u(t):
        th = pitch(t) if pitch_on else np.zeros(5)
        return [Om, 0., Om * t, th[0], th[1], th[2]] + list(g) + list(fz), \
               [0., 0., Om, th[1], th[2], th[3]] + [0.] * (3 + nst), [0., 0., 0., th[2], th[3], th[4]] + [0.] * (3 + nst)
    f.enterInitializationMode(); f.setReal(vin, u(0.)[0]); f.exitInitializationMode()
    N = int(round(revs * Trev / hc)); Y = np.zeros((N + 1, len(outs))); tt = np.arange(N + 1) * hc
    t0 = time.perf_counter()
    for n in range(N + 1):
        u0, u1, u2 = u(tt[n]); f.setReal(vin, u0)
        Y[n] = f.getReal(vout)
        if n == N: break
        f.setRealInputDerivatives(vin, [1] * len(vin), u1); f.setRealInputDerivatives(vin, [2] * len(vin), u2)
        f.doStep(tt[n], hc)
    wall = time.perf_counter() - t0
    f.terminate(); f.freeInstance()
    return tt, Y, wall

# ------------------------------------------------------------------------------- harmonic fit
def harm_fit(t, Y, wfree, nh=3, search=True):
    """Y ~ c + sum_k (a_k cos k Om t + b_k sin k Om t) + sum_j free sinusoids, frequencies wfree
    refined jointly (VarPro, bounds +-8 %) on the channel-normalised Y; with search, extra free
    frequencies are taken from FFT peaks of the residual away from the harmonics."""
    from scipy.optimize import least_squares
    sc = np.std(Y, axis=0) + 1e-300; Yn = Y / sc

    def basis(ws):
        cols = [np.ones_like(t)]
        for k in range(1, nh + 1): cols += [np.cos(k * Om * t), np.sin(k * Om * t)]
        for w in ws: cols += [np.cos(w * t), np.sin(w * t)]
        return np.array(cols).T
    ws = [w for w in wfree if w < math.pi / (t[1] - t[0])]
    for it in range(3 if search else 1):
        if ws:
            lo, hi = np.array(ws) * 0.92, np.array(ws) * 1.08
            r = lambda w: (basis(w) @ np.linalg.lstsq(basis(w), Yn, rcond=None)[0] - Yn).ravel()
            ws = list(least_squares(r, ws, bounds=(lo, hi), x_scale='jac').x)
        if not search or it == 2: break
        R = Yn - basis(ws) @ np.linalg.lstsq(basis(ws), Yn, rcond=None)[0]
        nf = 1 << 17; dt = t[1] - t[0]
        P = np.sum(np.abs(np.fft.rfft(R * np.hanning(len(t))[:, None], nf, axis=0)) ** 2, axis=1)
        fw = 2 * np.pi * np.fft.rfftfreq(nf, dt)
        bw = 4 * 2 * np.pi / (t[-1] - t[0])
        for k in range(0, nh + 1): P[np.abs(fw - k * Om) < bw] = 0
        for w in ws: P[np.abs(fw - w) < bw] = 0
        P[fw > 8 * Om] = 0
        i = int(np.argmax(P))
        if P[i] <= 0 or np.sqrt(P[i]) < 1e-3 * np.sqrt(len(t)) * 0.5: break
        ws.append(float(fw[i]))
    B = basis(ws); C = np.linalg.lstsq(B, Y, rcond=None)[0]
    res = np.linalg.norm(B @ C - Y, axis=0) / (np.linalg.norm(Y - Y.mean(0), axis=0) + 1e-300)
    free_amp = [np.hypot(C[1 + 2 * nh + 2 * j], C[2 + 2 * nh + 2 * j]) for j in range(len(ws))]
    return dict(mean=C[0], cos1=C[1], sin1=C[2], cos2=C[3], sin2=C[4], free_w=ws, free_amp=free_amp, rel_res=res)

def summarize(t, Y, wfree):
    """fit on the whole record and on each half (the half-record spread is the fit uncertainty)"""
    full = harm_fit(t, Y, wfree); n = len(t) // 2
    halves = [harm_fit(t[:n], Y[:n], full['free_w'], search=False), harm_fit(t[n:], Y[n:], full['free_w'], search=False)]
    out = {}
    for j, ch in enumerate(CH):
        H = full['cos1'][j] - 1j * full['sin1'][j]
        Hh = [h['cos1'][j] - 1j * h['sin1'][j] for h in halves]
        out[ch] = dict(mean=float(full['mean'][j]), cos1=float(full['cos1'][j]), sin1=float(full['sin1'][j]),
                       amp1=float(abs(H)), amp2=float(np.hypot(full['cos2'][j], full['sin2'][j])),
                       half_spread1=float(abs(Hh[0] - Hh[1])), half_spread_mean=float(abs(halves[0]['mean'][j] - halves[1]['mean'][j])),
                       free_amp=[float(a[j]) for a in full['free_amp']], rel_res=float(full['rel_res'][j]))
    return dict(channels=out, free_hz=[w / (2 * math.pi) for w in full['free_w']])

# -------------------------------------------------------------------------------- Exudyn side
def exu_imports():
    global exu
    import exudyn as exu
    from exudyn import utilities as U
    return exu, U

def section(U, betaD=0.0):
    sec = exu.BeamSection()
    sec.stiffnessMatrix = np.diag([EA, args.GA, args.GA, GJ, EIf, EIl])
    sec.dampingMatrix = betaD * np.diag([0, 0, 0, GJ, EIf, EIl])
    sec.inertia = Jsec; sec.massPerLength = m
    return sec

def quiet(s, static=False):
    s.solution.file.write = False; s.show.computationTime = False
    s.staticSolver.verboseMode = int(os.environ.get("EXUV", "0")); s.timeIntegration.verboseMode = int(os.environ.get("EXUT", "0"))
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse

def geo(ne):
    sn = np.linspace(0, L, ne + 1)
    return sn, np.array([e * ex_ + s * (RC @ ex_) for s in sn])

def add_beam(mbs, U, ne, init=None):
    sn, P0 = geo(ne); ep0 = U.RotationMatrix2EulerParameters(RC)
    nds = []
    for k in range(ne + 1):
        kw = dict(referenceCoordinates=list(P0[k]) + list(ep0))
        if init is not None: kw['initialCoordinates'] = list(init[0][k]); kw['initialVelocities'] = list(init[1][k])
        nds.append(mbs.AddNode(U.NodeRigidBodyEP(**kw)))
    beams = [mbs.AddObject(U.ObjectBeamGeometricallyExact(nodeNumbers=[nds[k], nds[k + 1]], length=L / ne, sectionData=section(U),
                                                          visualization=U.VObjectBeamGeometricallyExact(show=False))) for k in range(ne)]
    return nds, beams

def node_state(mbs, nds):
    P = np.array([mbs.GetNodeOutput(n, exu.OutputVariableType.Position) for n in nds])
    R = np.array([np.array(mbs.GetNodeOutput(n, exu.OutputVariableType.RotationMatrix)).reshape(3, 3) for n in nds])
    C = np.array([mbs.GetNodeOutput(n, exu.OutputVariableType.Coordinates) for n in nds])
    return P, R, C

def steady(ne, Fl=None):
    """case S (Fl: nodal lift forces along the root-frame z, T2's start): returns the outputs and the node state (positions, rotations, EP coordinates)"""
    exu, U = exu_imports()
    SC = exu.SystemContainer(); mbs = SC.AddSystem()
    oG = mbs.AddObject(U.ObjectGround()); nds, _ = add_beam(mbs, U, ne)
    mG = mbs.AddMarker(U.MarkerBodyRigid(bodyNumber=oG, localPosition=[e, 0, 0]))
    mbs.AddObject(U.ObjectJointGeneric(markerNumbers=[mG, mbs.AddMarker(U.MarkerNodeRigid(nodeNumber=nds[0]))], constrainedAxes=[1] * 6,
                                       rotationMarker0=RC, visualization=U.VObjectJointGeneric(show=False)))
    LF, LT = [], []
    for n in nds:
        mk = mbs.AddMarker(U.MarkerNodeRigid(nodeNumber=n))
        LF.append(mbs.AddLoad(U.LoadForceVector(markerNumber=mk, loadVector=[0., 0, 0])))
        LT.append(mbs.AddLoad(U.LoadTorqueVector(markerNumber=mk, loadVector=[0., 0, 0])))
    mbs.Assemble()
    ss = exu.SimulationSettings(); quiet(ss)
    ss.staticSolver.newton.relativeTolerance = 1e-8; ss.staticSolver.newton.absoluteTolerance = 1e-3
    ss.staticSolver.numberOfLoadSteps = 10
    sn, P = geo(ne); R = np.array([RC] * (ne + 1)); le = L / ne; w = Om * ez_
    for it in range(80):
        F = np.zeros((ne + 1, 3)); M = np.zeros((ne + 1, 3))
        for k in range(ne):
            ra, rb = P[k] * [1, 1, 0], P[k + 1] * [1, 1, 0]
            F[k] += m * le * Om ** 2 * (ra / 3 + rb / 6); F[k + 1] += m * le * Om ** 2 * (ra / 6 + rb / 3)
        if Fl is not None: F += np.outer(Fl, RC @ ez_)
        for k in range(ne + 1):
            M[k] = -(le if 0 < k < ne else le / 2) * np.cross(w, R[k] @ Jsec @ R[k].T @ w)
            mbs.SetLoadParameter(LF[k], 'loadVector', list(F[k])); mbs.SetLoadParameter(LT[k], 'loadVector', list(M[k]))
        if not mbs.SolveStatic(ss, showHints=True): raise RuntimeError('static solve failed')
        ss.staticSolver.numberOfLoadSteps = 1
        Pn, R, C = node_state(mbs, nds); dP = np.max(np.abs(Pn - P)); P = Pn
        if dP < 1e-10 and it > 0: break
    Fr = RC.T @ F.sum(0); Mr = RC.T @ (np.cross(P - P[0], F).sum(0) + M.sum(0))
    td = RC.T @ (P[-1] - P[0]) - L * ex_; tr = logm3(RC.T @ R[-1])
    FS = RC @ Fr; MS = RC @ Mr + np.cross(e * ex_, FS)
    out = {'tip.disp[%d]' % (k + 1): td[k] for k in range(3)}
    out.update({'tip.rot[%d]' % (k + 1): tr[k] for k in range(3)})
    out.update({'root.force[%d]' % (k + 1): Fr[k] for k in range(3)}); out.update({'root.moment[%d]' % (k + 1): Mr[k] for k in range(3)})
    out.update({'shaft.force[%d]' % (k + 1): FS[k] for k in range(3)}); out.update({'shaft.moment[%d]' % (k + 1): MS[k] for k in range(3)})
    return {k: float(v) for k, v in out.items()}, dict(P=P, R=R, C=C, fixed_point_passes=it + 1)

def sign_calibration(U):
    """blade-on-hub = sign * ObjectJointGeneric Force/TorqueLocal (marker 0 = support) under
    GeneralizedAlpha: a rigid body clamped to ground under a known force / torque"""
    sF, sM = np.zeros(3), np.zeros(3)
    for k in range(6):
        SC = exu.SystemContainer(); mbs = SC.AddSystem(); oG = mbs.AddObject(U.ObjectGround())
        n = mbs.AddNode(U.NodeRigidBodyEP(referenceCoordinates=[0, 0, 0] + list(U.RotationMatrix2EulerParameters(RC))))
        o = mbs.AddObject(U.ObjectRigidBody(nodeNumber=n, mass=10., inertia=[1., 1., 1., 0, 0, 0]))
        mB = mbs.AddMarker(U.MarkerBodyRigid(bodyNumber=o))
        oC = mbs.AddObject(U.ObjectJointGeneric(markerNumbers=[mbs.AddMarker(U.MarkerBodyRigid(bodyNumber=oG)), mB], rotationMarker0=RC))
        F = np.zeros(3); T = np.zeros(3); (F if k < 3 else T)[k % 3] = 100.
        mbs.AddLoad(U.LoadForceVector(markerNumber=mB, loadVector=list(RC @ F)))
        mbs.AddLoad(U.LoadTorqueVector(markerNumber=mB, loadVector=list(RC @ T)))
        mbs.Assemble(); s = exu.SimulationSettings(); quiet(s)
        s.timeIntegration.numberOfSteps = 5; s.timeIntegration.endTime = 0.005
        mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.GeneralizedAlpha)
        fo = np.array(mbs.GetObjectOutput(oC, exu.OutputVariableType.ForceLocal)); to = np.array(mbs.GetObjectOutput(oC, exu.OutputVariableType.TorqueLocal))
        if k < 3: sF[k] = F[k] / fo[k]
        else: sM[k - 3] = T[k - 3] / to[k - 3]
    assert np.allclose(np.abs(np.r_[sF, sM]), 1, atol=1e-6), (sF, sM)
    return np.round(sF), np.round(sM)

def linrot(ne, st):
    """case M: rotating-frame linearisation about the steady state st (from steady())"""
    exu, U = exu_imports()
    SC = exu.SystemContainer(); mbs = SC.AddSystem(); oG = mbs.AddObject(U.ObjectGround())
    P, R, C = st['P'], st['R'], st['C']; ep0 = np.array(U.RotationMatrix2EulerParameters(RC)); w = Om * ez_
    init = ([list(C[k]) for k in range(ne + 1)],
            [list(np.cross(w, P[k])) + list(U.AngularVelocity2EulerParameters_t(w, C[k][3:7] + ep0)) for k in range(ne + 1)])
    nds, _ = add_beam(mbs, U, ne, init)
    nHub = mbs.AddNode(U.NodeRigidBodyRxyz(referenceCoordinates=[0] * 6, initialVelocities=[0, 0, 0, 0, 0, Om]))
    oHub = mbs.AddObject(U.ObjectRigidBody(nodeNumber=nHub, mass=10., inertia=[1., 1., 1., 0, 0, 0]))
    mbs.AddObject(U.ObjectJointRevoluteZ(markerNumbers=[mbs.AddMarker(U.MarkerBodyRigid(bodyNumber=oG)), mbs.AddMarker(U.MarkerBodyRigid(bodyNumber=oHub))],
                                         visualization=U.VRevoluteJointZ(show=False)))
    mGc = mbs.AddMarker(U.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(U.NodePointGround()), coordinate=0))
    mbs.AddObject(U.ObjectConnectorCoordinate(markerNumbers=[mGc, mbs.AddMarker(U.MarkerNodeCoordinate(nodeNumber=nHub, coordinate=5))],
                                              offset=Om, velocityLevel=True, visualization=U.VCoordinateConstraint(show=False)))
    mbs.AddObject(U.ObjectJointGeneric(markerNumbers=[mbs.AddMarker(U.MarkerBodyRigid(bodyNumber=oHub, localPosition=[e, 0, 0])),
                                                      mbs.AddMarker(U.MarkerNodeRigid(nodeNumber=nds[0]))], rotationMarker0=RC,
                                       visualization=U.VObjectJointGeneric(show=False)))
    mbs.Assemble()
    sl = exu.SimulationSettings(); quiet(sl)
    Ml, Kl, Dl, Cl, _ = mbs.ComputeLinearizedSystem(sl, projectIntoConstraintNullspace=False, returnConstraintJacobian=True, returnConstraintNullspace=True)
    Ml, Kl, Dl, Cl = map(np.array, (Ml, Kl, Dl, Cl)); n2 = Ml.shape[0]
    T1 = np.zeros((n2, n2)); T2 = np.zeros((n2, n2)); aL = np.zeros(n2)
    Lp = 0.5 * np.array([[0, 0, 0, -1], [0, 0, -1, 0], [0, 1, 0, 0], [1, 0, 0, 0.]])   # d/dt of q_z(Om t) * ep at t = 0, / Om
    idxs = [list(mbs.systemData.GetNodeLTGODE2(n)) for n in nds]
    for k, idx in enumerate(idxs):
        T1[idx[0], idx[1]] = -Om; T1[idx[1], idx[0]] = Om; T2[idx[0], idx[0]] = T2[idx[1], idx[1]] = -Om ** 2
        T1[np.ix_(idx[3:7], idx[3:7])] = Om * Lp; T2[np.ix_(idx[3:7], idx[3:7])] = -0.25 * Om ** 2 * np.eye(4)
        aL[idx[0]], aL[idx[1]] = -Om ** 2 * P[k][0], -Om ** 2 * P[k][1]; aL[idx[3:7]] = -0.25 * Om ** 2 * (C[k][3:7] + ep0)
    # d(M(q) a)/dq by central differences of the mass matrix (Euler-parameter blocks only)
    q0 = np.array(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial))
    Kmass = np.zeros((n2, n2))

    def mass(q):
        mbs.systemData.SetODE2Coordinates(list(q), configuration=exu.ConfigurationType.Initial)
        sol = exu.MainSolverStatic(); sol.InitializeSolver(mbs, sl); sol.ComputeMassMatrix(mbs)
        Mq = np.array(sol.GetSystemMassMatrix())[:n2, :n2]; sol.FinalizeSolver(mbs, sl); return Mq
    for idx in idxs:
        for j in idx[3:7]:
            qp = q0.copy(); qp[j] += 1e-6; qm = q0.copy(); qm[j] -= 1e-6
            Kmass[:, j] = (mass(qp) @ aL - mass(qm) @ aL) / 2e-6
    mbs.systemData.SetODE2Coordinates(list(q0), configuration=exu.ConfigurationType.Initial)
    Mr, Dr, Kr = Ml, Dl + 2 * Ml @ T1, Kl + Kmass + Dl @ T1 + Ml @ T2
    Cq = Cl[:n2, :].T if Cl.shape[0] == n2 else Cl
    _, Sv, Vt = np.linalg.svd(Cq); rk = int(np.sum(Sv > 1e-10 * Sv[0])); Ns = Vt[rk:].T
    Mp, Dp, Kp = Ns.T @ Mr @ Ns, Ns.T @ Dr @ Ns, Ns.T @ Kr @ Ns; nn = Mp.shape[0]
    A = np.block([[np.zeros((nn, nn)), np.eye(nn)], [-np.linalg.solve(Mp, Kp), -np.linalg.solve(Mp, Dp)]])
    lam, V = np.linalg.eig(A)
    sel = [i for i in np.argsort(np.abs(lam.imag)) if lam[i].imag > 1.0][:14]
    le = L / ne; modes = []
    for i in sel:
        x = Ns @ V[:nn, i]; E = dict(flap=0., lag=0., axial=0., torsion=0.)
        for k, idx in enumerate(idxs[1:], 1):
            wt = le if k < ne else le / 2
            d = x[idx[0:3]]; G = np.array(U.EulerParameters2G(C[k][3:7] + ep0)); dth = G @ x[idx[3:7]]
            ax = R[k] @ ex_
            E['flap'] += m * wt * abs(d @ (RC @ ez_)) ** 2; E['lag'] += m * wt * abs(d[1]) ** 2
            E['axial'] += m * wt * abs(d @ (RC @ ex_)) ** 2; E['torsion'] += Jsec[0, 0] * wt * abs(dth @ ax) ** 2
        tot = sum(E.values())
        modes.append(dict(f=float(lam[i].imag / (2 * math.pi)), decay=float(-lam[i].real), type=max(E, key=E.get),
                          shares={k: float(v / tot) for k, v in E.items()}))
    return modes

def label_modes(modes):
    cnt = {}; out = {}
    for md in modes:
        cnt[md['type']] = cnt.get(md['type'], 0) + 1; out.setdefault('%s %d' % (md['type'], cnt[md['type']]), md['f'])
    return out

def rotor_run(ne, h, lift, st, sst, sgnF, sgnM, pitch_on=True, grav_on=True, damp_revs=None, rec_revs=None):
    """cases T / T2 (and the check T0 without pitch and gravity): returns time, 12 output channels"""
    exu, U = exu_imports()
    damp_revs = args.damp_revs if damp_revs is None else damp_revs; rec_revs = args.rec_revs if rec_revs is None else rec_revs
    SC = exu.SystemContainer(); mbs = SC.AddSystem(); oG = mbs.AddObject(U.ObjectGround())
    P, R, C = st['P'], st['R'], st['C']; ep0 = np.array(U.RotationMatrix2EulerParameters(RC))
    th = pitch(0.) if pitch_on else np.zeros(5)
    Rp = RC @ Rx(th[0]) @ RC.T; pr = e * ex_            # initial: S turned by theta(0) about the root x axis
    w0 = Om * ez_ + th[1] * (RC @ ex_)
    init = ([list(Rp @ (P[k] - pr) + pr - (e * ex_ + s * (RC @ ex_))) + list(np.array(U.RotationMatrix2EulerParameters(Rp @ R[k])) - ep0)
             for k, s in enumerate(geo(ne)[0])], [])
    for k in range(ne + 1):
        init[1].append(list(np.cross(w0, Rp @ (P[k] - pr) + pr)) + list(U.AngularVelocity2EulerParameters_t(w0, U.RotationMatrix2EulerParameters(Rp @ R[k]))))
    nds, beams = add_beam(mbs, U, ne, init)
    cache = {}

    def presc(t):
        if t not in cache:
            if len(cache) > 64: cache.clear()
            th = pitch(t) if pitch_on else np.zeros(5); psi = Om * t
            A = Rz(psi) @ RC @ Rx(th[0]); rot = np.array(U.RotationMatrix2RotXYZ(A))
            rot[2] += 2 * math.pi * round((psi - rot[2]) / (2 * math.pi))
            wH = Om * ez_ + th[1] * (Rz(psi) @ RC @ ex_); pr = Rz(psi) @ (e * ex_)
            rot_t = np.linalg.solve(np.array(U.RotXYZ2G(rot)), wH)
            cache[t] = (np.r_[pr, rot], np.r_[np.cross(Om * ez_, pr), rot_t], A)
        return cache[t]
    nB = mbs.AddNode(U.NodeRigidBodyRxyz(referenceCoordinates=[0] * 6, initialCoordinates=list(presc(0.)[0]), initialVelocities=list(presc(0.)[1])))
    oB = mbs.AddObject(U.ObjectRigidBody(nodeNumber=nB, mass=1., inertia=[1., 1., 1., 0, 0, 0]))
    mGc = mbs.AddMarker(U.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(U.NodePointGround()), coordinate=0))
    for i in range(6):
        mbs.AddObject(U.ObjectConnectorCoordinate(markerNumbers=[mGc, mbs.AddMarker(U.MarkerNodeCoordinate(nodeNumber=nB, coordinate=i))], offset=0.,
                      offsetUserFunction=(lambda i: lambda mbs, t, itemNumber, lOffset: float(presc(t)[0][i]))(i),
                      offsetUserFunction_t=(lambda i: lambda mbs, t, itemNumber, lOffset: float(presc(t)[1][i]))(i),
                      visualization=U.VCoordinateConstraint(show=False)))
    oC = mbs.AddObject(U.ObjectJointGeneric(markerNumbers=[mbs.AddMarker(U.MarkerBodyRigid(bodyNumber=oB)), mbs.AddMarker(U.MarkerNodeRigid(nodeNumber=nds[0]))],
                                            visualization=U.VObjectJointGeneric(show=False)))
    le = L / ne
    Fl = nodal_line_load(ne, strip_load(sst)) * lift if lift else None
    for k, n in enumerate(nds):
        mk = mbs.AddMarker(U.MarkerNodePosition(nodeNumber=n))
        if grav_on: mbs.AddLoad(U.LoadForceVector(markerNumber=mk, loadVector=list(m * (le if 0 < k < ne else le / 2) * gH)))
        if lift:
            mbs.AddLoad(U.LoadForceVector(markerNumber=mk, loadVector=[float(Fl[k]), 0, 0],
                                          loadVectorUserFunction=lambda mbs, t, lv: list(lv[0] * presc(t)[2][:, 2])))
    sens = [mbs.AddSensor(U.SensorObject(objectNumber=oC, storeInternal=True, outputVariableType=exu.OutputVariableType.ForceLocal)),
            mbs.AddSensor(U.SensorObject(objectNumber=oC, storeInternal=True, outputVariableType=exu.OutputVariableType.TorqueLocal)),
            mbs.AddSensor(U.SensorNode(nodeNumber=nds[-1], storeInternal=True, outputVariableType=exu.OutputVariableType.Position)),
            mbs.AddSensor(U.SensorNode(nodeNumber=nds[-1], storeInternal=True, outputVariableType=exu.OutputVariableType.RotationMatrix))]
    mbs.Assemble()
    s = exu.SimulationSettings(); quiet(s)
    s.timeIntegration.generalizedAlpha.spectralRadius = args.rho
    s.timeIntegration.newton.relativeTolerance = 1e-8; s.timeIntegration.newton.absoluteTolerance = 1e-4
    s.timeIntegration.newton.useModifiedNewton = False; s.timeIntegration.newton.maxIterations = 25
    s.solution.sensors.writePeriod = h
    hold = args.damp_hold if damp_revs else 0
    segs = [(hold * Trev, args.beta0)] * bool(hold) + [(Trev, args.beta0 * 0.5 ** (k + 1)) for k in range(damp_revs)] + [(rec_revs * Trev, 0.)]
    t0w = time.perf_counter(); tcur = 0.; data = []; nonconv = 0
    for dur, bd in segs:
        for ob in beams: mbs.SetObjectParameter(ob, 'sectionData', section(U, bd))
        s.timeIntegration.startTime = tcur; s.timeIntegration.endTime = tcur + dur
        s.timeIntegration.numberOfSteps = int(round(dur / h))
        ok = mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.GeneralizedAlpha)
        if not ok: raise RuntimeError('SolveDynamic failed at t = %g' % tcur)
        data.append([np.array(mbs.GetSensorStoredData(q)) for q in sens])
        mbs.systemData.SetSystemState(mbs.systemData.GetSystemState(exu.ConfigurationType.Current), exu.ConfigurationType.Initial)
        tcur += dur
    wall = time.perf_counter() - t0w
    d = [np.vstack([seg[j] for seg in data]) for j in range(4)]
    t, iu = np.unique(np.round(d[0][:, 0], 10), return_index=True)
    Fd, Td, Pt, Rt = [x[iu, 1:] for x in d]
    Y = np.zeros((len(t), 12))
    for n, tn in enumerate(t):
        A = presc(tn)[2]; RSP = Rz(Om * tn).T @ A
        FP, MP = sgnF * Fd[n], sgnM * Td[n]
        FS = RSP @ FP; MS = RSP @ MP + np.cross(e * ex_, FS)
        Y[n, 0:3], Y[n, 3:6] = FS, MS
        Y[n, 6:9] = A.T @ (Pt[n] - Rz(Om * tn) @ (e * ex_)) - L * ex_
        Y[n, 9:12] = logm3(A.T @ Rt[n].reshape(3, 3))
    return t, Y, dict(wall=wall, steps=len(t) - 1, t_rec=(hold + damp_revs) * Trev)

# ----------------------------------------------------------------------------------------- main
def jpath(name): return os.path.join(args.out, name)

def jload(name): return json.load(open(jpath(name)))

def jsave(name, d): json.dump(d, open(jpath(name), 'w'), indent=1, default=float)

fmu_path = build_fmu(); F = FMU(fmu_path); sst = fmu_stations(F)
print('FMU', fmu_path, 'stations s =', np.round(sst, 4))
report = []
if not args.fmu_only:
    exu, U = exu_imports(); print('Exudyn', exu.__version__)
    sgnF, sgnM = sign_calibration(U); print('clamp sign (blade on hub = sign * Local output): force', sgnF, 'torque', sgnM)
    states = {}
    if set(args.cases) & {'S', 'M', 'T', 'T2', 'T0'}:
        Sres = {}
        for ne in sorted(set(args.ne) | set(args.ne_t)):
            t0 = time.perf_counter(); out, st = steady(ne); states[ne] = st
            Sres[ne] = dict(out=out, wall=time.perf_counter() - t0, passes=st['fixed_point_passes'])
            print('S ne=%d (%.1f s, %d passes): ' % (ne, Sres[ne]['wall'], st['fixed_point_passes']) + ', '.join('%s %.6g' % kv for kv in out.items()))
        jsave('exudyn_S.json', {str(k): v for k, v in Sres.items()})
    if 'M' in args.cases:
        Mres = {}
        for ne in args.ne:
            t0 = time.perf_counter(); md = linrot(ne, states[ne])
            Mres[ne] = dict(modes=md, labels=label_modes(md), wall=time.perf_counter() - t0)
            print('M ne=%d (%.1f s): ' % (ne, Mres[ne]['wall']) + ', '.join('%s %.4f' % kv for kv in Mres[ne]['labels'].items()))
        jsave('exudyn_M.json', {str(k): v for k, v in Mres.items()})
    try:
        wfree = [2 * math.pi * f for f in list(jload('exudyn_M.json').values())[0]['labels'].values() if f < 40]
    except Exception:
        wfree = [2 * math.pi * f for f in (7.1, 10.4, 18.6, 25.0)]
    runs = [('T', 0.0)] * ('T' in args.cases) + [('T2', fr) for fr in args.lift] * ('T2' in args.cases)
    if 'T0' in args.cases:   # consistency check: no pitch, no gravity: must stay at S
        # and the time-domain frequencies of the free start-up vibration (flap 1, lag 1 mainly)
        t, Y, info = rotor_run(args.ne_t[0], args.h[0], 0.0, states[args.ne_t[0]], sst, sgnF, sgnM, False, False, 0, args.rec_revs)
        np.savez_compressed(jpath('exudyn_T0.npz'), t=t, Y=Y)
        k = t > t[-1] / 2; fit = harm_fit(t, Y - Y.mean(0), wfree, nh=1, search=False)
        jsave('exudyn_T0.json', dict(mean2=list(Y[k].mean(0)), std2=list(Y[k].std(0)), max=list(np.max(Y, 0)), min=list(np.min(Y, 0)), info=info,
                                     free_hz=[w / 2 / math.pi for w in fit['free_w']], free_amp=[list(a) for a in fit['free_amp']]))
        print('T0 free vibration (Hz, amplitude in tip.disp[2], tip.disp[3]): ' + ', '.join('%.4f (%.2g, %.2g)' % (w / 2 / math.pi, a[7], a[8]) for w, a in zip(fit['free_w'], fit['free_amp'])))
        print('T0 2nd-half mean/std: ' + ', '.join('%s %.6g/%.2g' % (c, a, b) for c, a, b in zip(CH, Y[k].mean(0), Y[k].std(0))))
        print('T0 min/max: ' + ', '.join('%s [%.6g, %.6g]' % (c, a, b) for c, a, b in zip(CH, Y.min(0), Y.max(0))))
    for case, fr in runs:
        for ne in args.ne_t:
            for h in args.h:
                st = states[ne] if not fr else steady(ne, fr * nodal_line_load(ne, strip_load(sst)))[1]
                t, Y, info = rotor_run(ne, h, fr, st, sst, sgnF, sgnM)
                k = t >= info['t_rec'] - 1e-9
                res = summarize(t[k] - t[k][0] + info['t_rec'], Y[k], wfree); res.update(info=info, ne=ne, h=h, lift=fr)
                name = 'exudyn_%s_lift%g_ne%d_h%g.json' % (case, fr, ne, h)
                jsave(name, res); np.savez_compressed(jpath(name.replace('.json', '.npz')), t=t, Y=Y)
                print('%s lift %g ne %d h %g: wall %.1f s, free modes %s Hz' % (case, fr, ne, h, info['wall'], np.round(res['free_hz'], 3)))
                for c in CH:
                    r = res['channels'][c]
                    print('   %-16s mean %12.6g  cos1 %12.6g  sin1 %12.6g  |1| %10.4g  spread %.2g  res %.1e' % (c, r['mean'], r['cos1'], r['sin1'], r['amp1'], r['half_spread1'], r['rel_res']))
# ------------------------------------------------------------------------------ FMU comparisons
rep = ['# coned blade without lift: Exudyn vs FMU (%s %s)' % (args.ffr, ' '.join(args.fmu_param)), '']
if os.path.exists(jpath('exudyn_S.json')):
    Sx = jload('exudyn_S.json'); nes = sorted(int(k) for k in Sx)
    tt, Yf, _ = fmu_run(F, sst, False, False, 0.0, 0.01, outs=list(Sx[str(nes[0])]['out'].keys()))
    Sf = dict(zip(Sx[str(nes[0])]['out'].keys(), Yf[0]))
    jsave('fmu_S.json', Sf)
    rep += ['## S', '', '| output | Exudyn ' + ' | Exudyn '.join('%d el' % n for n in nes) + ' | extrapolated | FMU |', '|---' * (len(nes) + 3) + '|']
    for kk in Sf:
        v = [Sx[str(n)]['out'][kk] for n in nes]
        ext = v[-1] + (v[-1] - v[-2]) / ((nes[-1] / nes[-2]) ** 2 - 1) if len(v) > 1 else v[-1]
        rep.append('| %s | ' % kk + ' | '.join('%.7g' % x for x in v) + ' | %.7g | %.7g |' % (ext, Sf[kk]))
    rep.append('')
if os.path.exists(jpath('exudyn_M.json')):
    Mx = jload('exudyn_M.json'); nes = sorted(int(k) for k in Mx)
    rep += ['## M (Hz)', '', '| mode | ' + ' | '.join('%d el' % n for n in nes) + ' | extrapolated |', '|---' * (len(nes) + 2) + '|']
    for lab in Mx[str(nes[0])]['labels']:
        v = [Mx[str(n)]['labels'].get(lab, float('nan')) for n in nes]
        ext = v[-1] + (v[-1] - v[-2]) / ((nes[-1] / nes[-2]) ** 2 - 1) if len(v) > 1 else v[-1]
        rep.append('| %s | ' % lab + ' | '.join('%.4f' % x for x in v) + ' | %.4f |' % ext)
    rep.append('')
for name in sorted(x for x in os.listdir(args.out) if x.startswith('exudyn_T') and x.endswith('.json') and 'T0' not in x):
    ex = jload(name); case = name.split('_')[1]
    tt, Yf, wall = fmu_run(F, sst, True, True, ex['lift'], args.fmu_revs)
    k = tt >= 4 * Trev - 1e-9
    wf = [2 * math.pi * f for f in ex['free_hz']]
    fr = summarize(tt[k], Yf[k], wf); fr.update(wall=wall)
    jsave(name.replace('exudyn_', 'fmu_'), fr)
    rep += ['## %s, lift %g, Exudyn %d el h %g (wall %.0f s) vs FMU (wall %.1f s); Exudyn free %s Hz, FMU free %s Hz' % (
        case, ex['lift'], ex['ne'], ex['h'], ex['info']['wall'], wall, np.round(ex['free_hz'], 3), np.round(fr['free_hz'], 3)), '',
        '| output | mean Exu | mean FMU | cos1 Exu | sin1 Exu | cos1 FMU | sin1 FMU | \\|1/rev\\| Exu | \\|1/rev\\| FMU | \\|H_f-H_e\\|/\\|H_e\\| | Exu half-record spread |',
        '|---' * 11 + '|']
    for c in CH:
        a, b = ex['channels'][c], fr['channels'][c]
        He, Hf = a['cos1'] - 1j * a['sin1'], b['cos1'] - 1j * b['sin1']
        rep.append('| %s | %.6g | %.6g | %.5g | %.5g | %.5g | %.5g | %.5g | %.5g | %.3f | %.1e |' % (
            c, a['mean'], b['mean'], a['cos1'], a['sin1'], b['cos1'], b['sin1'], abs(He), abs(Hf), abs(Hf - He) / max(abs(He), 1e-300), a['half_spread1']))
    rep.append('')
txt = '\n'.join(rep); print(txt); open(jpath('summary.md'), 'w').write(txt + '\n')
