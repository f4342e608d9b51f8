"""The Earth model JSBSim flies the F/A-18 in, on arrays: rotating WGS84 ellipsoid, J2 gravity.

The aircraft file has no ``<planet>`` element, so JSBSim uses its defaults (``FGInertial``):
rotation 7.292115e-5 rad/s, GM 1.40764417572e16 ft^3/s^2, J2 1.08262982e-3, semi-major axis
20925646.32546 ft, semi-minor 20855486.5951 ft, gravity type WGS84 (J2). The twin uses the
same model, not a flat Earth: at the equator the centrifugal term alone is 0.11 ft/s^2
(0.34 % of g), enough to unbalance a trim and drift the altitude by tens of feet in 30 s.

Shapes: a vector is ``(3, N)``, a matrix ``(3, 3, N)`` (rows, columns, aircraft); every
function works on whole batches. Frames and formulas follow JSBSim's ``FGLocation``
(geodetic latitude by Fukushima's one-iteration Halley method), ``FGInertial::GetGravityJ2``
and ``FGPropagate``. Units: ft, s, rad.
"""

from __future__ import annotations

import numpy as np

from nnfc_gym.twin.jit import njit

OMEGA_EARTH_RAD_S = 7.292115e-5
"""Earth rotation rate (rad/s), JSBSim's default."""
GM_FT3_S2 = 14.0764417572e15
"""Earth's gravitational parameter (ft^3/s^2), JSBSim's default (WGS84)."""
J2 = 1.08262982e-03
"""Earth's second zonal harmonic, JSBSim's default (WGS84)."""
A_FT = 20925646.32546
"""WGS84 semi-major axis (ft)."""
B_FT = 20855486.5951
"""WGS84 semi-minor axis (ft)."""
_EC = B_FT / A_FT
_EC2 = _EC * _EC
_E2 = 1.0 - _EC2
_C = A_FT * _E2


def mat_vec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``m @ v`` per aircraft: ``(3, 3, N) x (3, N) -> (3, N)``."""
    return m[:, 0] * v[0] + m[:, 1] * v[1] + m[:, 2] * v[2]


def mat_mat(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` per aircraft: ``(3, 3, N) x (3, 3, N) -> (3, 3, N)``."""
    return a[:, 0, None] * b[None, 0] + a[:, 1, None] * b[None, 1] + a[:, 2, None] * b[None, 2]


def transpose(m: np.ndarray) -> np.ndarray:
    """The transpose of each ``(3, 3)`` matrix (a view)."""
    return m.transpose(1, 0, 2)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` per aircraft, ``(3, N)``."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))  # rows written in place: no stack
    np.subtract(a[1] * b[2], a[2] * b[1], out=out[0])
    np.subtract(a[2] * b[0], a[0] * b[2], out=out[1])
    np.subtract(a[0] * b[1], a[1] * b[0], out=out[2])
    return out


def omega_cross(v: np.ndarray) -> np.ndarray:
    """Earth rate x ``v`` (the rate along ECI/ECEF z), ``(3, N)``."""
    w = OMEGA_EARTH_RAD_S
    out = np.empty(v.shape)
    np.multiply(-w, v[1], out=out[0])
    np.multiply(w, v[0], out=out[1])
    out[2] = 0.0
    return out


def ti2ec(epa_rad: np.ndarray) -> np.ndarray:
    """ECI to ECEF transform at Earth position angles ``epa_rad`` (N,)."""
    c, s = np.cos(epa_rad), np.sin(epa_rad)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.array([[c, s, z], [-s, c, z], [z, z, o]])


def eci_to_ecef(r_i_ft: np.ndarray, epa_rad: np.ndarray) -> np.ndarray:
    """ECEF positions (3, N) of ECI positions at Earth position angles ``epa_rad`` (N,)
    (the rotation :func:`ti2ec`, written out)."""
    c, s = np.cos(epa_rad), np.sin(epa_rad)
    x, y, z = r_i_ft
    return np.stack([c * x + s * y, c * y - s * x, z])


LOC_FIELDS = ("radius_ft", "sin_lat_gc", "cos_lat_gc", "geod_alt_ft", "sin_lat", "cos_lat",
              "sin_lon", "cos_lon")  # fmt: skip
"""The quantities of :func:`geodetic1`, in its order."""


@njit
def geodetic1(x, y, z):
    """Derived location quantities of one ECEF position (ft), as ``FGLocation`` computes
    them, in the order of :data:`LOC_FIELDS`: radius (ft), sine and cosine of the geocentric
    latitude, geodetic altitude (ft), sine and cosine of the geodetic latitude (Fukushima's
    one Halley iteration), sine and cosine of the longitude. The angles themselves (the
    costliest part) are left to :func:`lat_lon_deg`."""
    radius = np.sqrt(x * x + y * y + z * z)
    rxy = np.sqrt(x * x + y * y)
    s0 = abs(z)
    zc = _EC * s0
    c0 = _EC * rxy
    c02, s02 = c0 * c0, s0 * s0
    a02 = c02 + s02
    a0 = np.sqrt(a02)
    a03 = a02 * a0
    s1 = zc * a03 + _C * s02 * s0
    c1 = rxy * a03 - _C * c02 * c0
    cs0c0 = _C * c0 * s0
    b0 = 1.5 * cs0c0 * ((rxy * s0 - zc * c0) * a0 - cs0c0)
    s1 = s1 * a03 - b0 * s0
    cc = _EC * (c1 * a03 - b0 * c0)
    sgn = 1.0 if z >= 0.0 else -1.0  # JSBSim's sign(): +1 at 0
    norm = np.sqrt(s1 * s1 + cc * cc)
    alt = (rxy * cc + s0 * s1 - A_FT * np.sqrt(_EC2 * s1 * s1 + cc * cc)) / norm
    return (radius, z / radius, rxy / radius, alt, sgn * s1 / norm, cc / norm, y / rxy,
            x / rxy)  # fmt: skip


@njit
def _geodetic_rows(ecef_ft):
    out = np.empty((8, ecef_ft.shape[1]))
    for a in range(ecef_ft.shape[1]):
        g = geodetic1(ecef_ft[0, a], ecef_ft[1, a], ecef_ft[2, a])
        for k in range(8):
            out[k, a] = g[k]
    return out


def geodetic(ecef_ft: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`geodetic1` of ECEF positions (3, N): a dict of :data:`LOC_FIELDS` arrays."""
    rows = _geodetic_rows(np.asarray(ecef_ft, dtype=float))
    return dict(zip(LOC_FIELDS, rows, strict=True))


def tec2l(loc: dict[str, np.ndarray]) -> np.ndarray:
    """ECEF to local NED transform at derived locations (from :func:`geodetic`)."""
    sl, cl, so, co = loc["sin_lat"], loc["cos_lat"], loc["sin_lon"], loc["cos_lon"]
    return np.array(
        [
            [-co * sl, -so * sl, cl],
            [-so, co, np.zeros_like(co)],
            [-co * cl, -so * cl, -sl],
        ]
    )


@njit
def body_from_local1(t, sl, cl, so, co):
    """The local-to-body transform ``ti2b @ transpose(ti2l)`` (a row-major 9-tuple) of one
    ECI-to-body transform ``t`` (row-major 9-tuple), with ``ti2l`` the :func:`tec2l` at
    geodetic latitude and inertial longitude sines and cosines, its zero and repeated entries
    multiplied out."""
    a0 = t[0] * co + t[1] * so
    a1 = t[3] * co + t[4] * so
    a2 = t[6] * co + t[7] * so
    return (t[2] * cl - a0 * sl, t[1] * co - t[0] * so, -a0 * cl - t[2] * sl,
            t[5] * cl - a1 * sl, t[4] * co - t[3] * so, -a1 * cl - t[5] * sl,
            t[8] * cl - a2 * sl, t[7] * co - t[6] * so, -a2 * cl - t[8] * sl)  # fmt: skip


def lat_lon_deg(ecef_ft: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Geodetic latitude and longitude (deg) of ECEF positions (3, N), as ``FGLocation``."""
    loc = geodetic(ecef_ft)
    sgn = np.where(ecef_ft[2] >= 0.0, 1.0, -1.0)
    lat = sgn * np.arctan(np.abs(loc["sin_lat"]) / loc["cos_lat"])
    return np.degrees(lat), np.degrees(np.arctan2(ecef_ft[1], ecef_ft[0]))


@njit
def sea_level_radius_ft(cos_lat_gc):
    """Ellipsoid radius (ft) at a geocentric latitude (its cosine):
    ``FGLocation::GetSeaLevelRadius``."""
    c = cos_lat_gc
    return A_FT * _EC / np.sqrt(1.0 - _E2 * c * c)


@njit
def gravity_j2_fps2(x, y, z, radius_ft, sin_lat_gc):
    """Gravitational acceleration (ft/s^2, ECEF axes, a 3-tuple) with J2 at one position (ft):
    ``GetGravityJ2`` (geocentric latitude given by its sine)."""
    s = sin_lat_gc
    adivr = A_FT / radius_ft
    pre = 1.5 * J2 * adivr * adivr
    xy = 1.0 - 5.0 * (s * s)
    zz = 3.0 - 5.0 * (s * s)
    gm_r2 = GM_FT3_S2 / (radius_ft * radius_ft)
    k = -gm_r2 / radius_ft
    return k * ((1.0 + pre * xy) * x), k * ((1.0 + pre * xy) * y), k * ((1.0 + pre * zz) * z)


@njit
def quat_to_matrix1(q0, q1, q2, q3):
    """The transform of one quaternion (``FGQuaternion::GetT``), a row-major 9-tuple: for
    ``qAttitudeECI`` it is ECI to body."""
    q0q0, q1q1, q2q2, q3q3 = q0 * q0, q1 * q1, q2 * q2, q3 * q3
    q0q1, q0q2, q0q3 = q0 * q1, q0 * q2, q0 * q3
    q1q2, q1q3, q2q3 = q1 * q2, q1 * q3, q2 * q3
    return (q0q0 + q1q1 - q2q2 - q3q3, 2.0 * (q1q2 + q0q3), 2.0 * (q1q3 - q0q2),
            2.0 * (q1q2 - q0q3), q0q0 - q1q1 + q2q2 - q3q3, 2.0 * (q2q3 + q0q1),
            2.0 * (q1q3 + q0q2), 2.0 * (q2q3 - q0q1), q0q0 - q1q1 - q2q2 + q3q3)  # fmt: skip


@njit
def quat_to_matrix(q):
    """:func:`quat_to_matrix1` of quaternions (4, N): transforms (3, 3, N)."""
    out = np.empty((3, 3, q.shape[1]))
    for a in range(q.shape[1]):
        t = quat_to_matrix1(q[0, a], q[1, a], q[2, a], q[3, a])
        for k in range(9):
            out[k // 3, k % 3, a] = t[k]
    return out


def matrix_to_quat(m: np.ndarray) -> np.ndarray:
    """Quaternions (4, N) of transforms (3, 3, N): ``FGMatrix33::GetQuaternion`` (its
    ``data[]`` is column-major: ``data[7]`` is ``m[1, 2]``)."""
    t = np.stack(
        [
            1.0 + m[0, 0] + m[1, 1] + m[2, 2],
            1.0 + m[0, 0] - m[1, 1] - m[2, 2],
            1.0 - m[0, 0] + m[1, 1] - m[2, 2],
            1.0 - m[0, 0] - m[1, 1] + m[2, 2],
        ]
    )
    idx = np.argmax(t, axis=0)  # first of equal maxima, as JSBSim's strict '>' scan
    d12, d20, d01 = m[1, 2] - m[2, 1], m[2, 0] - m[0, 2], m[0, 1] - m[1, 0]
    s01, s02, s12 = m[0, 1] + m[1, 0], m[2, 0] + m[0, 2], m[1, 2] + m[2, 1]
    q = np.empty((4, m.shape[-1]))
    with np.errstate(divide="ignore", invalid="ignore"):
        big = 0.5 * np.sqrt(np.maximum(t, 0.0))
        cand = (
            (big[0], 0.25 * d12 / big[0], 0.25 * d20 / big[0], 0.25 * d01 / big[0]),
            (0.25 * d12 / big[1], big[1], 0.25 * s01 / big[1], 0.25 * s02 / big[1]),
            (0.25 * d20 / big[2], 0.25 * s01 / big[2], big[2], 0.25 * s12 / big[2]),
            (0.25 * d01 / big[3], 0.25 * s02 / big[3], 0.25 * s12 / big[3], big[3]),
        )
    for k in range(4):
        sel = idx == k
        for c in range(4):
            q[c, sel] = cand[k][c][sel]
    return q


@njit
def euler_from_matrix1(m):
    """(phi, theta, psi) rad of one local-to-body transform (row-major 9-tuple):
    ``FGMatrix33::GetEuler`` (psi in [0, 2 pi); the gimbal-lock branch is JSBSim's)."""
    d6 = m[2]
    if abs(d6) >= 1.0:
        theta = 0.5 * np.pi if d6 <= -1.0 else -0.5 * np.pi
        return np.arctan2(-m[7], m[4]), theta, 0.0
    psi = np.arctan2(m[1], m[0])
    if psi < 0.0:
        psi += 2.0 * np.pi
    return np.arctan2(m[5], m[8]), np.arcsin(-d6), psi


def euler_to_quat(phi: np.ndarray, theta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """Quaternions (4, N) of Euler angles (rad): ``FGQuaternion(phi, tht, psi)``, normalized."""
    st, ss, sp = np.sin(0.5 * theta), np.sin(0.5 * psi), np.sin(0.5 * phi)
    ct, cs, cp = np.cos(0.5 * theta), np.cos(0.5 * psi), np.cos(0.5 * phi)
    q = np.stack(
        [
            cp * ct * cs + sp * st * ss,
            sp * ct * cs - cp * st * ss,
            cp * st * cs + sp * ct * ss,
            cp * ct * ss - sp * st * cs,
        ]
    )
    return normalize_quat(q)


@njit
def normalize_quat1(q0, q1, q2, q3):
    """``FGQuaternion::Normalize`` of one quaternion: unchanged where the norm is within
    1e-10 of 1 (or 0)."""
    norm = np.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    if norm == 0.0 or abs(norm - 1.0) < 1e-10:
        return q0, q1, q2, q3
    s = 1.0 / norm
    return q0 * s, q1 * s, q2 * s, q3 * s


@njit
def normalize_quat(q):
    """:func:`normalize_quat1` of quaternions (4, N), a new array."""
    out = np.empty((4, q.shape[1]))
    for a in range(q.shape[1]):
        out[0, a], out[1, a], out[2, a], out[3, a] = normalize_quat1(
            q[0, a], q[1, a], q[2, a], q[3, a]
        )
    return out


@njit
def quat_dot1(q0, q1, q2, q3, p, qq, r):
    """Quaternion derivative (a 4-tuple) at body rates ``p, qq, r`` (rad/s):
    ``FGQuaternion::GetQDot``."""
    return (-0.5 * (q1 * p + q2 * qq + q3 * r), 0.5 * (q0 * p - q3 * qq + q2 * r),
            0.5 * (q3 * p + q0 * qq - q1 * r), 0.5 * (-q2 * p + q1 * qq + q0 * r))  # fmt: skip


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Quaternion product ``a * b`` (4, N), JSBSim's convention."""
    return np.stack(
        [
            a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
        ]
    )
