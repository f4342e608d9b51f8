"""Batched F/A-18 model evaluator: aerodynamic forces, moments and body angular accelerations.

The controllers' model of the aircraft (NN1's training data, exact inversion). It evaluates the
aerodynamic functions of the shipped JSBSim file ``aircraft/f18/f18.xml`` itself (through
:mod:`nnfc_gym.plant.xmlfunc`), so the model and the simulated aircraft share one source of
truth; ``tests/test_model.py`` holds it to the moments JSBSim computes to 1e-6 relative.

Conventions (US customary; JSBSim's): body axes x forward, y right, z down; angles in degrees
where the name says ``_deg``; rates in rad/s; forces lbf; moments lbf ft about the CG.
Every input of :meth:`F18Model.aero` may be a scalar or an array; all broadcast together.
:meth:`F18Model.aero_points` is the same evaluation at one state on Python floats (the
controllers' per-step path), through the same formulas, so it gives the same numbers.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from nnfc_gym.plant.atmosphere import flight_condition
from nnfc_gym.plant.paths import AIRCRAFT_XML, ENGINES_XML, TURBINE_XML
from nnfc_gym.plant.xmlfunc import Function, Program, function_body, parse_function
from nnfc_gym.units import G0_FPS2

AXES_FORCE = ("DRAG", "SIDE", "LIFT")
AXES_MOMENT = ("ROLL", "PITCH", "YAW")
_AERO_INPUTS = (  # the JSBSim properties of F18Model.aero's inputs, in _env's order
    "aero/alpha-deg",
    "aero/beta-deg",
    "velocities/mach",
    "aero/qbar-psf",
    "velocities/p-aero-rad_sec",
    "velocities/q-aero-rad_sec",
    "velocities/r-aero-rad_sec",
    "fcs/left-stab-effective-deg",
    "fcs/right-stab-effective-deg",
    "fcs/rudder-effective-deg",
    "fcs/aileron-effective-deg",
    "aero/alphadot-rad_sec",
)
_DEFLECTION_ORDER = _AERO_INPUTS[7:10]  # left stab, right stab, rudder (aero_points' order)


@dataclass(frozen=True)
class AeroResult:
    """Aerodynamic loads at a batch of states (each array has the batch shape, last axis 3).

    ``force_body_lbf`` and ``moment_cg_lbf_ft`` are in body axes; ``coeff_force_body`` and
    ``coeff_moment_cg`` are the same normalized by q S (forces) and q S b, q S c, q S b
    (moments: roll, pitch, yaw). ``coeff_moment_rp`` are the moment coefficients about the
    aerodynamic reference point (25.5% MAC), where the HARV data are given."""

    force_body_lbf: np.ndarray
    moment_cg_lbf_ft: np.ndarray
    coeff_force_body: np.ndarray
    coeff_moment_cg: np.ndarray
    coeff_moment_rp: np.ndarray
    cl_cd_cy: np.ndarray  # wind-axis lift, drag, side-force coefficients


class AeroPoint(NamedTuple):
    """:class:`AeroResult` at one state, each field a 3-tuple of Python floats."""

    force_body_lbf: tuple[float, float, float]
    moment_cg_lbf_ft: tuple[float, float, float]
    coeff_force_body: tuple[float, float, float]
    coeff_moment_cg: tuple[float, float, float]
    coeff_moment_rp: tuple[float, float, float]
    cl_cd_cy: tuple[float, float, float]


def turbine_thrust_lbf(idle, mil, aug_table, dry, aug, mil_rating_lbf, max_rating_lbf):
    """Steady thrust of one JSBSim turbine (FGTurbine, augmethod 2), lbf: its normalized
    ``IdleThrust``, ``MilThrust`` and ``AugThrust`` table values, the dry throttle (0..1, the
    settled N2norm) and the afterburner command (0..1). Floats or arrays alike."""
    idle_lbf = mil_rating_lbf * idle
    dry_lbf = idle_lbf + (mil_rating_lbf - idle_lbf) * mil * dry * dry
    return dry_lbf + (max_rating_lbf * aug_table - dry_lbf) * aug


def _axis_total(functions: list[ET.Element]) -> ET.Element:
    """An axis's total as one ``<sum>`` of its functions' bodies, added left to right from 0."""
    total = ET.Element("sum")
    ET.SubElement(total, "value").text = "0"
    total.extend(function_body(f) for f in functions)
    return total


def _inch_loc(el: ET.Element) -> np.ndarray:
    return np.array([float(el.findtext(k)) for k in ("x", "y", "z")])


class F18Model:
    """The F/A-18's aerodynamic and mass model, read from the shipped JSBSim files.

    Attributes (US customary): ``wing_area_ft2``, ``span_ft``, ``chord_ft``, ``weight_lbf``,
    ``mass_slug``, ``inertia_slug_ft2`` (3x3 tensor), ``rp_from_cg_ft`` (aero reference point
    from the CG, body axes), ``nozzles_from_cg_ft`` (2x3).
    """

    def __init__(
        self,
        aircraft_xml: Path = AIRCRAFT_XML,
        engines_xml: Path = ENGINES_XML,
        turbine_xml: Path = TURBINE_XML,
    ):
        root = ET.parse(aircraft_xml).getroot()
        m = root.find("metrics")
        self.wing_area_ft2 = float(m.findtext("wingarea"))
        self.span_ft = float(m.findtext("wingspan"))
        self.chord_ft = float(m.findtext("chord"))
        mb = root.find("mass_balance")
        ixx, iyy, izz, ixy, ixz, iyz = (
            float(mb.findtext(k)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
        )
        # JSBSim default (negated_crossproduct_inertia="true"): the file holds the tensor's
        # off-diagonal elements, -integral(x z dm) etc.
        self.inertia_slug_ft2 = np.array(
            [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float
        )
        self._j_inv = np.linalg.inv(self.inertia_slug_ft2)
        # the weight JSBSim flies: the empty weight and the fuel the tanks hold (the plant
        # freezes the fuel, so this is the weight of the whole flight)
        fuel_lbf = sum(float(t.findtext("contents")) for t in root.iter("tank"))
        self.weight_lbf = float(mb.findtext("emptywt")) + fuel_lbf
        self.mass_slug = self.weight_lbf / G0_FPS2
        cg = _inch_loc(mb.find("location"))
        rp = _inch_loc(m.find("location[@name='AERORP']"))
        self.rp_from_cg_ft = self._structural_to_body(rp - cg)
        self._rp = tuple(self.rp_from_cg_ft.tolist())
        self.nozzles_from_cg_ft = np.array(
            [
                self._structural_to_body(_inch_loc(f.find("location")) - cg)
                for f in root.find("propulsion").findall("engine/thruster")
            ]
        )
        self.axes: dict[str, list[Function]] = {}
        axis_els = {
            a.get("name"): a.findall("function") for a in root.find("aerodynamics").findall("axis")
        }
        for name, fs in axis_els.items():
            self.axes[name] = [parse_function(f) for f in fs]
        if set(self.axes) != set(AXES_FORCE + AXES_MOMENT):
            raise ValueError(f"{aircraft_xml}: expected axes {AXES_FORCE + AXES_MOMENT}")
        self._aero = Program(_axis_total(axis_els[ax]) for ax in AXES_FORCE + AXES_MOMENT)
        self.inputs = frozenset().union(*(f.inputs for fs in self.axes.values() for f in fs))
        eng = ET.parse(engines_xml).getroot()
        fcs = {e.get("name"): e for e in eng.iter("fcs_function")}
        self._turbine_throttle = parse_function(
            fcs["propulsion/turbine-throttle[0]"].find("function")
        )
        tur = ET.parse(turbine_xml).getroot()
        self._mil_rating_lbf = float(tur.findtext("milthrust"))
        self._max_rating_lbf = float(tur.findtext("maxthrust"))
        self._thrust_tables = Program(
            function_body(f)
            for k in ("IdleThrust", "MilThrust", "AugThrust")
            for f in tur.findall("function")
            if f.get("name") == k
        )

    @staticmethod
    def _structural_to_body(d_in: np.ndarray) -> np.ndarray:
        return np.array([-d_in[0], d_in[1], -d_in[2]]) / 12.0

    # ------------------------------------------------------------------------------------------
    def _env(self, vt_fps, *values) -> dict[str, np.ndarray]:
        """The JSBSim property values the aerodynamic functions read: ``values`` in
        :data:`_AERO_INPUTS` order (float arrays), the reference geometry, and the
        ``aero/bi2vel``, ``aero/ci2vel`` factors of the airspeed ``vt_fps``."""
        vt = np.asarray(vt_fps, dtype=float)
        with np.errstate(divide="ignore"):
            inv2v = np.where(vt > 0.05, 0.5 / np.maximum(vt, 0.05), 0.0)
        env = {k: np.asarray(v, dtype=float) for k, v in zip(_AERO_INPUTS, values, strict=True)}
        return self._geometry(env, inv2v)

    def _env_point(self, vt_fps: float, *values: float) -> dict[str, float]:
        """:meth:`_env` at one point, in Python floats."""
        env = dict(zip(_AERO_INPUTS, map(float, values), strict=True))
        return self._geometry(env, 0.5 / vt_fps if vt_fps > 0.05 else 0.0)

    def _geometry(self, env: dict, inv2v) -> dict:
        env["metrics/Sw-sqft"] = self.wing_area_ft2
        env["metrics/bw-ft"] = self.span_ft
        env["metrics/cbarw-ft"] = self.chord_ft
        env["aero/bi2vel"] = self.span_ft * inv2v
        env["aero/ci2vel"] = self.chord_ft * inv2v
        return env

    def _axis_sums(self, slots: list) -> list:
        """Each axis's total (``AXES_FORCE + AXES_MOMENT`` order; lbf, lbf ft) from the
        aerodynamic program's slots (:meth:`~nnfc_gym.plant.xmlfunc.Program.evaluate`)."""
        return [slots[k] for k in self._aero.outputs]

    def _loads(self, sums, ca, sa, cb, sb, qbar_psf) -> tuple:
        """Body forces, moments about the CG and their coefficients (:class:`AeroResult`'s
        fields, each a 3-tuple of components) from the axis totals ``sums`` (lbf, lbf ft;
        :meth:`_axis_sums`), alpha's and beta's cosines and sines and qbar (psf); on floats or
        arrays alike."""
        drag, side, lift, roll, pitch, yaw = sums
        # Wind axes -> body (JSBSim FGAuxiliary Tw2b); wind-axis force vector (-D, Y, -L).
        fw0, fw1, fw2 = -drag, side, -lift
        fx = ca * cb * fw0 - ca * sb * fw1 - sa * fw2
        fy = sb * fw0 + cb * fw1
        fz = sa * cb * fw0 - sa * sb * fw1 + ca * fw2
        a0, a1, a2 = self._rp
        # moment about the CG: about the reference point plus r x F (np.cross's arithmetic)
        m_cg = (roll + (a1 * fz - a2 * fy), pitch + (a2 * fx - a0 * fz), yaw + (a0 * fy - a1 * fx))
        qs = qbar_psf * self.wing_area_ft2
        ref = (qs * self.span_ft, qs * self.chord_ft, qs * self.span_ft)
        return (
            (fx, fy, fz),
            m_cg,
            (fx / qs, fy / qs, fz / qs),
            (m_cg[0] / ref[0], m_cg[1] / ref[1], m_cg[2] / ref[2]),
            (roll / ref[0], pitch / ref[1], yaw / ref[2]),
            (lift / qs, drag / qs, side / qs),
        )

    def aero(
        self,
        *,
        alpha_deg,
        beta_deg,
        mach,
        p_rad_s,
        q_rad_s,
        r_rad_s,
        left_stab_deg,
        right_stab_deg,
        rudder_deg,
        aileron_deg=0.0,
        alphadot_rad_s=0.0,
        altitude_ft=None,
        qbar_psf=None,
        vt_fps=None,
    ) -> AeroResult:
        """Aerodynamic forces and moments about the CG at a batch of states.

        Give either ``altitude_ft`` (standard atmosphere) or both ``qbar_psf`` and ``vt_fps``.
        Rates are aerodynamic body rates (rad/s); deflections are the effective deflections the
        aerodynamics sees (deg; position x effectiveness under a failure). :meth:`aero_points`
        is the same evaluation at one state, in Python floats."""
        if qbar_psf is None or vt_fps is None:
            if altitude_ft is None:
                raise ValueError("give altitude_ft, or both qbar_psf and vt_fps")
            vt_fps, qbar_psf = flight_condition(mach, altitude_ft)
        env = self._env(
            vt_fps, alpha_deg, beta_deg, mach, qbar_psf, p_rad_s, q_rad_s, r_rad_s,
            left_stab_deg, right_stab_deg, rudder_deg, aileron_deg, alphadot_rad_s,
        )  # fmt: skip
        shape = np.broadcast_shapes(*(np.shape(v) for v in env.values()))
        a = np.radians(env["aero/alpha-deg"])
        b = np.radians(env["aero/beta-deg"])
        qbar = env["aero/qbar-psf"]
        with np.errstate(divide="ignore", invalid="ignore"):
            loads = self._loads(
                self._axis_sums(self._aero.evaluate(env)),
                np.cos(a), np.sin(a), np.cos(b), np.sin(b), qbar,
            )  # fmt: skip
        return AeroResult(
            *(np.stack([np.broadcast_to(c, shape) for c in v], axis=-1) for v in loads)
        )

    def aero_points(
        self,
        deflections_deg: Sequence[tuple[float, float, float]],
        *,
        alpha_deg: float,
        beta_deg: float,
        mach: float,
        p_rad_s: float,
        q_rad_s: float,
        r_rad_s: float,
        aileron_deg: float = 0.0,
        alphadot_rad_s: float = 0.0,
        altitude_ft: float | None = None,
        qbar_psf: float | None = None,
        vt_fps: float | None = None,
    ) -> list[AeroPoint]:
        """:meth:`aero` at one flight state for each ``(left stab, right stab, rudder)``
        deflection (deg) of ``deflections_deg``, in Python floats (the per-step path; the same
        formulas and numbers as :meth:`aero`): everything that does not read the deflections
        is evaluated once. Arguments as :meth:`aero`'s, one float each; ``qbar_psf`` must be
        positive."""
        if qbar_psf is None or vt_fps is None:
            if altitude_ft is None:
                raise ValueError("give altitude_ft, or both qbar_psf and vt_fps")
            vt_fps, qbar_psf = (float(v) for v in flight_condition(mach, altitude_ft))
        if not qbar_psf > 0.0:
            raise ValueError(f"aero_points needs qbar_psf > 0, got {qbar_psf}")
        d0, *rest = deflections_deg
        env = self._env_point(
            vt_fps, alpha_deg, beta_deg, mach, qbar_psf, p_rad_s, q_rad_s, r_rad_s,
            *d0, aileron_deg, alphadot_rad_s,
        )  # fmt: skip
        a, b = math.radians(env["aero/alpha-deg"]), math.radians(env["aero/beta-deg"])
        trig = (math.cos(a), math.sin(a), math.cos(b), math.sin(b), env["aero/qbar-psf"])
        base = self._aero.evaluate(env)
        out = [AeroPoint(*self._loads(self._axis_sums(base), *trig))]
        for d in rest:  # only what reads a deflection that differs from d0 is evaluated again
            env.update(zip(_DEFLECTION_ORDER, map(float, d), strict=True))
            changed = frozenset(
                n for n, v, v0 in zip(_DEFLECTION_ORDER, d, d0, strict=True)
                if v != v0 or math.copysign(1.0, v) != math.copysign(1.0, v0)
            )  # fmt: skip
            slots = base.copy()
            self._aero.update(slots, env, changed)
            out.append(AeroPoint(*self._loads(self._axis_sums(slots), *trig)))
        return out

    def _throttle_pos(self, pla_norm) -> tuple:
        """JSBSim turbine throttle of a steady power-lever position: (dry 0..1, afterburner
        0..1), as FGTurbine splits fcs/throttle-pos-norm (augmethod 2)."""
        tp = self._turbine_throttle.evaluate(
            {"propulsion/pla-norm[0]": np.asarray(pla_norm, dtype=float)}
        )
        return np.minimum(tp, 1.0), np.maximum(tp - 1.0, 0.0)

    def thrust_lbf(self, mach, altitude_ft, pla_norm) -> np.ndarray:
        """Total thrust of both engines (lbf) at a steady power-lever position (0..1)."""
        dry, aug = self._throttle_pos(pla_norm)
        return self._thrust(np.asarray(mach, dtype=float), np.asarray(altitude_ft, dtype=float),
                            dry, aug)  # fmt: skip

    def _thrust(self, mach, altitude_ft, dry, aug):
        """:meth:`thrust_lbf` at the turbine throttle ``(dry, aug)`` (:meth:`_throttle_pos`),
        on floats or arrays."""
        tables = self._thrust_tables
        s = tables.evaluate({"velocities/mach": mach, "position/h-sl-ft": altitude_ft})
        idle, mil, aug_t = (s[k] for k in tables.outputs)
        return 2.0 * turbine_thrust_lbf(
            idle, mil, aug_t, dry, aug, self._mil_rating_lbf, self._max_rating_lbf
        )

    def thrust_function(self, pla_norm: float) -> Callable[[float, float], float]:
        """``thrust_lbf(mach, altitude_ft, pla_norm)`` (lbf) at a fixed power-lever position
        as a function of Mach and altitude (ft) for one point at a time, in Python floats
        (the same numbers)."""
        dry, aug = (float(v) for v in self._throttle_pos(pla_norm))
        return lambda mach, altitude_ft: self._thrust(float(mach), float(altitude_ft), dry, aug)

    def thrust_moment_lbf_ft(self, thrust_lbf) -> np.ndarray:
        """Moment about the CG (lbf ft, body axes) of a total thrust split evenly on both
        nozzles, along body x."""
        t = np.asarray(thrust_lbf, dtype=float)[..., None] / len(self.nozzles_from_cg_ft)
        f = np.concatenate([t, np.zeros_like(t), np.zeros_like(t)], axis=-1)
        return sum(np.cross(r, f) for r in self.nozzles_from_cg_ft)

    def angular_accelerations(
        self, moment_lbf_ft: np.ndarray, p_rad_s, q_rad_s, r_rad_s
    ) -> np.ndarray:
        """Body angular accelerations (rad/s^2) from total moments about the CG (lbf ft):
        Euler's equations J w_dot = M - w x (J w) (Earth rotation neglected)."""
        w = np.stack(np.broadcast_arrays(p_rad_s, q_rad_s, r_rad_s), axis=-1).astype(float)
        jw = w @ self.inertia_slug_ft2.T
        return (np.asarray(moment_lbf_ft) - np.cross(w, jw)) @ self._j_inv.T

    def required_moment_coefficients(
        self, omega_dot_rad_s2, p_rad_s, q_rad_s, r_rad_s, qbar_psf, thrust_lbf=0.0
    ) -> np.ndarray:
        """Aerodynamic moment coefficients about the CG (roll, pitch, yaw) that produce the given
        body angular accelerations (rad/s^2): the inverse of :meth:`angular_accelerations`."""
        w = np.stack(np.broadcast_arrays(p_rad_s, q_rad_s, r_rad_s), axis=-1).astype(float)
        m = np.asarray(omega_dot_rad_s2) @ self.inertia_slug_ft2.T + np.cross(
            w, w @ self.inertia_slug_ft2.T
        )
        m = m - self.thrust_moment_lbf_ft(thrust_lbf)
        ref = np.array([self.span_ft, self.chord_ft, self.span_ft])
        return m / (np.asarray(qbar_psf, dtype=float)[..., None] * self.wing_area_ft2 * ref)
