"""``F18Twin``: N F/A-18s stepped together on arrays, frame by frame as JSBSim steps one.

One :meth:`F18Twin.step` is JSBSim's ``FGFDMExec::Run`` for the project's aircraft, in its
model order, each stage a function of arrays:

1. :meth:`F18Twin._integrate`: ``FGPropagate`` with the integrators the plant runs (JSBSim's
   defaults, which the plant does not change; ``tests/test_twin.py`` reads them from a
   plant): attitude quaternion and body rates by rectangular Euler, inertial velocity by
   Adams-Bashforth 2, inertial position by Adams-Bashforth 3, in the ECI frame;
2. :func:`kinematics`: frames, body velocity and rates relative to the Earth, Euler angles,
   altitude (``FGPropagate`` after its integration);
3. systems: the surface actuators, failures and power levers of the systems XML and the
   turbines of the engine XML (:mod:`nnfc_gym.twin.systems`); the turbines see the current
   frame's Mach, as in JSBSim, whose ``FGPropulsion`` runs after ``FGAuxiliary``;
4. :func:`air_data` (``FGAtmosphere`` + ``FGAuxiliary``: alpha, beta, Mach, qbar; alpha-dot
   from the previous frame's body accelerations) and :func:`accelerations` (J2 gravity, the
   aero and thrust loads of the fused XML kernel, ``FGAccelerations`` with Earth rotation).
   ``nz_g``/``ny_g`` are reported from the previous frame's forces, as JSBSim reports them.

JSBSim's own integrators at its dt (rather than, say, RK4) are the choice for agreement: the
twin then makes the same discretization error, so one step agrees to rounding and runs drift
apart only as the flight itself amplifies rounding. The Earth is JSBSim's rotating WGS84
ellipsoid with J2 gravity (:mod:`nnfc_gym.twin.earth`). Initial conditions are at the
equator (the plant's default and every scenario's).

The per-aircraft stages (:func:`kinematics_rows`, :func:`air_data_rows`, the fused kernel,
:func:`wind_to_body`, :func:`acceleration_rows`, the actuators) are numba functions
(:mod:`nnfc_gym.twin.jit`, the ``twin`` extra); the atmosphere is the plant's own
:func:`nnfc_gym.plant.atmosphere.standard_atmosphere` on arrays.

Units: ft, s, slug, lbf; angles in rad inside, deg where a name says so. Arrays are ``(N,)``
per aircraft, ``(3, N)`` per vector, ``(4, N)`` per quaternion or surface set.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from types import SimpleNamespace

import numpy as np

from nnfc_gym.plant import STATE_FIELDS, SURFACES, F18Model
from nnfc_gym.plant.atmosphere import standard_atmosphere
from nnfc_gym.plant.paths import AIRCRAFT_XML, ENGINE_DIR
from nnfc_gym.twin import earth as E
from nnfc_gym.twin.jit import njit
from nnfc_gym.twin.jit import require as require_numba
from nnfc_gym.twin.kernel import FusedFunctions, function_body
from nnfc_gym.twin.systems import ActuatorState, EngineSystem, SurfaceActuators
from nnfc_gym.twin.turbulence import DrydenTurbulence
from nnfc_gym.units import DEFAULT_DT_S, DEG_PER_RAD, FT_PER_M, G0_FPS2, RAD_PER_DEG
from scenarios.families import ModelUncertainty

STANDARD_GRAVITY_FPS2 = 9.80665 * FT_PER_M
"""JSBSim's ``FGInertial::gAccelReference`` (ft/s^2): the g of ``accelerations/Nz``."""
IC_PASSES = 5
"""Evaluations of an initial condition without given previous-frame accelerations: each
pass feeds alpha-dot and nz the last one's (the plant's repeated ``RunIC`` does the same;
the memory contracts by ~1e-2 a pass), so an accelerating start is at its fixed point."""
CHUNK = 4096
"""Aircraft per block of a step. The per-aircraft stages are compiled loops
(:mod:`nnfc_gym.twin.jit`) that make no temporaries, so blocks only bound the few
``(rows, block)`` arrays between stages; a block of 4,096 spreads the Python per-call cost
over many aircraft (measured on 2 shared cores at N = 4,096, load 5-6, us per aircraft:
blocks of 1,024: 2.5-2.9, 2,048: 2.7-2.8, 4,096: 1.9-2.4)."""
AXES = ("DRAG", "SIDE", "LIFT", "ROLL", "PITCH", "YAW")
INTEGRATORS = {
    "simulation/integrator/rate/rotational": 1,  # rectangular Euler
    "simulation/integrator/rate/translational": 3,  # Adams-Bashforth 2
    "simulation/integrator/position/rotational": 1,  # rectangular Euler
    "simulation/integrator/position/translational": 4,  # Adams-Bashforth 3
}
"""JSBSim's integrator codes the twin implements (JSBSim's defaults)."""


def aero_kernel(model: F18Model, aircraft_xml=AIRCRAFT_XML) -> FusedFunctions:
    """The aircraft XML's six aerodynamic axes as one fused kernel (outputs :data:`AXES`:
    drag, side, lift in lbf, roll, pitch, yaw about the reference point in lbf ft)."""
    root = ET.parse(aircraft_xml).getroot()
    axes = {a.get("name"): a for a in root.find("aerodynamics").findall("axis")}
    outputs = {ax: [function_body(f) for f in axes[ax].findall("function")] for ax in AXES}
    constants = {
        "metrics/Sw-sqft": model.wing_area_ft2,
        "metrics/bw-ft": model.span_ft,
        "metrics/cbarw-ft": model.chord_ft,
    }
    return FusedFunctions(outputs, constants)


def engine_system(model: F18Model, aircraft_xml=AIRCRAFT_XML) -> EngineSystem:
    """The aircraft's engines (``<propulsion>``: one turbine file, direct thrusters along body
    x at ``model.nozzles_from_cg_ft``)."""
    root = ET.parse(aircraft_xml).getroot()
    engines = root.find("propulsion").findall("engine")
    files = {e.get("file") for e in engines}
    for e in engines:
        o = e.find("thruster/orient")
        if o is not None and any(
            float(o.findtext(k, "0")) != 0.0 for k in ("roll", "pitch", "yaw")
        ):
            raise ValueError(f"{aircraft_xml}: a thruster is not along body x")
    if len(files) != 1 or len(engines) != len(model.nozzles_from_cg_ft):
        raise ValueError(f"{aircraft_xml}: engines of one turbine file, one thruster each expected")
    turbine = ENGINE_DIR / f"{files.pop()}.xml"
    return EngineSystem(turbine_xml=turbine, n_engines=len(engines))


def aircraft_mass_slug(aircraft_xml=AIRCRAFT_XML) -> float:
    """The aircraft's mass (slug) as JSBSim's ``FGMassBalance`` sums it: empty weight plus the
    tanks' contents (the plant freezes the fuel), tanks at the CG (so the CG and inertia are
    the empty aircraft's); point masses are not modelled and raise ``ValueError``."""
    root = ET.parse(aircraft_xml).getroot()
    mb = root.find("mass_balance")
    if mb.find("pointmass") is not None:
        raise ValueError(f"{aircraft_xml}: point masses are not modelled by nnfc_gym.twin")
    cg = [float(mb.find("location").findtext(k)) for k in "xyz"]
    weights = [mb.find("emptywt")]
    for t in root.find("propulsion").findall("tank"):
        if [float(t.find("location").findtext(k)) for k in "xyz"] != cg:
            raise ValueError(f"{aircraft_xml}: a tank away from the CG is not modelled")
        weights.append(t.find("contents"))
    if any(w.get("unit", "LBS") != "LBS" for w in weights):
        raise ValueError(f"{aircraft_xml}: weights in LBS expected")
    weight = sum(float(w.text) for w in weights)
    return weight / G0_FPS2


def aero_loads(
    kernel: FusedFunctions, model: F18Model, air, eff_deg, axis_scale=None, rp_from_cg_ft=None
):
    """Aerodynamic force (lbf) and moment about the CG (lbf ft), body axes ``(3, N)``, from
    the fused kernel; the wind-to-body transform and moment transfer of ``FGAerodynamics``
    (and of :meth:`F18Model.aero`, :func:`wind_to_body`). ``axis_scale`` ``(6, N)``
    multiplies the XML's axes (:data:`AXES`) before the transform; ``rp_from_cg_ft``
    ``(3, N)`` (body axes, ft) replaces ``model.rp_from_cg_ft``."""
    n = len(air.mach)
    s = kernel.evaluate(
        {
            "aero/alpha-deg": air.alpha_deg,
            "aero/beta-deg": air.beta_deg,
            "velocities/mach": air.mach,
            "aero/qbar-psf": air.qbar_psf,
            "aero/bi2vel": model.span_ft * air.inv2v,
            "aero/ci2vel": model.chord_ft * air.inv2v,
            "velocities/p-aero-rad_sec": air.pqr_aero[0],
            "velocities/q-aero-rad_sec": air.pqr_aero[1],
            "velocities/r-aero-rad_sec": air.pqr_aero[2],
            "aero/alphadot-rad_sec": air.adot_rad_s,
            "fcs/left-stab-effective-deg": eff_deg[0],
            "fcs/right-stab-effective-deg": eff_deg[1],
            "fcs/rudder-effective-deg": eff_deg[2],
            "fcs/aileron-effective-deg": eff_deg[3],
        },
        n,
    )
    scale = np.ones((6, 1)) if axis_scale is None else np.asarray(axis_scale, dtype=float)
    rp = model.rp_from_cg_ft[:, None] if rp_from_cg_ft is None else rp_from_cg_ft
    trig = np.stack([air.cos_a, air.sin_a, air.cos_b, air.sin_b])
    return wind_to_body(s, scale, trig, np.asarray(rp, dtype=float))


@njit
def wind_to_body(s, scale, trig, rp):
    """Body force (lbf) and moment about the CG (lbf ft), ``(3, N)`` each, of the kernel's
    axes ``s`` (:data:`AXES`, ``(6, N)``) times ``scale`` (``(6, N)`` or ``(6, 1)``), at
    ``trig`` = (cos alpha, sin alpha, cos beta, sin beta) ``(4, N)``, reference point
    ``rp`` ``(3, N)`` or ``(3, 1)`` ft from the CG (body axes): ``FGAerodynamics``."""
    n = s.shape[1]
    f, m = np.empty((3, n)), np.empty((3, n))
    for a in range(n):
        sa_ = a if scale.shape[1] > 1 else 0
        ra = a if rp.shape[1] > 1 else 0
        drag, side, lift = (s[0, a] * scale[0, sa_], s[1, a] * scale[1, sa_],
                            s[2, a] * scale[2, sa_])  # fmt: skip
        ca, sa, cb, sb = trig[0, a], trig[1, a], trig[2, a], trig[3, a]
        fx = ca * cb * -drag - ca * sb * side - sa * -lift
        fy = sb * -drag + cb * side
        fz = sa * cb * -drag - sa * sb * side + ca * -lift
        f[0, a], f[1, a], f[2, a] = fx, fy, fz
        rx, ry, rz = rp[0, ra], rp[1, ra], rp[2, ra]
        m[0, a] = s[3, a] * scale[3, sa_] + (ry * fz - rz * fy)
        m[1, a] = s[4, a] * scale[4, sa_] + (rz * fx - rx * fz)
        m[2, a] = s[5, a] * scale[5, sa_] + (rx * fy - ry * fx)
    return f, m


KIN_ROWS = 9 + 9 + 3 + 3 + 4 + 3 + 3 + 1
"""Rows of :func:`kinematics_rows` after the :data:`earth.LOC_FIELDS`: ti2b, tl2b (row-major),
uvw, pqr, qdot, vned, euler, h_sl_ft."""


@njit
def _put(out, row, a, values):
    """Write a tuple down column ``a`` of ``out`` from ``row``; returns the next row."""
    for v in values:
        out[row, a] = v
        row += 1
    return row


@njit
def kinematics_rows(r_i, v_i, q, w_i):
    """:func:`kinematics` per aircraft into one ``(8 + KIN_ROWS, N)`` array (rows: the
    :data:`earth.LOC_FIELDS`, then as :data:`KIN_ROWS` says)."""
    w = E.OMEGA_EARTH_RAD_S
    out = np.empty((8 + KIN_ROWS, r_i.shape[1]))
    for a in range(r_i.shape[1]):
        loc = E.geodetic1(r_i[0, a], r_i[1, a], r_i[2, a])
        t = E.quat_to_matrix1(q[0, a], q[1, a], q[2, a], q[3, a])
        lb = E.body_from_local1(t, loc[4], loc[5], loc[6], loc[7])
        # v_i - omega x r_i, into body axes
        vx, vy, vz = v_i[0, a] + w * r_i[1, a], v_i[1, a] - w * r_i[0, a], v_i[2, a]
        uvw = (t[0] * vx + t[1] * vy + t[2] * vz, t[3] * vx + t[4] * vy + t[5] * vz,
               t[6] * vx + t[7] * vy + t[8] * vz)  # fmt: skip
        p, qq, r = w_i[0, a], w_i[1, a], w_i[2, a]
        qd = E.quat_dot1(q[0, a], q[1, a], q[2, a], q[3, a], p, qq, r)
        row = _put(out, 0, a, loc)
        row = _put(out, row, a, t)
        row = _put(out, row, a, lb)
        row = _put(out, row, a, uvw)
        row = _put(out, row, a, (p - w * t[2], qq - w * t[5], r - w * t[8]))
        row = _put(out, row, a, qd)
        for c in range(3):  # vned = tl2b^T uvw
            out[row, a] = lb[c] * uvw[0] + lb[3 + c] * uvw[1] + lb[6 + c] * uvw[2]
            row += 1
        row = _put(out, row, a, E.euler_from_matrix1(lb))
        out[row, a] = loc[0] - E.sea_level_radius_ft(loc[2])
    return out


def kinematics(r_i, v_i, q, w_i):
    """Frames and Earth-relative motion of an ECI state (``FGPropagate::Run`` after the
    integration): returns a namespace with ``loc`` (:func:`earth.geodetic1` of the ECI
    position: latitude, radius and altitude do not depend on the Earth's rotation about z, and
    its longitude is then the inertial one, so :func:`earth.tec2l` of it is ECI to local),
    ``ti2b``, ``tl2b`` ``(3, 3, N)``, ``uvw`` (ft/s), ``pqr`` (rad/s), ``qdot``, ``vned``
    (ft/s), ``euler`` (rad), ``h_sl_ft``."""
    rows = kinematics_rows(r_i, v_i, q, w_i)
    n = rows.shape[1]
    return SimpleNamespace(
        loc=dict(zip(E.LOC_FIELDS, rows[:8], strict=True)),
        ti2b=rows[8:17].reshape(3, 3, n), tl2b=rows[17:26].reshape(3, 3, n),
        uvw=rows[26:29], pqr=rows[29:32], qdot=rows[32:36], vned=rows[36:39],
        euler=rows[39:42], h_sl_ft=rows[42],
    )  # fmt: skip


def air_data(k, uvwdot_prev, wind_body_fps=None, turb_pqr_rad_s=None):
    """``FGAtmosphere`` and ``FGAuxiliary`` at kinematics ``k``: ``alpha_deg``, ``beta_deg``,
    ``vt_fps``, ``mach``, ``qbar_psf``, ``adot_rad_s`` (from the previous frame's
    ``uvwdot_prev``), ``gamma_rad``, the trigonometry and ``inv2v`` = 1/(2 Vt) (s/ft)."""
    _, _, rho, a = standard_atmosphere(k.h_sl_ft)
    uvw = k.uvw if wind_body_fps is None else k.uvw - wind_body_fps
    pqr = k.pqr if turb_pqr_rad_s is None else k.pqr - turb_pqr_rad_s
    rows = air_data_rows(uvw, k.vned, uvwdot_prev, rho, a)
    return SimpleNamespace(
        alpha_deg=rows[0], beta_deg=rows[1], vt_fps=rows[2], mach=rows[3], qbar_psf=rows[4],
        adot_rad_s=rows[5], pqr_aero=pqr, inv2v=rows[6], cos_a=rows[7], sin_a=rows[8],
        cos_b=rows[9], sin_b=rows[10], gamma_rad=rows[11],
    )  # fmt: skip


@njit
def air_data_rows(uvw, vned, uvwdot_prev, rho, sound_fps):
    """:func:`air_data`'s per-aircraft part, ``(12, N)``: alpha_deg, beta_deg, vt_fps, mach,
    qbar_psf, adot_rad_s, inv2v, cos_a, sin_a, cos_b, sin_b, gamma_rad (the angles' sines
    and cosines from the velocity components) at air-relative ``uvw`` (ft/s), density
    (slug/ft^3) and speed of sound (ft/s)."""
    out = np.empty((12, uvw.shape[1]))
    for a in range(uvw.shape[1]):
        u, v, w = uvw[0, a], uvw[1, a], uvw[2, a]
        muw = u * u + w * w
        vt2 = muw + v * v
        vt, uw = np.sqrt(vt2), np.sqrt(muw)
        inv_uw, inv_vt = 1.0 / uw, 1.0 / vt
        vn, ve, vd = vned[0, a], vned[1, a], vned[2, a]
        out[0, a] = np.arctan2(w, u) * DEG_PER_RAD
        out[1, a] = np.arctan2(v, uw) * DEG_PER_RAD
        out[2, a] = vt
        out[3, a] = vt / sound_fps[a]
        out[4, a] = 0.5 * rho[a] * vt2
        out[5, a] = (u * uvwdot_prev[2, a] - w * uvwdot_prev[0, a]) / muw
        out[6, a] = 0.5 * inv_vt
        out[7, a], out[8, a] = u * inv_uw, w * inv_uw
        out[9, a], out[10, a] = uw * inv_vt, v * inv_vt
        out[11, a] = np.arctan2(-vd, np.sqrt(vn * vn + ve * ve))
    return out


def accelerations(k, force_lbf, moment_lbf_ft, mass_slug, j, j_inv, r_i, w_i, inertia_scale=None):
    """``FGAccelerations``: body rate derivatives (inertial ``pqridot`` and Earth-relative
    ``pqrdot``, rad/s^2), Earth-relative body acceleration ``uvwdot`` and inertial
    ``uvwidot`` (ft/s^2), and ``body_accel`` = force / mass (ft/s^2), all ``(3, N)``. J2
    gravity is symmetric about the Earth's axis, so it is evaluated in ECI axes directly.
    ``inertia_scale`` ``(N,)``: the inertia tensor is ``inertia_scale * j`` (so
    ``pqridot = j_inv (M - s w x (j w)) / s``)."""
    n = force_lbf.shape[1]
    js = np.ones(n) if inertia_scale is None else np.asarray(inertia_scale, dtype=float)
    rows = acceleration_rows(k.ti2b.reshape(9, n), k.pqr, k.uvw, k.loc["radius_ft"],
                             k.loc["sin_lat_gc"], force_lbf, moment_lbf_ft, mass_slug,
                             np.asarray(j, dtype=float), np.asarray(j_inv, dtype=float),
                             r_i, w_i, js)  # fmt: skip
    return SimpleNamespace(pqridot=rows[0:3], pqrdot=rows[3:6], uvwdot=rows[6:9],
                           uvwidot=rows[9:12], body_accel=rows[12:15])  # fmt: skip


@njit
def acceleration_rows(
    ti2b, pqr, uvw, radius_ft, sin_lat_gc, force, moment, mass, j, j_inv, r_i, w_i, js
):
    """:func:`accelerations` per aircraft, ``(15, N)``: pqridot, pqrdot, uvwdot, uvwidot,
    body_accel (rows of three); ``ti2b`` row-major ``(9, N)``."""  # fmt: skip
    w = E.OMEGA_EARTH_RAD_S
    w2 = w * w
    out = np.empty((15, force.shape[1]))
    for a in range(force.shape[1]):
        p, q, r = w_i[0, a], w_i[1, a], w_i[2, a]
        hx = j[0, 0] * p + j[0, 1] * q + j[0, 2] * r
        hy = j[1, 0] * p + j[1, 1] * q + j[1, 2] * r
        hz = j[2, 0] * p + j[2, 1] * q + j[2, 2] * r
        s = js[a]
        mx = moment[0, a] - (q * hz - r * hy) * s
        my = moment[1, a] - (r * hx - p * hz) * s
        mz = moment[2, a] - (p * hy - q * hx) * s
        for c in range(3):
            out[c, a] = (j_inv[c, 0] * mx + j_inv[c, 1] * my + j_inv[c, 2] * mz) / s
        ox, oy, oz = w * ti2b[2, a], w * ti2b[5, a], w * ti2b[8, a]  # Earth rate, body axes
        out[3, a] = out[0, a] + (q * oz - r * oy)
        out[4, a] = out[1, a] + (r * ox - p * oz)
        out[5, a] = out[2, a] + (p * oy - q * ox)
        bx, by, bz = force[0, a] / mass, force[1, a] / mass, force[2, a] / mass
        gx, gy, gz = E.gravity_j2_fps2(r_i[0, a], r_i[1, a], r_i[2, a], radius_ft[a],
                                       sin_lat_gc[a])  # fmt: skip
        # gravity less the centripetal acceleration omega x (omega x r) = -omega^2 (x, y, 0)
        ex, ey = gx + w2 * r_i[0, a], gy + w2 * r_i[1, a]
        cx, cy, cz = pqr[0, a] + 2.0 * ox, pqr[1, a] + 2.0 * oy, pqr[2, a] + 2.0 * oz
        u, v, ww = uvw[0, a], uvw[1, a], uvw[2, a]
        b, cr = (bx, by, bz), (cy * ww - cz * v, cz * u - cx * ww, cx * v - cy * u)
        for c in range(3):
            out[6 + c, a] = (b[c] - cr[c]) + (ti2b[3 * c, a] * ex + ti2b[3 * c + 1, a] * ey
                                              + ti2b[3 * c + 2, a] * gz)  # fmt: skip
        g = (gx, gy, gz)
        for c in range(3):
            out[9 + c, a] = (ti2b[c, a] * bx + ti2b[3 + c, a] * by + ti2b[6 + c, a] * bz) + g[c]
        out[12, a], out[13, a], out[14, a] = bx, by, bz
    return out


class F18Twin:
    """N F/A-18s as arrays, each stepped as :class:`nnfc_gym.plant.F18Plant` steps its JSBSim
    aircraft (same XML, actuators, failures, Earth and integrators).

    Typical use::

        twin = F18Twin(1024)
        trim = twin.trim(mach=0.6, altitude_ft=10_000.0)           # every aircraft
        stab = trim["stabilator_deg"]
        twin.step(np.stack([stab, stab, np.zeros(twin.n)]))        # one step, (3, N) deg

    Commands are ``(3, N)`` surface positions (deg; left stabilator, right stabilator,
    rudder) into first-order actuators with rate and position limits, and an optional ``(N,)``
    throttle (0..1). :meth:`state_array` gives the plant's :data:`STATE_FIELDS` per aircraft;
    :attr:`report` the same fields as ``(N,)`` arrays. Failures (:meth:`set_effectiveness`,
    :meth:`set_stuck`) are per aircraft, at any time, and act from the next step. Model
    uncertainty (:meth:`set_uncertainty`: aerodynamic axis scales, control power, inertia
    scale, CG shift, actuator bandwidth; :meth:`set_model_uncertainty` for the plant's
    ``ModelUncertainty``) is per aircraft too, for domain randomization.
    """

    def __init__(self, n: int, dt_s: float = DEFAULT_DT_S, model: F18Model | None = None):
        require_numba()
        if int(n) < 1:
            raise ValueError(f"n must be >= 1, got {n!r}")
        self.n = n = int(n)
        self.dt_s = float(dt_s)
        self.model = model or F18Model()
        self.aero = aero_kernel(self.model)
        self.actuators = SurfaceActuators()
        self.engines = engine_system(self.model)
        self.mass_slug = aircraft_mass_slug()
        self._nozzle_y_sum_ft, self._nozzle_z_sum_ft = self.model.nozzles_from_cg_ft[:, 1:].sum(0)
        self._j_inv = np.linalg.inv(self.model.inertia_slug_ft2)
        self.turbulence = DrydenTurbulence(n, self.model.span_ft)
        z3 = np.zeros((3, n))
        self.r_i, self.v_i, self.w_i = z3.copy(), z3.copy(), z3.copy()
        self.q = np.zeros((4, n))
        self.q[0] = 1.0
        self.epa, self.time_s = np.zeros(n), np.zeros(n)
        self.vi_hist = np.zeros((2, 3, n))
        self.uvwidot_hist = z3.copy()
        self.pqridot, self.uvwidot, self.uvwdot, self.body_accel = (z3.copy() for _ in range(4))
        self.pqrdot = z3.copy()
        self.qdot = np.zeros((4, n))
        self.mach = np.zeros(n)
        self.vt_fps = np.zeros(n)
        self.aero_scale = np.ones((6, n))
        self.control_power = np.ones((4, n))
        self.inertia_scale = np.ones(n)
        self.cg_shift_in = np.zeros(n)
        self.actuator_bandwidth = np.ones((4, n))
        self.effectiveness = np.ones((4, n))
        self.stuck = np.zeros((4, n), dtype=bool)
        self.stuck_deg = np.zeros((4, n))
        self.cmd_deg = np.zeros((4, n))
        self.throttle_cmd = np.zeros(n)
        self.act = ActuatorState.settled(np.zeros((4, n)))
        self.pla_state = ActuatorState.settled(np.zeros(n))
        self.surface_deg = np.zeros((4, n))
        self.report = {name: np.zeros(n) for name in STATE_FIELDS}

    # ------------------------------------------------------------------- initial conditions
    def set_initial_condition(
        self, idx=slice(None), *, mach, altitude_ft, heading_deg=0.0, alpha_deg=0.0,
        gamma_deg=0.0, stabilator_deg=0.0, rudder_deg=0.0, throttle=0.0, longitude_deg=0.0,
        passes: int = IC_PASSES,
    ) -> None:  # fmt: skip
        """Put aircraft ``idx`` (indices, a slice or a mask) at an initial condition as the
        plant's ``set_initial_condition`` does: equator, wings level, no sideslip, zero body
        rates, actuators and engines settled at the commands, time 0. Arguments (deg, ft,
        Mach, throttle 0..1) broadcast over the selected aircraft."""
        idx = self.indices(idx)
        m = len(idx)
        mach, h, psi, alpha, gam, stab, rud, thr, lon = (
            np.broadcast_to(np.asarray(v, dtype=float), (m,))
            for v in (mach, altitude_ft, heading_deg, alpha_deg, gamma_deg, stabilator_deg,
                      rudder_deg, throttle, longitude_deg)
        )  # fmt: skip
        vt = mach * standard_atmosphere(h)[3]
        a = alpha * RAD_PER_DEG
        lon_r = lon * RAD_PER_DEG
        self.set_state(
            idx,
            ecef_ft=(E.A_FT + h) * np.stack([np.cos(lon_r), np.sin(lon_r), np.zeros(m)]),
            euler_rad=(np.zeros(m), (alpha + gam) * RAD_PER_DEG, psi * RAD_PER_DEG),
            uvw_fps=np.stack([vt * np.cos(a), np.zeros(m), vt * np.sin(a)]),
            pqr_rad_s=np.zeros((3, m)),
            epa_rad=np.zeros(m),
            cmd_deg=np.stack([stab, stab, rud, np.zeros(m)]),
            throttle=thr,
            passes=passes,
        )

    def set_state(
        self, idx, *, ecef_ft, euler_rad, uvw_fps, pqr_rad_s, epa_rad, cmd_deg, throttle,
        uvwdot_prev_fps2=None, body_accel_prev_fps2=None, time_s=0.0, passes: int = IC_PASSES,
    ) -> None:  # fmt: skip
        """Load a full state into aircraft ``idx`` and evaluate it as JSBSim's ``RunIC``:
        ECEF position (ft, ``(3, m)``), Euler angles (phi, theta, psi rad, local frame), body
        velocity and rates relative to the Earth (ft/s, rad/s), Earth position angle (rad),
        surface commands ``(4, m)`` (deg) and throttle (actuators and engines settled at
        them). ``uvwdot_prev_fps2`` / ``body_accel_prev_fps2`` are what the previous
        evaluation left (alpha-dot and ``nz_g`` use them); by default the state is evaluated
        ``passes`` times (default :data:`IC_PASSES`), each with the last one's, as repeated
        ``RunIC`` does."""
        idx = self.indices(idx)
        ti2ec = E.ti2ec(np.asarray(epa_rad, dtype=float))
        loc = E.geodetic(np.asarray(ecef_ft, dtype=float))
        ti2l = E.mat_mat(E.tec2l(loc), ti2ec)
        q = E.quat_mul(E.matrix_to_quat(ti2l), E.euler_to_quat(*euler_rad))
        r_i = E.mat_vec(E.transpose(ti2ec), ecef_ft)
        ti2b = E.quat_to_matrix(q)
        self.r_i[:, idx] = r_i
        self.v_i[:, idx] = E.mat_vec(E.transpose(ti2b), uvw_fps) + E.omega_cross(r_i)
        self.w_i[:, idx] = pqr_rad_s + E.OMEGA_EARTH_RAD_S * ti2b[:, 2]
        self.q[:, idx] = q
        self.epa[idx] = epa_rad
        self.time_s[idx] = time_s
        self.cmd_deg[:, idx] = cmd_deg
        self.throttle_cmd[idx] = throttle
        first = uvwdot_prev_fps2 is None
        prev = (np.zeros((3, len(idx))),) * 2 if first else (uvwdot_prev_fps2, body_accel_prev_fps2)
        self._frame(idx, settle=True, prev=prev)
        for _ in range(passes - 1 if first else 0):
            self._frame(idx, settle=True, prev=(self.uvwdot[:, idx], self.body_accel[:, idx]))
        self.vi_hist[:, :, idx] = self.v_i[:, idx]
        self.uvwidot_hist[:, idx] = self.uvwidot[:, idx]

    def trim(self, idx=slice(None), *, mach, altitude_ft, heading_deg=0.0, throttle=None):
        """Trim aircraft ``idx`` for wings-level constant-altitude flight and start them
        there: :func:`nnfc_gym.twin.trim.trim_batch` (returns its dict of arrays)."""
        from nnfc_gym.twin.trim import trim_batch

        return trim_batch(self, idx, mach=mach, altitude_ft=altitude_ft,
                          heading_deg=heading_deg, throttle=throttle)  # fmt: skip

    # ---------------------------------------------------------------------------- stepping
    def step(self, surface_cmd_deg, throttle=None) -> None:
        """Advance every aircraft one ``dt_s`` with ``(3, N)`` surface commands (deg: left
        stabilator, right stabilator, rudder) and optionally a new ``(N,)`` throttle (0..1).
        Commands are not checked here (the vector env refuses non-finite ones)."""
        self.cmd_deg[:3] = surface_cmd_deg
        if throttle is not None:
            self.throttle_cmd[:] = np.clip(throttle, 0.0, 1.0)
        self._integrate()
        self.time_s += self.dt_s
        for start in range(0, self.n, CHUNK):
            idx = slice(start, start + CHUNK)
            prev = (self.uvwdot[:, idx], self.body_accel[:, idx].copy())
            self._frame(idx, settle=False, prev=prev)

    def _integrate(self) -> None:
        """``FGPropagate::Run``'s integration (rect. Euler, rect. Euler, AB3, AB2) and EPA."""
        dt = self.dt_s
        self.q = E.normalize_quat(self.q + dt * self.qdot)
        self.w_i = self.w_i + dt * self.pqridot
        v0, v1, v2 = self.v_i, self.vi_hist[0], self.vi_hist[1]
        self.r_i = self.r_i + (1 / 12.0) * dt * (23.0 * v0 - 16.0 * v1 + 5.0 * v2)
        a0, a1 = self.uvwidot, self.uvwidot_hist
        self.v_i = self.v_i + dt * (1.5 * a0 - 0.5 * a1)
        self.vi_hist = np.stack([v0, v1])
        self.uvwidot_hist = a0.copy()  # a0 is overwritten in place by the next frame
        self.epa = self.epa + E.OMEGA_EARTH_RAD_S * dt

    def _frame(self, idx, *, settle: bool, prev) -> None:
        """Everything after the integration for aircraft ``idx``: kinematics, systems, air
        data, loads, accelerations; results stored. ``settle``: actuators as under JSBSim's
        trim status (output = command); ``prev``: (uvwdot, body_accel) of the last frame."""
        k = kinematics(self.r_i[:, idx], self.v_i[:, idx], self.q[:, idx], self.w_i[:, idx])
        wind, turb = self._turbulence(idx, settle, k)
        air = air_data(k, prev[0], wind, turb)
        pos, eff, pla, thrust = self._systems(idx, settle, air.mach, k)
        rp = np.empty((3, len(air.mach)))
        rp[:] = self.model.rp_from_cg_ft[:, None]
        rp[0] += self.cg_shift_in[idx] / 12.0  # the reference point forward = the CG aft
        f_aero, m_aero = aero_loads(self.aero, self.model, air, eff, self.aero_scale[:, idx], rp)
        total = thrust * self.engines.n_engines  # identical engines at one power lever
        f = f_aero.copy()
        f[0] += total
        m = m_aero.copy()  # + sum over nozzles of r x (T, 0, 0) = (0, z T, -y T)
        m[1] += self._nozzle_z_sum_ft * thrust
        m[2] -= self._nozzle_y_sum_ft * thrust
        js = self.inertia_scale[idx]
        acc = accelerations(k, f, m, self.mass_slug, self.model.inertia_slug_ft2,
                            self._j_inv, self.r_i[:, idx], self.w_i[:, idx],
                            None if np.all(js == 1.0) else js)  # fmt: skip
        self.qdot[:, idx] = k.qdot
        for name in ("pqridot", "pqrdot", "uvwidot", "uvwdot", "body_accel"):
            getattr(self, name)[:, idx] = getattr(acc, name)
        self.mach[idx] = air.mach
        self.vt_fps[idx] = air.vt_fps
        self.surface_deg[:, idx] = pos
        self._report(idx, k, air, pos, pla, total, prev[1])

    def _turbulence(self, idx, settle: bool, k):
        """(wind in body axes ft/s, turbulence body rates rad/s) or (None, None) without
        turbulence; an initial condition (``settle``) holds the filters, as ``RunIC``'s
        zero step does."""
        tb = self.turbulence
        if not tb.active:
            return None, None
        if settle:
            xi = tb.xi[:, idx]
            wind_ned, pqr = xi[:3], E.mat_vec(k.tl2b, xi[3:])
        else:
            wind_ned, pqr = tb.step(idx, k.h_sl_ft, self.vt_fps[idx], k.tl2b, self.dt_s)
        return E.mat_vec(k.tl2b, wind_ned), pqr

    def set_turbulence(self, idx, severity_index, wind_speed_20ft_fps, seed=None) -> None:
        """Dryden turbulence (MIL-F-8785C, JSBSim's milspec filters) on aircraft ``idx``:
        probability-of-exceedance ``severity_index`` 0..7 (0 off) and the wind at 20 ft
        (ft/s); the filters restart from rest. ``seed`` reseeds the twin's noise generator."""
        if seed is not None:
            self.turbulence.rng = np.random.default_rng(seed)
        self.turbulence.set(self.indices(idx), severity_index, wind_speed_20ft_fps)

    def _systems(self, idx, settle: bool, mach, k):
        """Surfaces (positions, effective deflections, deg) and engines (pla, thrust of one
        engine lbf) for aircraft ``idx``; the turbines see this frame's ``mach``."""
        a, eng = self.actuators, self.engines
        if settle:
            cmd = self.cmd_deg[:, idx]
            for arr in (self.act.lag_in, self.act.lag_out, self.act.rate_out):
                arr[:, idx] = cmd
            for arr in (self.pla_state.lag_in, self.pla_state.lag_out, self.pla_state.rate_out):
                arr[idx] = self.throttle_cmd[idx]
            out = np.clip(cmd, a.lo_deg, a.hi_deg)
            pos = np.where(self.stuck[:, idx], self.stuck_deg[:, idx], out)
            eff = pos * (self.effectiveness[:, idx] * self.control_power[:, idx])
            pla = np.clip(self.throttle_cmd[idx], eng.lo, eng.hi)
            return pos, eff, pla, eng.thrust_lbf(pla, mach, k.h_sl_ft)
        act = ActuatorState(
            self.act.lag_in[:, idx], self.act.lag_out[:, idx], self.act.rate_out[:, idx]
        )  # views: updated in place
        gain = self.effectiveness[:, idx] * self.control_power[:, idx]
        bw = self.actuator_bandwidth[:, idx]
        bw = None if np.all(bw == 1.0) else bw  # nominal: the (4, 1) coefficients suffice
        pos, eff = a.step(self.cmd_deg[:, idx], act, self.stuck[:, idx], self.stuck_deg[:, idx],
                          gain, self.dt_s, bw)  # fmt: skip
        ps = self.pla_state
        pla_s = ActuatorState(ps.lag_in[idx], ps.lag_out[idx], ps.rate_out[idx])
        pla, thrust = eng.step(self.throttle_cmd[idx], pla_s, mach, k.h_sl_ft, self.dt_s)
        return pos, eff, pla, thrust

    def _report(self, idx, k, air, pos, pla, thrust, body_accel_prev) -> None:
        r = self.report
        phi, theta, psi = k.euler
        pqr = k.pqr * DEG_PER_RAD
        vals = {
            "time_s": self.time_s[idx],
            "p_deg_s": pqr[0], "q_deg_s": pqr[1], "r_deg_s": pqr[2],
            "alpha_deg": air.alpha_deg, "beta_deg": air.beta_deg,
            "phi_deg": phi * DEG_PER_RAD, "theta_deg": theta * DEG_PER_RAD,
            "psi_deg": psi * DEG_PER_RAD,
            "nz_g": -body_accel_prev[2] / STANDARD_GRAVITY_FPS2,
            "ny_g": body_accel_prev[1] / STANDARD_GRAVITY_FPS2,
            "mach": air.mach, "altitude_ft": k.h_sl_ft, "altitude_agl_ft": k.loc["geod_alt_ft"],
            "qbar_psf": air.qbar_psf, "vt_fps": air.vt_fps,
            "gamma_deg": air.gamma_rad * DEG_PER_RAD,
            "alphadot_deg_s": air.adot_rad_s * DEG_PER_RAD,
            "left_stab_deg": pos[0], "right_stab_deg": pos[1], "rudder_deg": pos[2],
            "aileron_deg": pos[3], "throttle_pla_norm": pla, "thrust_lbf": thrust,
        }  # fmt: skip
        for name, v in vals.items():
            r[name][idx] = v

    # ------------------------------------------------------------------------- save/restore
    def _per_aircraft_arrays(self) -> dict[str, np.ndarray]:
        out = {k: v for k, v in vars(self).items()
               if isinstance(v, np.ndarray) and v.shape[-1:] == (self.n,)}  # fmt: skip
        for name in ("act", "pla_state"):
            for k, v in vars(getattr(self, name)).items():
                out[f"{name}.{k}"] = v
        out.update({f"report.{k}": v for k, v in self.report.items()})
        return out

    def save(self, idx) -> dict[str, np.ndarray]:
        """Everything that is aircraft ``idx``'s (state, integrator and actuator memory,
        failures, commands): a copy for :meth:`restore`."""
        idx = self.indices(idx)
        return {k: v[..., idx].copy() for k, v in self._per_aircraft_arrays().items()}

    def restore(self, idx, saved: dict[str, np.ndarray]) -> None:
        """Put aircraft ``idx`` back as :meth:`save` found them."""
        idx = self.indices(idx)
        arrays = self._per_aircraft_arrays()
        for k, v in saved.items():
            arrays[k][..., idx] = v

    # ------------------------------------------------------------------------------ failures
    def set_effectiveness(self, idx, surface: str, multiplier) -> None:
        """Scale a surface's aerodynamic effect on aircraft ``idx`` (1 healthy, 0.7 = 30 %
        loss); acts from the next step."""
        m = np.asarray(multiplier, dtype=float)
        if not np.all(np.isfinite(m) & (m >= 0.0) & (m <= 2.0)):
            raise ValueError(f"effectiveness of {surface} must be in [0, 2], got {multiplier!r}")
        self.effectiveness[_surface_index(surface), self.indices(idx)] = m

    def set_stuck(self, idx, surface: str, position_deg=None) -> None:
        """Hold a surface of aircraft ``idx`` at ``position_deg`` (default: where it is now,
        deg); acts from the next step."""
        k, idx = _surface_index(surface), self.indices(idx)
        pos = self.surface_deg[k, idx] if position_deg is None else position_deg
        pos = np.broadcast_to(np.asarray(pos, dtype=float), idx.shape)
        if not np.all(np.isfinite(pos)):
            raise ValueError(f"stuck position of {surface} must be finite, got {position_deg!r}")
        self.stuck_deg[k, idx] = pos
        self.stuck[k, idx] = True

    def set_uncertainty(
        self, idx=slice(None), *, aero_scale=None, control_power=None, inertia_scale=None,
        cg_shift_in=None, actuator_bandwidth=None,
    ) -> None:  # fmt: skip
        """Model uncertainty of aircraft ``idx`` (each knob broadcasts over the selection of
        ``m`` aircraft: a scalar, ``(m,)`` per aircraft, ``(rows, 1)`` per row, ``(rows, m)``;
        a knob left None is unchanged; nominal is 1, or 0 for the CG). Acts from the next
        evaluation, so set it before :meth:`trim` to trim the aircraft as it really is.

        - ``aero_scale`` (dimensionless, ``(6, m)``, rows :data:`AXES`: drag, side, lift,
          roll, pitch, yaw): multiplies each aerodynamic axis of the XML; all six equal is the
          plant's ``metrics/Sw-sqft`` scale (``ModelUncertainty.aero_scale``);
        - ``control_power`` (dimensionless, ``(4, m)``, rows :data:`SURFACES`): multiplies
          each surface's effectiveness on top of any failure (``set_effectiveness``);
        - ``inertia_scale`` (dimensionless, ``(m,)``): multiplies the whole inertia tensor
          (the JSBSim plant has no such knob: its inertias are read-only);
        - ``cg_shift_in`` (in, + aft, ``(m,)``): as the plant's ``ModelUncertainty.cg_shift_in``,
          the aerodynamic reference point moves forward by it; the mass properties and the
          thrust line stay;
        - ``actuator_bandwidth`` (dimensionless, ``(4, m)``, rows :data:`SURFACES`):
          multiplies each surface actuator's first-order bandwidth (rad/s of
          ``f18-fcs.xml``); rate and position limits stay. The plant's
          ``faults.ActuatorBandwidth`` gives the same response while no limit acts.
        """
        idx = self.indices(idx)
        knobs = (("aero_scale", aero_scale, 0.0, 10.0), ("control_power", control_power, 0.0, 2.0),
                 ("inertia_scale", inertia_scale, 1e-3, 1e3),
                 ("cg_shift_in", cg_shift_in, -1e3, 1e3),
                 ("actuator_bandwidth", actuator_bandwidth, 1e-3, 1e3))  # fmt: skip
        for name, value, lo, hi in knobs:
            if value is None:
                continue
            v = np.asarray(value, dtype=float)
            if not np.all(np.isfinite(v) & (v >= lo) & (v <= hi)):
                raise ValueError(f"{name} must be finite in [{lo:g}, {hi:g}], got {value!r}")
            getattr(self, name)[..., idx] = v  # (m,) broadcasts over the rows

    def set_model_uncertainty(self, idx, u: ModelUncertainty) -> None:
        """The plant's :class:`scenarios.families.ModelUncertainty` on aircraft ``idx``: its
        ``aero_scale`` on all six axes, ``control_power`` and ``actuator_bandwidth`` on the
        three action surfaces (the aileron stays nominal, as in ``nnfc_gym.faults``),
        ``cg_shift_in`` as is; the inertia stays nominal."""
        cp = np.ones(4)
        cp[:3] = u.control_power
        bw = np.ones(4)
        bw[:3] = u.actuator_bandwidth
        self.set_uncertainty(idx, aero_scale=u.aero_scale, control_power=cp[:, None],
                             inertia_scale=1.0, cg_shift_in=u.cg_shift_in,
                             actuator_bandwidth=bw[:, None])  # fmt: skip

    def clear_failures(self, idx=slice(None)) -> None:
        """Restore every surface of aircraft ``idx`` to healthy."""
        idx = self.indices(idx)
        self.effectiveness[:, idx] = 1.0
        self.stuck[:, idx] = False
        self.stuck_deg[:, idx] = 0.0

    # --------------------------------------------------------------------------------- state
    def state_array(self) -> np.ndarray:
        """``(N, len(STATE_FIELDS))`` float64: the plant's :data:`STATE_FIELDS` per aircraft
        (units in the names), as of the last step or initial condition."""
        r = self.report
        r["latitude_deg"], r["longitude_deg"] = E.lat_lon_deg(E.eci_to_ecef(self.r_i, self.epa))
        return np.stack([r[name] for name in STATE_FIELDS], axis=1)

    def indices(self, idx) -> np.ndarray:
        """The aircraft indices (int array) a selection ``idx`` names: a slice, a sequence of
        indices or a boolean mask over the ``n`` aircraft, as numpy indexes them."""
        return np.arange(self.n)[idx]


def _surface_index(surface: str) -> int:
    try:
        return SURFACES.index(surface)
    except ValueError:
        raise ValueError(f"unknown surface {surface!r}; expected one of {SURFACES}") from None
