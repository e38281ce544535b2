#!/usr/bin/env python3
# Peer check of docs/theory.md §6.1 (swept-tip strip, issue 12); not run by CI (about 1 min per
# case on 2 cores). Venv: pip install exudyn==1.13.6 numpy scipy. Example:
#   python tests/peers/swept_strip_exudyn.py --sweep 45 --rpm 750 --ne 40 --out out/s45_750
"""Independent Exudyn (1.13.6) computation of the natural frequencies of a rotating thin
aluminium strip with a swept tip, modelled with ObjectBeamGeometricallyExact elements
(2-node, Euler-parameter rigid-body nodes, shear made very stiff -> Euler-Bernoulli).

Geometry (rotating hub frame, z = shaft, omega = +Omega e_z, blade along +x):
  root clamped at (R0, 0, 0), R0 = 0.0635 m; straight to x = R0 + 0.8001; outer 0.1524 m swept
  back (toward -y) in the rotor plane by the sweep angle Lambda.  The section (chord in the
  rotor plane, thickness along z) turns with the axis about z.
  The kink is modelled exactly: two nodes at the kink point, one with the straight orientation
  (end of the straight part), one with the swept orientation (start of the swept part), tied by
  an ObjectJointGeneric with all 6 axes locked (rotationMarker1 = R_z(+Lambda), so the two joint
  frames coincide in the reference configuration).  Every element thus has node triads aligned
  with its own axis (stress-free reference = straight element).

Method (time domain, linear free vibration about the steady rotating state):
  1. Steady state: static solve of the blade clamped at the root, loaded by the nodal
     centrifugal forces Omega^2 * (consistent nodal mass share) * (in-plane position), updated
     from the current positions by a fixed-point loop (converges in a few passes).  By symmetry
     the steady state is planar (in the rotor plane); section rotary inertia gives no steady
     moment (omega along a principal axis of every section).
  2. Dynamic model: rigid hub (revolute z joint to ground, hub rate held at Omega by a
     velocity-level coordinate constraint), blade root clamped to the hub by ObjectJointGeneric.
     Initial state = steady deformed state + rigid-body rotation velocities (v = Omega e_z x p,
     node angular velocity Omega e_z) + a small smooth velocity perturbation (Gaussian bumps in
     flap velocity v_z, twist rate about the local axis, in-plane lateral velocity).
  3. Free response integrated by GeneralizedAlpha, h = 0.5 ms, rho_inf = 0.5 (with rho_inf >= 0.6
     or GA = 1e10 Exudyn's Newton diverges at many steps under rotation; a few divergences remain
     and Exudyn halves the step there -> the signals are resampled onto the uniform grid).  The
     integrator's period error (about -1.2 % at 100 Hz) and its numerical damping are removed with
     a calibration map f_true -> f_num built from 1-DOF oscillator runs through the same solver.
     All terms of the full nonlinear equations are present: centrifugal stiffening/softening,
     Coriolis, section gyroscopic and 'propeller' (tennis-racket) moments.
  4. Every node's position and rotation matrix are recorded and transformed into the rotating
     hub frame: flap w = dz, in-plane lateral v, axial u (relative to the local steady axis),
     twist phi (rotation about the local steady axis), flap-bending rotation beta (about the local
     in-plane normal), lag rotation gamma (about z).  Velocities by central differences.
  5. Frequencies: eigensystem realisation (ERA) on the energy-weighted velocity channels,
     separately for the out-of-plane family (w, phi) and the in-plane family (v, u), which are
     exactly decoupled about the planar steady state.  Each mode also identified on the first half
     of the record: the difference is reported (identification uncertainty); components that are
     damped, unstable between the two records or at sum/difference frequencies of the other family
     (quadratic coupling) are flagged.
  6. Mode type by strain-energy shares (flap bending EI_flap beta'^2 vs torsion GJ phi'^2; lag vs
     axial), kinetic-energy shares also given.  Note: with a swept tip, a twist of the straight part
     moves the tip in z, so 'torsion' modes (by strain energy) are 'flap' by kinetic energy.
  --eig 1: Exudyn ComputeODE2Eigenvalues of the reference state (exact linear result at 0 rpm).
  --linrot 1: ComputeLinearizedSystem of the steady rotating state, transformed to the rotating
     frame (M, D + 2 M T', K + dM/dq a + D T' + M T''), constraint-nullspace projection, complex
     eigenvalues.  Agrees with the time domain to <0.1 % for flap/lag modes; torsion ~0.4 % low
     (some rotational-inertia/constraint terms are missing in Exudyn's linearisation).  Cheap, so
     it is used for the 80-element mesh check (see final_table.py).

Usage:  python swept_strip_exudyn.py --sweep 45 --rpm 750 --ne 40 --out out/s45_750.json
"""
import argparse, json, math, os, sys, time
import numpy as np
import faulthandler; faulthandler.dump_traceback_later(int(os.environ.get("EXU_TB", "100000")), repeat=True)

p = argparse.ArgumentParser()
p.add_argument('--sweep', type=float, default=0.0, help='sweep angle Lambda [deg] (tip swept back, toward -y)')
p.add_argument('--rpm', type=float, default=750.0)
p.add_argument('--ne', type=int, default=40, help='total number of elements')
p.add_argument('--nsw', type=int, default=-1, help='elements on the swept part (default round(ne*0.1524/0.9525))')
p.add_argument('--h', type=float, default=5e-4, help='time step [s]')
p.add_argument('--T', type=float, default=-1, help='length of the free response [s] (default 2.5 s, 4 s at 0 rpm)')
p.add_argument('--rho', type=float, default=0.5, help='GeneralizedAlpha spectral radius (rho_inf >= 0.6 gives Newton failures at 750 rpm)')
p.add_argument('--GA', type=float, default=1e8, help='shear stiffness GA_y = GA_z [N] (1e10: Newton fails under rotation)')
p.add_argument('--amp', type=float, default=1.0, help='scale of the velocity perturbation')
p.add_argument('--fmax', type=float, default=250.0, help='report modes below this frequency [Hz]')
p.add_argument('--linrot', type=int, default=0, help='also: snapshot linearisation (ComputeLinearizedSystem) of the steady rotating state transformed to the rotating frame (experimental)')
p.add_argument('--eig', type=int, default=0, help='also Exudyn ComputeODE2Eigenvalues (valid at 0 rpm only)')
p.add_argument('--node', default='EP', choices=['EP', 'LG'], help='beam nodes: Euler parameters or rotation vector (Lie group)')
p.add_argument('--relTol', type=float, default=1e-8)
p.add_argument('--absTol', type=float, default=1e-5, help='Newton absolute tolerance (residual floor from round-off ~1e-6)')
p.add_argument('--out', default='out/result.json')
args = p.parse_args()
if args.T <= 0:
    args.T = 2.5 if args.rpm > 0 else 4.0

import exudyn as exu
from exudyn.utilities import *  # noqa: F401,F403
from scipy.optimize import least_squares

# ----------------------------------------------------------------------------- data (SI)
m = 0.109027            # kg/m
EI_flap = 0.633870      # N m^2, bending out of the rotor plane (about the chord axis = local y)
EI_lag = 159.705        # N m^2, in-plane bending (about the thickness axis = local z)
GJ = 0.918807           # N m^2
EA = 2.97052e6          # N
m_etaeta = 2.32649e-8   # kg m, about the chord axis (flap rotary), = int rho z^2
m_xixi = 5.86164e-6     # kg m, about the thickness axis, = int rho y^2
Jxx = m_etaeta + m_xixi  # polar
R0 = 0.0635             # hub radius
Ls, Lw = 0.8001, 0.1524  # straight / swept lengths
L = Ls + Lw
Lam = math.radians(args.sweep)
Om = args.rpm * 2 * math.pi / 60.0
ne = args.ne
nsw = args.nsw if args.nsw > 0 else int(round(ne * Lw / L))
nst = ne - nsw


def section():
    sec = exu.BeamSection()
    # strain vector [Gamma_x, Gamma_y, Gamma_z, kappa_x, kappa_y, kappa_z]; kappa_y: bending in local z (flap)
    sec.stiffnessMatrix = np.diag([EA, args.GA, args.GA, GJ, EI_flap, EI_lag])
    # inertia per length about the axis: [[J_xx (polar), 0, 0], [0, int rho z^2, 0], [0, 0, int rho y^2]]
    sec.inertia = np.diag([Jxx, m_etaeta, m_xixi])
    sec.massPerLength = m
    return sec


def Rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.], [s, c, 0.], [0., 0., 1.]])


# ----------------------------------------------------------------------------- geometry
# node list: straight nodes 0..nst (node nst at the kink, straight triad), then swept nodes
# nst+1 .. nst+1+nsw (node nst+1 at the kink, swept triad).  s = arc length from the root.
kink = np.array([R0 + Ls, 0., 0.])
eSw = Rz(-Lam) @ np.array([1., 0., 0.])
nodes_geo = []   # (position, rotation matrix, arc length)
for i in range(nst + 1):
    nodes_geo.append((np.array([R0 + Ls * i / nst, 0., 0.]), np.eye(3), Ls * i / nst))
for j in range(nsw + 1):
    nodes_geo.append((kink + eSw * Lw * j / nsw, Rz(-Lam), Ls + Lw * j / nsw))
iK0, iK1 = nst, nst + 1
elems = [(i, i + 1) for i in range(nst)] + [(nst + 1 + j, nst + 2 + j) for j in range(nsw)]
NN = len(nodes_geo)
sarr = np.array([g[2] for g in nodes_geo])
# tributary length of each node (duplicate kink nodes share) for energy weighting
lw = np.zeros(NN)
for a, b in elems:
    le = sarr[b] - sarr[a]
    lw[a] += le / 2; lw[b] += le / 2


def build(static, init=None, Omega=0.0):
    """static: blade clamped to ground, centrifugal nodal loads (returned). Otherwise: hub +
    clamp, initial state 'init' = list of (coordinates(7), velocities(7)) per node."""
    SC = exu.SystemContainer(); mbs = SC.AddSystem()
    oGround = mbs.AddObject(ObjectGround())
    sec = section()
    nds = []
    for k, (pos, R, s) in enumerate(nodes_geo):
        ntype = 'EP' if static else args.node      # static solves always with Euler-parameter nodes
        rot = RotationMatrix2EulerParameters(R) if ntype == 'EP' else RotationMatrix2RotationVector(R)
        kw = dict(referenceCoordinates=list(pos) + list(rot))
        if init is not None:
            kw['initialCoordinates'] = list(init[k][0]); kw['initialVelocities'] = list(init[k][1])
        nds.append(mbs.AddNode(NodeRigidBodyEP(**kw) if ntype == 'EP' else NodeRigidBodyRotVecLG(**kw)))
    for a, b in elems:
        le = float(np.linalg.norm(nodes_geo[b][0] - nodes_geo[a][0]))
        mbs.AddObject(ObjectBeamGeometricallyExact(nodeNumbers=[nds[a], nds[b]], length=le, sectionData=sec,
                                                   visualization=VObjectBeamGeometricallyExact(show=False)))
    # exact kink: rigid 6-DOF tie of the two kink nodes
    mK0 = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nds[iK0]))
    mK1 = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nds[iK1]))
    mbs.AddObject(ObjectJointGeneric(markerNumbers=[mK0, mK1], constrainedAxes=[1] * 6,
                                     rotationMarker0=np.eye(3), rotationMarker1=Rz(Lam),
                                     visualization=VObjectJointGeneric(show=False)))
    mRoot = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nds[0]))
    out = dict(SC=SC, mbs=mbs, nodes=nds)
    if static:
        mG = mbs.AddMarker(MarkerBodyRigid(bodyNumber=oGround, localPosition=[R0, 0, 0]))
        mbs.AddObject(ObjectJointGeneric(markerNumbers=[mG, mRoot], constrainedAxes=[1] * 6,
                                         visualization=VObjectJointGeneric(show=False)))
        loads = []
        for k in range(NN):
            mk = mbs.AddMarker(MarkerNodePosition(nodeNumber=nds[k]))
            loads.append(mbs.AddLoad(LoadForceVector(markerNumber=mk, loadVector=[0., 0., 0.])))
        out['loads'] = loads
        mT = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nds[-1]))
        out['torque_tip'] = mbs.AddLoad(LoadTorqueVector(markerNumber=mT, loadVector=[0., 0., 0.], bodyFixed=True))
    elif os.environ.get('EXU_NOHUB', '0') == '1' and args.node == 'EP':
        # no hub body: the root node's 7 coordinates follow the rigid rotation (ep0 left to the
        # EP normalisation constraint): x = R0 cos(Om t) - R0, y = R0 sin(Om t), z = 0,
        # ep1 = ep2 = 0, ep3 = sin(Om t / 2)  (coordinates are relative to the reference)
        nGround = mbs.AddNode(NodePointGround(referenceCoordinates=[0, 0, 0]))
        mGc = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nGround, coordinate=0))
        offs = {0: (lambda t: R0 * math.cos(Omega * t) - R0, lambda t: -R0 * Omega * math.sin(Omega * t)),
                1: (lambda t: R0 * math.sin(Omega * t), lambda t: R0 * Omega * math.cos(Omega * t)),
                2: (lambda t: 0., lambda t: 0.), 4: (lambda t: 0., lambda t: 0.), 5: (lambda t: 0., lambda t: 0.),
                6: (lambda t: math.sin(Omega * t / 2), lambda t: 0.5 * Omega * math.cos(Omega * t / 2))}
        for ci, (f, ft) in offs.items():
            mc = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nds[0], coordinate=ci))
            mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mGc, mc], offset=0.,
                          offsetUserFunction=(lambda f: (lambda mbs, t, itemNumber, lOffset: f(t)))(f),
                          offsetUserFunction_t=(lambda ft: (lambda mbs, t, itemNumber, lOffset: ft(t)))(ft),
                          visualization=VCoordinateConstraint(show=False)))
        out['hub'] = None
    else:
        nGround = mbs.AddNode(NodePointGround(referenceCoordinates=[0, 0, 0]))
        mGround = mbs.AddMarker(MarkerBodyRigid(bodyNumber=oGround, localPosition=[0, 0, 0]))
        nHub = mbs.AddNode(NodeRigidBodyRxyz(referenceCoordinates=[0] * 6, initialVelocities=[0, 0, 0, 0, 0, Omega]))
        oHub = mbs.AddObject(ObjectRigidBody(nodeNumber=nHub, mass=10., inertia=[1., 1., 1., 0, 0, 0]))
        mHub = mbs.AddMarker(MarkerBodyRigid(bodyNumber=oHub, localPosition=[0, 0, 0]))
        mHubR = mbs.AddMarker(MarkerBodyRigid(bodyNumber=oHub, localPosition=[R0, 0, 0]))
        mbs.AddObject(ObjectJointRevoluteZ(markerNumbers=[mGround, mHub], visualization=VRevoluteJointZ(show=False)))
        mGc = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nGround, coordinate=0))
        mHubAngle = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nHub, coordinate=5))
        if os.environ.get('EXU_HUBPOS', '0') == '1':
            # hub angle prescribed at position level: theta = Omega t
            mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mGc, mHubAngle], offset=0.,
                                                    offsetUserFunction=lambda mbs, t, itemNumber, lOffset: Omega * t,
                                                    offsetUserFunction_t=lambda mbs, t, itemNumber, lOffset: Omega,
                                                    visualization=VCoordinateConstraint(show=False)))
        else:
            mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[mGc, mHubAngle], offset=Omega, velocityLevel=True,
                                                    visualization=VCoordinateConstraint(show=False)))
        mbs.AddObject(ObjectJointGeneric(markerNumbers=[mHubR, mRoot], constrainedAxes=[1] * 6,
                                         visualization=VObjectJointGeneric(show=False)))
        out['hub'] = nHub
    return out


def quiet(s):
    s.solution.file.write = False
    s.show.computationTime = False
    s.staticSolver.verboseMode = int(os.environ.get("EXUV", "0"))
    s.timeIntegration.verboseMode = int(os.environ.get("EXUT", "0"))
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse


# ----------------------------------------------------------------------------- 1. steady state
t_start = time.perf_counter()
S = build(static=True)
mbsS = S['mbs']; mbsS.Assemble()
ss = exu.SimulationSettings(); quiet(ss)
ss.staticSolver.newton.relativeTolerance = 1e-9
ss.staticSolver.newton.absoluteTolerance = 1e-4


def node_state(mbs, nds):
    P = np.array([mbs.GetNodeOutput(n, exu.OutputVariableType.Position) for n in nds])
    Rm = np.array([np.array(mbs.GetNodeOutput(n, exu.OutputVariableType.RotationMatrix)).reshape(3, 3) for n in nds])
    C = np.array([mbs.GetNodeOutput(n, exu.OutputVariableType.Coordinates) for n in nds])
    return P, Rm, C


P = np.array([g[0] for g in nodes_geo])
n_fp = 0
if Om > 0:
    for it in range(60):
        F = np.zeros((NN, 3))
        for a, b in elems:     # consistent nodal centrifugal forces (linear interpolation of position)
            le = sarr[b] - sarr[a]
            ra = np.array([P[a, 0], P[a, 1], 0.]); rb = np.array([P[b, 0], P[b, 1], 0.])
            F[a] += m * le * Om ** 2 * (ra / 3 + rb / 6)
            F[b] += m * le * Om ** 2 * (ra / 6 + rb / 3)
        for k in range(NN):
            mbsS.SetLoadParameter(S['loads'][k], 'loadVector', list(F[k]))
        ok = mbsS.SolveStatic(ss, showHints=True)
        Pn, Rm, C = node_state(mbsS, S['nodes'])
        dP = np.max(np.abs(Pn - P)); P = Pn; n_fp += 1
        if not ok:
            raise RuntimeError('static solve failed')
        if dP < 1e-12 and it > 0:
            break
Pst, Rst, Cst = node_state(mbsS, S['nodes'])
tip_static = Pst[-1] - nodes_geo[-1][0]
print('steady state: %d fixed-point passes, tip displacement (m) %s' % (n_fp, np.array2string(tip_static, precision=6)))

# ----------------------------------------------------------------------------- 2. dynamic model
A = args.amp
# Perturbation = release from a slightly deflected static state (consistent with the beam
# kinematics, so the very stiff shear terms are not excited): the steady centrifugal loads
# plus small point loads: flap forces (z) at s = 0.55 L and at the tip, a torque about the local
# axis at the tip, an in-plane lateral force at s = 0.5 L.  The dynamic run starts from this
# state with the rigid-rotation velocities (v = Omega e_z x p, omega = Omega e_z).
def node_at(sv):
    return int(np.argmin([abs(sarr[k] - sv) if k != iK1 else 1e9 for k in range(NN)]))
kz1, kz2, ky, kt = node_at(0.55 * L), NN - 1, node_at(0.5 * L), NN - 1
fz = 0.02 if Om == 0 else 0.2     # flap loads x10 when rotating (centrifugal stiffening: keep the response well above the noise)
pert = {kz1: np.array([0., 0., fz]), kz2: np.array([0., 0., -0.6 * fz])}
ey = {ky: 0.5}
for k, f in pert.items():
    mbsS.SetLoadParameter(S['loads'][k], 'loadVector', list(np.array(mbsS.GetLoadParameter(S['loads'][k], 'loadVector')) + A * f))
e_ax_t = Rst[ky] @ np.array([1., 0., 0.]); n_t = np.cross(np.array([0., 0., 1.]), e_ax_t)
mbsS.SetLoadParameter(S['loads'][ky], 'loadVector', list(np.array(mbsS.GetLoadParameter(S['loads'][ky], 'loadVector')) + A * 0.5 * n_t))
mbsS.SetLoadParameter(S['torque_tip'], 'loadVector', [A * 0.004, 0., 0.])     # body-fixed: about local x (axis)
mbsS.SolveStatic(ss, showHints=True)
Pp, Rp, Cp = node_state(mbsS, S['nodes'])
ez = np.array([0., 0., 1.])
init = []
for k in range(NN):
    v = Om * np.cross(ez, Pp[k])
    if args.node == 'EP':
        ep = np.array(Cp[k][3:7]) + np.array(RotationMatrix2EulerParameters(nodes_geo[k][1]))
        rot_t = AngularVelocity2EulerParameters_t(Om * ez, ep)     # global angular velocity -> EP rates
        init.append((list(Cp[k]), list(v) + list(rot_t)))
    else:
        rot_t = Rp[k].T @ (Om * ez)                                 # LG nodes: local angular velocity
        rv = RotationMatrix2RotationVector(Rp[k]) - RotationMatrix2RotationVector(nodes_geo[k][1])
        init.append((list(Cp[k][0:3]) + list(rv), list(v) + list(rot_t)))
D = build(static=False, init=init, Omega=Om)
mbs = D['mbs']
sP = [mbs.AddSensor(SensorNode(nodeNumber=n, storeInternal=True, outputVariableType=exu.OutputVariableType.Position)) for n in D['nodes']]
sR = [mbs.AddSensor(SensorNode(nodeNumber=n, storeInternal=True, outputVariableType=exu.OutputVariableType.RotationMatrix)) for n in D['nodes']]
sH = mbs.AddSensor(SensorNode(nodeNumber=D['hub'] if D['hub'] is not None else D['nodes'][0], storeInternal=True,
                              outputVariableType=exu.OutputVariableType.Coordinates))
mbs.Assemble()

eig_hz = None
linrot_hz = None
if args.linrot and args.node == 'EP':
    # Linearisation about the steady state, transformed to the rotating frame.  In the inertial
    # description q(t) = q_s(t) + T(t) x (x: perturbation in rotating-frame coordinates; T(0)=I,
    # displacement blocks rotate with R_z(Om t), Euler-parameter blocks with the left quaternion
    # product by q_z(Om t)) the linearised equations M dq'' + D dq' + K dq = 0 become, at t = 0,
    # M x'' + (D + 2 M T') x' + (K + D T' + M T'') x = 0  (time invariant in the rotating frame).
    init_s = []
    for k in range(NN):
        ep = np.array(Cst[k][3:7]) + np.array(RotationMatrix2EulerParameters(nodes_geo[k][1]))
        init_s.append((list(Cst[k]), list(Om * np.cross(np.array([0., 0., 1.]), Pst[k])) + list(AngularVelocity2EulerParameters_t(Om * np.array([0., 0., 1.]), ep))))
    DL = build(static=False, init=init_s, Omega=Om); mL = DL['mbs']; mL.Assemble()
    sl = exu.SimulationSettings(); quiet(sl)
    Ml, Kl, Dl, Cl, Nl = mL.ComputeLinearizedSystem(sl, projectIntoConstraintNullspace=False, returnConstraintJacobian=True, returnConstraintNullspace=True)
    Ml, Kl, Dl = np.array(Ml), np.array(Kl), np.array(Dl)
    n2 = Ml.shape[0]
    T1 = np.zeros((n2, n2)); T2 = np.zeros((n2, n2))
    Lp = 0.5 * np.array([[0, 0, 0, -1], [0, 0, -1, 0], [0, 1, 0, 0], [1, 0, 0, 0.]])
    for k in range(NN):
        idx = list(mL.systemData.GetNodeLTGODE2(DL['nodes'][k]))
        ix, iy = idx[0], idx[1]
        T1[ix, iy] = -Om; T1[iy, ix] = Om; T2[ix, ix] = -Om ** 2; T2[iy, iy] = -Om ** 2
        ie = idx[3:7]
        T1[np.ix_(ie, ie)] = Om * Lp; T2[np.ix_(ie, ie)] = -0.25 * Om ** 2 * np.eye(4)
    if DL['hub'] is not None:
        idx = list(mL.systemData.GetNodeLTGODE2(DL['hub']))
        ix, iy = idx[0], idx[1]
        T1[ix, iy] = -Om; T1[iy, ix] = Om; T2[ix, ix] = -Om ** 2; T2[iy, iy] = -Om ** 2
    # stiffness from the configuration dependence of the mass matrix, d(M(q) a)/dq at the steady
    # acceleration a = T'' q-part (rigid rotation: a_u = -Om^2 (x, y, 0), a_ep = -Om^2/4 ep);
    # ComputeLinearizedSystem's K does not contain it (it matters for the Euler-parameter blocks)
    q0 = np.array(mL.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial))
    qref = np.zeros(n2); aL = np.zeros(n2)
    for k in range(NN):
        idx = list(mL.systemData.GetNodeLTGODE2(DL['nodes'][k]))
        ep = np.array(Cst[k][3:7]) + np.array(RotationMatrix2EulerParameters(nodes_geo[k][1]))
        aL[idx[3:7]] = -0.25 * Om ** 2 * ep
        aL[idx[0]] = -Om ** 2 * Pst[k][0]; aL[idx[1]] = -Om ** 2 * Pst[k][1]
    Kmass = np.zeros((n2, n2))
    if Om > 0:
        epidx = [i for k in range(NN) for i in list(mL.systemData.GetNodeLTGODE2(DL['nodes'][k]))[3:7]]
        eps = 1e-6
        for j in epidx:
            cols = []
            for sgn in (1, -1):
                qq = q0.copy(); qq[j] += sgn * eps
                mL.systemData.SetODE2Coordinates(list(qq), configuration=exu.ConfigurationType.Initial)
                Mj = np.array(mL.ComputeLinearizedSystem(sl)[0])
                cols.append(Mj @ aL)
            Kmass[:, j] = (cols[0] - cols[1]) / (2 * eps)
        mL.systemData.SetODE2Coordinates(list(q0), configuration=exu.ConfigurationType.Initial)
    if os.environ.get('EXU_NOKMASS') == '1':
        Kmass[:] = 0
    Mr, Dr, Kr = Ml, Dl + 2 * Ml @ T1, Kl + Kmass + Dl @ T1 + Ml @ T2
    Nn = np.array(Nl)
    Cm = np.array(Cl)
    # nullspace of the constraint Jacobian (rows = constraints) in the ODE2 coordinates
    Cq = Cm[:n2, :].T if Cm.shape[0] >= n2 and Cm.shape[0] != Cm.shape[1] else Cm
    Uc, Sc, Vc = np.linalg.svd(Cq)
    rk = int(np.sum(Sc > 1e-10 * Sc[0]))
    Nsp = Vc[rk:].T
    Mp, Dp, Kp = Nsp.T @ Mr @ Nsp, Nsp.T @ Dr @ Nsp, Nsp.T @ Kr @ Nsp
    nn_ = Mp.shape[0]
    Aq = np.block([[np.zeros((nn_, nn_)), np.eye(nn_)], [-np.linalg.solve(Mp, Kp), -np.linalg.solve(Mp, Dp)]])
    lam = np.linalg.eigvals(Aq)
    fr = np.sort(np.abs(lam[np.imag(lam) > 1e-6].imag) / (2 * np.pi))
    linrot_hz = [float(x) for x in fr[fr > 0.5][:16]]
    print('linearised rotating-frame frequencies (Hz):', ' '.join('%.4f' % x for x in linrot_hz))
    print('  shapes M %s C %s N %s, constraint rank %d, max |Re lambda| %.2e' % (Ml.shape, Cm.shape, Nn.shape, rk, np.max(np.abs(lam.real))))
if args.eig:
    # snapshot linearisation of the initial state (meaningful at 0 rpm only)
    se = exu.SimulationSettings(); quiet(se)
    DE = build(static=False, init=init, Omega=Om); DE['mbs'].Assemble()    # separate copy (eig alters the system)
    fr, _ = DE['mbs'].ComputeODE2Eigenvalues(se, useSparseSolver=False, convert2Frequencies=True, ignoreAlgebraicEquations=False)
    fr = np.array(fr); eig_hz = [float(x) for x in fr[fr > 0.5][:12]]
    print('ComputeODE2Eigenvalues (Hz):', ' '.join('%.4f' % x for x in eig_hz))

sd = exu.SimulationSettings(); quiet(sd)
h = args.h
sd.timeIntegration.numberOfSteps = int(round(args.T / h))
sd.timeIntegration.endTime = args.T
sd.timeIntegration.generalizedAlpha.spectralRadius = args.rho
sd.timeIntegration.newton.relativeTolerance = args.relTol
sd.timeIntegration.newton.absoluteTolerance = args.absTol
sd.timeIntegration.newton.useModifiedNewton = False
sd.timeIntegration.reuseConstantMassMatrix = bool(int(os.environ.get('EXU_REUSEM', '1')))
sd.timeIntegration.newton.numericalDifferentiation.forODE2 = bool(int(os.environ.get('EXU_NUMDIFF', '0')))
sd.timeIntegration.newton.maxIterations = 25
sd.timeIntegration.generalizedAlpha.useIndex2Constraints = bool(int(os.environ.get('EXU_IDX2', '0')))
sd.solution.sensors.writePeriod = h
t_build = time.perf_counter() - t_start
if os.environ.get('EXU_DYNONLY') == '1':
    ok = mbs.SolveDynamic(sd, solverType=exu.DynamicSolverType.GeneralizedAlpha); print('dyn only', ok); sys.exit(0)
t0 = time.perf_counter()
ok = mbs.SolveDynamic(sd, solverType=exu.DynamicSolverType.GeneralizedAlpha)
t_dyn = time.perf_counter() - t0
print('SolveDynamic ok=%s, %d steps of %g s, wall %.1f s (setup+static %.1f s)' % (ok, sd.timeIntegration.numberOfSteps, h, t_dyn, t_build))

# ----------------------------------------------------------------------------- 3. signals in the hub frame
Hd = mbs.GetSensorStoredData(sH)
t = Hd[:, 0]
th = Hd[:, 6] if D['hub'] is not None else 2 * np.arcsin(np.clip(Hd[:, 7], -1, 1))   # hub angle (root EP: sin(th/2))
if D['hub'] is None:
    th = np.unwrap(2 * np.arctan2(Hd[:, 7], Hd[:, 4] + 1.0))
hub_err = float(np.max(np.abs(th - Om * t)))
Nt = len(t)
W = np.zeros((Nt, NN)); PHI = np.zeros((Nt, NN)); V = np.zeros((Nt, NN)); U = np.zeros((Nt, NN))
BET = np.zeros((Nt, NN)); GAM = np.zeros((Nt, NN))   # flap-bending rotation (about local in-plane normal), lag rotation (about z)
c, s_ = np.cos(th), np.sin(th)
for k in range(NN):
    Pk = mbs.GetSensorStoredData(sP[k])[:, 1:4]
    Rk = mbs.GetSensorStoredData(sR[k])[:, 1:10].reshape(-1, 3, 3)
    # to hub frame: x_r = Rz(th)^T x
    pr = np.stack([c * Pk[:, 0] + s_ * Pk[:, 1], -s_ * Pk[:, 0] + c * Pk[:, 1], Pk[:, 2]], axis=1)
    RzT = np.zeros((Nt, 3, 3)); RzT[:, 0, 0] = c; RzT[:, 0, 1] = s_; RzT[:, 1, 0] = -s_; RzT[:, 1, 1] = c; RzT[:, 2, 2] = 1
    Rr = RzT @ Rk
    dR = Rr @ Rst[k].T                       # incremental rotation (hub-frame axes)
    dth = 0.5 * np.stack([dR[:, 2, 1] - dR[:, 1, 2], dR[:, 0, 2] - dR[:, 2, 0], dR[:, 1, 0] - dR[:, 0, 1]], axis=1)
    e_ax = Rst[k] @ np.array([1., 0., 0.]); n_perp = np.cross(ez, e_ax)
    d = pr - Pst[k]
    W[:, k] = d[:, 2]; V[:, k] = d @ n_perp; U[:, k] = d @ e_ax; PHI[:, k] = dth @ e_ax
    BET[:, k] = dth @ n_perp; GAM[:, k] = dth[:, 2]
# drop the root node (clamped) and the duplicated kink node
keep = [k for k in range(1, NN) if k != iK1]


def peaks(Y, dt, fmax, rel=1e-7, nmax=14):
    """Initial frequency guesses: maxima of the summed Hann-windowed power spectrum that are the
    largest within +-3/T (rejects window side lobes), above rel * max, at most nmax strongest."""
    nfft = 1 << int(math.ceil(math.log2(8 * len(Y))))
    win = np.hanning(Y.shape[0])[:, None]
    Pw = np.sum(np.abs(np.fft.rfft((Y - Y.mean(0)) * win, nfft, axis=0)) ** 2, axis=1)
    f = np.fft.rfftfreq(nfft, dt)
    Tr = len(Y) * dt
    m = int(math.ceil(3.0 / Tr / (f[1] - f[0])))
    idx = [i for i in range(m, len(f) - m) if f[i] < fmax and f[i] > 0.6 / Tr and Pw[i] == Pw[i - m:i + m + 1].max()]
    Pm = max(Pw[i] for i in idx)
    idx = sorted([i for i in idx if Pw[i] > rel * Pm], key=lambda i: -Pw[i])[:nmax]
    return sorted(f[i] for i in idx), f[1] - f[0]


def fit(Y, tt, f0):
    """VarPro: damped sinusoids exp(-sig_k t) (a cos + b sin)(2 pi f_k t), with f_k, sig_k common
    to all columns of Y (the integrator's small numerical damping makes sig_k > 0)."""
    tt = tt - tt[0]
    K = len(f0)
    def basis(pv):
        cols = [np.ones_like(tt)]
        for k in range(K):
            wk = 2 * np.pi * pv[k]; ek = np.exp(-pv[K + k] * tt)
            cols += [ek * np.cos(wk * tt), ek * np.sin(wk * tt)]
        return np.array(cols).T
    def res(pv):
        B = basis(pv)
        C, *_ = np.linalg.lstsq(B, Y, rcond=None)
        return (B @ C - Y).ravel()
    sol = least_squares(res, np.concatenate([np.array(f0), np.zeros(K)]), x_scale='jac', xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=300 * (2 * K + 1))
    pv = sol.x
    B = basis(pv); C, *_ = np.linalg.lstsq(B, Y, rcond=None)
    rel_res = float(np.linalg.norm(B @ C - Y) / np.linalg.norm(Y - Y.mean(0)))
    amps = [C[1 + 2 * k] - 1j * C[2 + 2 * k] for k in range(K)]   # complex amplitude per channel per mode
    return pv[:K], pv[K:], amps, rel_res


def ga_calibration(h, rho, fmax):
    """Map true frequency -> frequency (and decay rate) produced by Exudyn's GeneralizedAlpha
    with step h and spectral radius rho, from 1-DOF oscillator runs (same solver).  Used to
    remove the integrator's period error from the identified frequencies."""
    ftab = np.concatenate([np.linspace(0.5, 20, 6), np.geomspace(25, fmax, 30)])
    fnum, snum = [], []
    for f in ftab:
        SC = exu.SystemContainer(); mb = SC.AddSystem()
        w = 2 * np.pi * f
        n = mb.AddNode(NodePoint(referenceCoordinates=[0, 0, 0], initialVelocities=[1, 0, 0]))
        mb.AddObject(MassPoint(mass=1., nodeNumber=n))
        mn = mb.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=0))
        mg = mb.AddMarker(MarkerNodeCoordinate(nodeNumber=mb.AddNode(NodePointGround()), coordinate=0))
        mb.AddObject(CoordinateSpringDamper(markerNumbers=[mg, mn], stiffness=w * w))
        sn = mb.AddSensor(SensorNode(nodeNumber=n, storeInternal=True, outputVariableType=exu.OutputVariableType.Displacement))
        mb.Assemble()
        sc = exu.SimulationSettings(); quiet(sc)
        Tc = max(0.2, 6.0 / f)
        sc.timeIntegration.numberOfSteps = int(round(Tc / h)); sc.timeIntegration.endTime = Tc
        sc.solution.sensors.writePeriod = h
        sc.timeIntegration.generalizedAlpha.spectralRadius = rho
        sc.timeIntegration.newton.relativeTolerance = 1e-13; sc.timeIntegration.newton.useModifiedNewton = False
        sc.linearSolver.solverType = exu.LinearSolverType.EigenDense
        mb.SolveDynamic(sc, solverType=exu.DynamicSolverType.GeneralizedAlpha)
        d = mb.GetSensorStoredData(sn)
        fk, sk, _, _ = fit(d[10:, 1:2], d[10:, 0], [f])     # skip the start (spurious root decays)
        fnum.append(abs(fk[0])); snum.append(sk[0])
    return ftab, np.array(fnum), np.array(snum)


def era(Y, dt, order_max=60, p=80):
    """Eigensystem realisation (Juang & Pappa) on the free response Y (Nt x r): discrete
    eigenvalues z_k -> frequency angle(z)/(2 pi dt) and decay -ln|z|/dt, then complex
    amplitudes per channel by linear least squares.  Free of nonlinear optimisation."""
    Nt, r = Y.shape
    q = Nt - p - 1
    H0 = np.zeros((p * r, q)); H1 = np.zeros((p * r, q))
    for i in range(p):
        H0[i * r:(i + 1) * r] = Y[i:i + q].T
        H1[i * r:(i + 1) * r] = Y[i + 1:i + 1 + q].T
    Uh, Sh, Vh = np.linalg.svd(H0, full_matrices=False)
    n = int(min(order_max, np.sum(Sh > 1e-7 * Sh[0])))
    Si = 1 / np.sqrt(Sh[:n])
    A = (Si[:, None] * Uh[:, :n].T) @ H1 @ (Vh[:n].T * Si[None, :])
    z = np.linalg.eigvals(A)
    z = z[np.imag(z) > 1e-9]                     # one of each conjugate pair
    f = np.angle(z) / (2 * np.pi * dt); sig = -np.log(np.abs(z)) / dt
    # amplitudes: Y_n ~ c0 + sum_k (a_k z_k^n + conj)
    nn = np.arange(Nt)[:, None]
    Bz = np.exp(nn * np.log(z)[None, :])
    B = np.hstack([np.ones((Nt, 1)), Bz, np.conj(Bz)])
    C, *_ = np.linalg.lstsq(B, Y.astype(complex), rcond=None)
    res = float(np.linalg.norm(np.real(B @ C) - Y) / np.linalg.norm(Y - Y.mean(0)))
    K = len(z)
    amps = [2 * C[1 + k] for k in range(K)]
    return f, sig, amps, res, n


def strain_energy(shape_a, shape_b, stiff):
    """sum over elements of stiff/l |shape_b - shape_a|^2 (shapes: complex amplitude per node)"""
    return float(sum(stiff / (sarr[b] - sarr[a]) * abs(shape_b[b] - shape_a[a]) ** 2 for a, b in elems))


def analyse(blocks, weights, names, fmax_fit, half=False, strain=None):
    """blocks: list of (Nt x nk) arrays; weights: sqrt of energy weights per block column."""
    Y = np.hstack([B * wgt[None, :] for B, wgt in zip(blocks, weights)])
    if half:
        Y = Y[:Y.shape[0] // 2]
    sc = np.max(np.abs(Y)); Y = Y / sc
    # reduce the channels to the dominant principal components; mode shapes mapped back
    Um, Sm, Vt = np.linalg.svd(Y - Y.mean(0), full_matrices=False)
    r = int(min(np.sum(Sm > 1e-7 * Sm[0]), 24))
    Yr = Um[:, :r] * Sm[None, :r]
    fs, sg, amps_r, rr, n = era(Yr, h)
    amps = [a @ Vt[:r] for a in amps_r]
    # strain-energy shares from the full nodal rotation/displacement signals projected onto the
    # identified modes (strain: list of (name, array Nt x NN, stiffness))
    Useg = [dict() for _ in fs]
    if strain is not None:
        Nt_ = Y.shape[0]
        z = np.exp((-sg + 2j * np.pi * fs) * h)
        Bz = np.exp(np.arange(Nt_)[:, None] * np.log(z)[None, :])
        B = np.hstack([np.ones((Nt_, 1)), Bz, np.conj(Bz)])
        Bp = np.linalg.pinv(B)
        for nm, X, stf in strain:
            Cx = Bp @ X[:Nt_].astype(complex)
            for k in range(len(fs)):
                Useg[k][nm] = strain_energy(Cx[1 + k], Cx[1 + k], stf)
    modes = []
    ncol = [B.shape[1] for B in blocks]
    for fk, sk, ak, us in zip(fs, sg, amps, Useg):
        parts, o = [], 0
        for nb in ncol:
            parts.append(float(np.sum(np.abs(ak[o:o + nb]) ** 2))); o += nb
        tot = sum(parts)
        fr = [x / tot for x in parts]
        fcor = float(np.interp(fk, CAL[1], CAL[0]))      # remove the integrator's period error
        sig_cor = sk - float(np.interp(fcor, CAL[0], CAL[2]))   # decay beyond the integrator's own
        md = dict(f_num=float(fk), f=fcor, decay_num=float(sk), decay_excess=float(sig_cor),
                  energy_frac=dict(zip(names, fr)), type=names[int(np.argmax(fr))], amp=float(math.sqrt(tot)))
        if us:
            ut = sum(us.values())
            md['strain_frac'] = {k2: v / ut for k2, v in us.items()}
            md['type'] = max(md['strain_frac'], key=md['strain_frac'].get)   # classify by strain energy
        modes.append(md)
    # keep physical (lightly damped, significant) components
    amax = max(md['amp'] for md in modes)
    modes = [md for md in modes if md['amp'] > 1e-4 * amax and abs(md['decay_excess']) < 2.0 + 0.01 * 2 * np.pi * md['f'] and md['f'] < fmax_fit]
    modes.sort(key=lambda md: md['f'])
    return modes, rr, n


t_cal = time.perf_counter()
CAL = ga_calibration(h, args.rho, 1.2 * 2.2 * args.fmax)
assert np.all(np.diff(CAL[1]) > 0)
t_cal = time.perf_counter() - t_cal
dtt = np.diff(t)
nonuniform = bool(np.max(np.abs(dtt - h)) > 1e-9)
if nonuniform:
    # Exudyn reduced the step after a Newton divergence at some steps: resample onto the uniform
    # grid (cubic spline; error ~ (w h)^4/384 < 1e-4 up to 200 Hz)
    from scipy.interpolate import CubicSpline
    tq, iq = np.unique(np.round(t, 12), return_index=True)
    print('WARNING: non-uniform sensor sampling (%d samples, dt in [%.3g, %.3g]); resampling onto the %g s grid'
          % (len(t), dtt.min(), dtt.max(), h))
    tu = np.arange(0, tq[-1] + 1e-12, h)
    W, PHI, V, U, BET, GAM = [CubicSpline(tq, X[iq], axis=0)(tu) for X in (W, PHI, V, U, BET, GAM)]
    t = tu; Nt = len(t)
np.savez_compressed(os.path.splitext(args.out)[0] + '_signals.npz', t=t, W=W, PHI=PHI, V=V, U=U, BET=BET, GAM=GAM, s=sarr, keep=np.array(keep))

# The fits use velocity channels (central differences of the sampled displacements/rotations):
# with sqrt(mass) weights their squares are kinetic energies, and higher modes (weakly excited
# in displacement by the static-release start) gain weight omega.  The central-difference factor
# sin(w h)/(w h) is common to all channels of a mode (no effect on frequencies or energy fractions).
amp0 = dict(tip_flap=float(np.max(np.abs(W[:, -1]))), tip_twist=float(np.max(np.abs(PHI[:, -1]))), tip_lag=float(np.max(np.abs(V[:, -1]))))
def cdiff(X):
    return (X[2:] - X[:-2]) / (2 * h)
W, PHI, V, U, BET, GAM = cdiff(W), cdiff(PHI), cdiff(V), cdiff(U), cdiff(BET), cdiff(GAM)
t = t[1:-1]; Nt = len(t)
# out-of-plane family: flap w (weight sqrt(m l)), twist phi (weight sqrt(Jxx l))
wm = np.sqrt(m * lw[keep]); wj = np.sqrt(Jxx * lw[keep])
t_fit = time.perf_counter()
SOP = [('flap', BET, EI_flap), ('torsion', PHI, GJ)]
SIP = [('lag', GAM, EI_lag), ('axial', U, EA)]
op_modes, op_rr, op_n = analyse([W[:, keep], PHI[:, keep]], [wm, wj], ['flap', 'torsion'], 1.5 * args.fmax, strain=SOP)
ip_modes, ip_rr, ip_n = analyse([V[:, keep], U[:, keep]], [wm, wm], ['lag', 'axial'], 1.5 * args.fmax, strain=SIP)
# first half of the record only, as an uncertainty estimate of the identification
op_h, _, _ = analyse([W[:, keep], PHI[:, keep]], [wm, wj], ['flap', 'torsion'], 1.5 * args.fmax, half=True)
ip_h, _, _ = analyse([V[:, keep], U[:, keep]], [wm, wm], ['lag', 'axial'], 1.5 * args.fmax, half=True)
for full, hf in ((op_modes, op_h), (ip_modes, ip_h)):
    for md in full:
        d = [abs(x['f'] - md['f']) for x in hf]
        md['f_halfrecord_diff'] = float(min(d)) if d else float('nan')
# flag components at sum/difference frequencies of the other family's modes (quadratic
# geometric coupling, e.g. flap foreshortening showing up in the in-plane channels)
def flag_combos(modes, other, tol=0.15):
    if not other:
        for md in modes: md['combination'] = False
        return
    fo = [md['f_num'] for md in other if md['amp'] > 1e-3 * max(x['amp'] for x in other)]
    for md in modes:
        combos = [(a, b) for i, a in enumerate(fo) for b in fo[i:] if min(abs(md['f_num'] - (a + b)), abs(md['f_num'] - abs(a - b))) < tol]
        md['combination'] = bool(combos)
for md in op_modes + ip_modes:
    md['reliable'] = bool(md['f_halfrecord_diff'] < 0.1 and abs(md['decay_excess']) < 1.0)   # stable between full and half record, (almost) undamped
def strong(ms):
    a = max(x['amp'] for x in ms) if ms else 1.
    return [x for x in ms if x['amp'] > 0.05 * a]
flag_combos(ip_modes, strong(op_modes)); flag_combos(op_modes, strong(ip_modes))
allm = [dict(md, family='out-of-plane') for md in op_modes] + [dict(md, family='in-plane') for md in ip_modes]
allm = [md for md in allm if md['f'] < args.fmax and md['amp'] > 1e-6]
for md in allm:
    md['rel_amp'] = md['amp'] / max(x['amp'] for x in allm if x['family'] == md['family'])
allm.sort(key=lambda md: md['f'])
real = [md for md in allm if md['reliable'] and not (md['combination'] and md['rel_amp'] < 0.05) and md['rel_amp'] > 5e-3]
flaps = [md['f'] for md in real if md['type'] == 'flap']
tors = [md['f'] for md in real if md['type'] == 'torsion']
lags = [md['f'] for md in real if md['type'] == 'lag']
summary = dict(sweep_deg=args.sweep, rpm=args.rpm, Omega=Om, ne=ne, n_straight=nst, n_swept=nsw,
               h=h, T=args.T, rho_inf=args.rho, GA=args.GA, relTol=args.relTol,
               fft_resolution_Hz=float(1 / args.T), steady_tip_disp=[float(x) for x in tip_static],
               hub_angle_err=hub_err, nonuniform_sampling=nonuniform, calibration_wall_s=t_cal, fit_rel_residual=dict(out_of_plane=op_rr, in_plane=ip_rr),
               wall_dynamic_s=t_dyn, wall_setup_static_s=t_build, modes=allm,
               flap=flaps[:5], torsion=tors[:2], lag=lags[:3], exudyn_version=exu.__version__,
               eig_snapshot_Hz=eig_hz, linrot_Hz=linrot_hz,
               max_amp=amp0)
print('\nsweep %g deg, %g rpm, %d elements (%d straight + %d swept), h = %g s, T = %g s' % (args.sweep, args.rpm, ne, nst, nsw, h, args.T))
print('fit residual (rel): out-of-plane %.2e, in-plane %.2e; max tip flap %.2e m, twist %.2e rad, lag %.2e m' % (
    op_rr, ip_rr, amp0['tip_flap'], amp0['tip_twist'], amp0['tip_lag']))
print('%3s %10s %10s %-8s %-13s %s' % ('#', 'f [Hz]', 'f_num', 'type', 'family', 'kinetic (T) and strain (U) energy fractions / half-record diff [Hz] / excess decay [1/s] / rel. amplitude / flags'))
for i, md in enumerate(allm):
    print('%3d %10.4f %10.4f %-8s %-13s %s  %.1e  %.1e  %.1e %s' % (i + 1, md['f'], md['f_num'], md['type'], md['family'],
          'T:' + ' '.join('%s=%.3f' % kv for kv in md['energy_frac'].items()) + ' U:' + ' '.join('%s=%.3f' % kv for kv in md.get('strain_frac', {}).items()),
          md['f_halfrecord_diff'], md['decay_excess'], md['rel_amp'],
          ('COMBINATION ' if md['combination'] else '') + ('' if md['reliable'] else 'unreliable')))
print('flap1/2/3 = %s Hz, torsion1 = %s Hz, lag1 = %s Hz' % (
    ', '.join('%.3f' % x for x in flaps[:3]), ', '.join('%.3f' % x for x in tors[:1]), ', '.join('%.3f' % x for x in lags[:1])))
os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
json.dump(summary, open(args.out, 'w'), indent=1)
print('wrote', args.out)
