"""Write the JSBSim F/A-18 files of nnfc-gym from the public source data in ``tools/f18_source``.

Run ``python tools/build_f18.py`` after changing a source number or a Mach table here; a test
(``tests/test_aircraft_files.py``) fails when the committed XML differs from what this script
writes, so the XML and its sources never drift apart.

At run time the XML is the single source of truth: JSBSim flies it, and the batched model
evaluator (``nnfc_gym.plant.model``) reads the same aerodynamic functions out of it.

Sources (copied into ``tools/f18_source`` with their README):
- aerodynamics: NASA F/A-18 HARV simulation aerodynamic database (Napolitano, NASA CR-194838;
  Iliff and Wang), 27 angles of attack from -14 to 90 deg, every derivative per degree;
- mass, inertia, geometry, CG and aero reference: Buttrill, Arbuckle and Hoffler, NASA TM-107601;
- F404 maximum-afterburner thrust, engine lag and rate limits: the GE F404 simple real-time model;
- Mach effects: engineering estimates documented next to each table below (the source data are
  low-speed only).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SRC = Path(__file__).resolve().parent / "f18_source"
OUT = ROOT / "nnfc_gym" / "aircraft"

RAD2DEG = 180.0 / math.pi

# ----------------------------------------------------------------------------------------------
# Mach-effect tables (the HARV data have no Mach effects). Each is an engineering estimate whose
# basis is written into the XML next to it.
# ----------------------------------------------------------------------------------------------
MACH_LIFT = [0.0, 0.3, 0.6, 0.8, 0.9, 0.95, 1.0, 1.1, 1.2, 1.4, 1.6]
# Lift-slope factor relative to the low-speed data. Subsonic: DATCOM/Helmbold lift-slope ratio
# for A = 3.5, half-chord sweep 20 deg, kappa = 0.95, normalized at M 0.3 and applied to the
# wing's 60% share of the low-speed slope (LEX vortex lift is taken as incompressible); peak near
# M 0.95; supersonic decay following linear theory (4/sqrt(M^2-1)) blended to fighter data (F-16
# and F/A-18 CL_alpha fall to about 0.8 of the low-speed value by M 1.6).
K_LIFT = [1.0, 1.0, 1.047, 1.113, 1.169, 1.20, 1.17, 1.06, 0.98, 0.86, 0.78]
# The compressibility factor acts on attached-flow lift: full below alpha 10 deg, fading linearly
# to none at 30 deg (separated flow above the stall is not amplified).
FADE_ALPHA = (10.0, 30.0)

MACH_CTRL = [0.0, 0.3, 0.6, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.6]
# All-moving stabilator effectiveness factor: mild subsonic compressibility gain, then the
# transonic loss through M 0.9-1.3 (shock-induced separation on the tail, lower supersonic tail
# lift slope) to about 0.6 past M 1.3 (F-16 Cm_de falls by 35-45% from M 0.8 to 1.2).
K_STAB = [1.0, 1.0, 1.04, 1.08, 1.06, 0.90, 0.76, 0.68, 0.64, 0.58]
# Flap-type surfaces (rudder, aileron) lose more: hinge-line shocks and supersonic carry-over loss.
K_FLAP = [1.0, 1.0, 1.04, 1.06, 1.00, 0.80, 0.62, 0.52, 0.47, 0.40]

MACH_DRAG = [0.0, 0.75, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6]
# Transonic wave-drag rise of zero-lift drag. F-16 JSBSim model: +0.023 at M 1.1 (falls to 0.015
# at M 1.8); the F/A-18's thicker wing and LEX give a somewhat larger rise, about +0.028 at
# M 1.1 (F/A-18 CD0 about 0.021 subsonic, about 0.045-0.05 at M 1.1-1.2).
DCD_WAVE = [0.0, 0.0, 0.002, 0.006, 0.014, 0.022, 0.026, 0.028, 0.027, 0.024, 0.021]

MACH_AC = [0.0, 0.8, 0.9, 0.95, 1.0, 1.1, 1.2, 1.4, 1.6]
# Aft shift of the aerodynamic centre, fraction of MAC: from the subsonic quarter chord towards
# the supersonic half chord; fighters move 0.15-0.2 MAC (F-16 Cma_M: -0.96/rad at M 1.0).
DH_AC = [0.0, 0.0, 0.02, 0.05, 0.09, 0.14, 0.16, 0.17, 0.17]

# Actuators: first-order lags with the real aircraft's position and rate limits.
ACTUATORS = {
    # name: (min deg, max deg, rate deg/s, bandwidth rad/s)
    "left-stab": (-24.0, 10.5, 40.0, 30.0),
    "right-stab": (-24.0, 10.5, 40.0, 30.0),
    "rudder": (-30.0, 30.0, 82.0, 40.0),
    "aileron": (-25.0, 45.0, 100.0, 40.0),
}

# Engine: throttle-cmd-norm is the power lever angle over 130 deg (PLA 87 deg = military power).
PLA_MAX_DEG = 130.0
PLA_IDLE_DEG = 31.0
PLA_MIL_DEG = 87.0
# Thrust fraction of maximum afterburner against normalized PLA. Military / max-AB = 0.67 and
# idle = 0.04 are the F404-GE-400's published ratings (10,700 / 16,000 lbf sea-level static;
# idle about 600 lbf); assumed independent of Mach and altitude.
THRUST_FRACTION = [
    (0.0, 0.04),
    (PLA_IDLE_DEG / PLA_MAX_DEG, 0.04),
    (PLA_MIL_DEG / PLA_MAX_DEG, 0.67),
    (88.0 / PLA_MAX_DEG, 0.72),
    (1.0, 1.0),
]
# Engine nozzles: +/-1.5 ft either side of the centreline (estimate; the source gives x and z).
NOZZLE_Y_FT = 1.5
# Landing-gear contact points, used only to detect ground contact. Nose gear 16.0 ft ahead of the
# mains (F/A-18 wheelbase 17.8 ft, mains track 10.2 ft); estimates, not from the source.


def fmt(x: float) -> str:
    return f"{x:.8g}"


def table1(var: str, xs, ys, indent: str) -> str:
    rows = "\n".join(f"{indent}    {fmt(x):>10} {fmt(y):>14}" for x, y in zip(xs, ys, strict=True))
    return (
        f"{indent}<table>\n{indent}  <independentVar>{var}</independentVar>\n"
        f"{indent}  <tableData>\n{rows}\n{indent}  </tableData>\n{indent}</table>"
    )


def table2(row_var: str, col_var: str, rows_x, cols_x, data, indent: str) -> str:
    head = f"{indent}    {'':>10} " + " ".join(f"{fmt(c):>10}" for c in cols_x)
    body = "\n".join(
        f"{indent}    {fmt(r):>10} " + " ".join(f"{fmt(v):>10}" for v in line)
        for r, line in zip(rows_x, data, strict=True)
    )
    return (
        f"{indent}<table>\n"
        f'{indent}  <independentVar lookup="row">{row_var}</independentVar>\n'
        f'{indent}  <independentVar lookup="column">{col_var}</independentVar>\n'
        f"{indent}  <tableData>\n{head}\n{body}\n{indent}  </tableData>\n{indent}</table>"
    )


def function(name: str, description: str, props: list[str], value: float | None, tab: str) -> str:
    ind = "      "
    parts = [f"{ind}<property>{p}</property>" for p in props]
    if value is not None:
        parts.append(f"{ind}<value>{fmt(value)}</value>")
    parts.append(tab)
    inner = "\n".join(parts)
    return (
        f'  <function name="{name}">\n    <description>{description}</description>\n'
        f"    <product>\n{inner}\n    </product>\n  </function>"
    )


def build_aero(aero: dict) -> str:
    a = np.array(aero["alpha_deg"], dtype=float)
    c = {k: np.array(v, dtype=float) for k, v in aero["coefficients"].items()}
    ind = "      "
    AL = "aero/alpha-deg"
    MA = "velocities/mach"
    fade = np.clip((FADE_ALPHA[1] - a) / (FADE_ALPHA[1] - FADE_ALPHA[0]), 0.0, 1.0)
    k_lift = np.array(K_LIFT)
    # Basic lift at (alpha, Mach): clift(alpha) * (1 + (k(M) - 1) * fade(alpha)).
    kl2 = 1.0 + np.outer(fade, k_lift - 1.0)
    cl_basic = c["clift"][:, None] * kl2
    # The compressibility increment acts along the body normal, so it adds drag dL * tan(alpha).
    dcd_k = (cl_basic - c["clift"][:, None]) * np.tan(np.radians(a))[:, None]
    # Aerodynamic-centre shift on the AC-shift Mach grid: dCm = -dh(M) * CL_basic(alpha, M).
    cl_on_ac = np.array(
        [[np.interp(m, MACH_LIFT, kl2[i]) * c["clift"][i] for m in MACH_AC] for i in range(len(a))]
    )
    dcm_ac = -cl_on_ac * np.array(DH_AC)[None, :]

    qS = ["aero/qbar-psf", "metrics/Sw-sqft"]
    qSb = [*qS, "metrics/bw-ft"]
    qSc = [*qS, "metrics/cbarw-ft"]
    ks = table1(MA, MACH_CTRL, K_STAB, ind)
    kf = table1(MA, MACH_CTRL, K_FLAP, ind)
    del_ = "fcs/left-stab-effective-deg"
    der = "fcs/right-stab-effective-deg"
    dr = "fcs/rudder-effective-deg"
    da = "fcs/aileron-effective-deg"
    p_hat = ["aero/bi2vel", "velocities/p-aero-rad_sec"]
    q_hat = ["aero/ci2vel", "velocities/q-aero-rad_sec"]
    r_hat = ["aero/bi2vel", "velocities/r-aero-rad_sec"]
    ad_hat = ["aero/ci2vel", "aero/alphadot-rad_sec"]

    def t(name):
        return table1(AL, a, c[name], ind)

    def ctrl(axis_ref: list[str], key: str, surf: str, k: str, what: str, fn: str):
        return function(
            f"aero/coefficient/{fn}",
            f"{what} (HARV {key}, per deg) x Mach effectiveness factor",
            [*axis_ref, surf],
            None,
            t(key) + "\n" + k,
        )

    alpha_grid = a
    # alpha-dot fits, tabulated every degree (analytic fits, alpha in deg).
    ad_alpha = np.arange(-14.0, 91.0, 1.0)
    clad = (
        (1.32 / math.pi) * np.arctan(-(ad_alpha - 5) * 5 * math.pi / 18)
        - 0.75 * np.arctan((ad_alpha - 45) / 2)
        + 1.8
    )
    cmad = (
        -0.02 / math.pi * np.arctan(-(ad_alpha - 1) * 5 * math.pi / 18)
        + 0.5 * np.arctan((ad_alpha - 6) * 5)
        - 0.8 * np.arctan((ad_alpha - 18) / 2)
        + 0.9 * np.arctan((ad_alpha - 45) / 2)
        - 0.9
    )

    drag = [
        function(
            "aero/coefficient/CD0",
            "Drag at zero control deflection vs alpha (HARV cd0)",
            qS,
            None,
            t("cd0"),
        ),
        function(
            "aero/coefficient/CDwave",
            "Transonic wave-drag rise vs Mach (estimate; basis in the file header)",
            qS,
            None,
            table1(MA, MACH_DRAG, DCD_WAVE, ind),
        ),
        function(
            "aero/coefficient/CDcomp",
            "Drag of the compressibility lift increment, which acts along the body normal: "
            "dCL * tan(alpha)",
            qS,
            None,
            table2(AL, MA, alpha_grid, MACH_LIFT, dcd_k, ind),
        ),
        ctrl(qS, "cd_del", del_, ks, "Drag due to left stabilator", "CDdhl"),
        ctrl(qS, "cd_der", der, ks, "Drag due to right stabilator", "CDdhr"),
        function(
            "aero/coefficient/CDq",
            "Drag due to pitch rate (HARV cd_q per deg of q c/2V)",
            [*qS, *q_hat],
            RAD2DEG,
            t("cd_q"),
        ),
    ]
    side = [
        function(
            "aero/coefficient/CYb",
            "Side force due to sideslip (HARV cy_b, per deg)",
            [*qS, "aero/beta-deg"],
            None,
            t("cy_b"),
        ),
        ctrl(qS, "cy_del", del_, ks, "Side force due to left stabilator", "CYdhl"),
        ctrl(qS, "cy_der", der, ks, "Side force due to right stabilator", "CYdhr"),
        ctrl(qS, "cy_da", da, kf, "Side force due to aileron", "CYda"),
        ctrl(qS, "cy_dr", dr, kf, "Side force due to rudder", "CYdr"),
        function(
            "aero/coefficient/CYp",
            "Side force due to roll rate (HARV cy_p per deg of p b/2V)",
            [*qS, *p_hat],
            RAD2DEG,
            t("cy_p"),
        ),
        function(
            "aero/coefficient/CYr",
            "Side force due to yaw rate (HARV cy_r per deg of r b/2V)",
            [*qS, *r_hat],
            RAD2DEG,
            t("cy_r"),
        ),
    ]
    lift = [
        function(
            "aero/coefficient/CLbasic",
            "Lift at zero deflection: HARV clift(alpha) x lift-slope compressibility factor",
            qS,
            None,
            table2(AL, MA, alpha_grid, MACH_LIFT, cl_basic, ind),
        ),
        ctrl(qS, "clift_del", del_, ks, "Lift due to left stabilator", "CLdhl"),
        ctrl(qS, "clift_der", der, ks, "Lift due to right stabilator", "CLdhr"),
        function(
            "aero/coefficient/CLq",
            "Lift due to pitch rate (HARV clift_q per deg of q c/2V)",
            [*qS, *q_hat],
            RAD2DEG,
            t("clift_q"),
        ),
        function(
            "aero/coefficient/CLadot",
            "Lift due to alpha-dot (HARV analytic fit CLAD per rad of alphadot c/2V)",
            [*qS, *ad_hat],
            None,
            table1(AL, ad_alpha, clad, ind),
        ),
    ]
    roll = [
        function(
            "aero/coefficient/Clb",
            "Roll due to sideslip (HARV croll_b, per deg)",
            [*qSb, "aero/beta-deg"],
            None,
            t("croll_b"),
        ),
        ctrl(qSb, "croll_del", del_, ks, "Roll due to left stabilator", "Cldhl"),
        ctrl(qSb, "croll_der", der, ks, "Roll due to right stabilator", "Cldhr"),
        ctrl(qSb, "croll_da", da, kf, "Roll due to aileron", "Clda"),
        ctrl(qSb, "croll_dr", dr, kf, "Roll due to rudder", "Cldr"),
        function(
            "aero/coefficient/Clp",
            "Roll damping (HARV croll_p per deg of p b/2V)",
            [*qSb, *p_hat],
            RAD2DEG,
            t("croll_p"),
        ),
        function(
            "aero/coefficient/Clr",
            "Roll due to yaw rate (HARV croll_r per deg of r b/2V)",
            [*qSb, *r_hat],
            RAD2DEG,
            t("croll_r"),
        ),
    ]
    pitch = [
        function(
            "aero/coefficient/Cm0",
            "Pitching moment at zero deflection vs alpha (HARV cm)",
            qSc,
            None,
            t("cm"),
        ),
        function(
            "aero/coefficient/Cmac",
            "Aft shift of the aerodynamic centre with Mach: -dh(M) x CL_basic(alpha, M) "
            "(estimate; basis in the file header)",
            qSc,
            None,
            table2(AL, MA, alpha_grid, MACH_AC, dcm_ac, ind),
        ),
        ctrl(qSc, "cm_del", del_, ks, "Pitch due to left stabilator", "Cmdhl"),
        ctrl(qSc, "cm_der", der, ks, "Pitch due to right stabilator", "Cmdhr"),
        function(
            "aero/coefficient/Cmq",
            "Pitch damping (HARV cm_q per deg of q c/2V)",
            [*qSc, *q_hat],
            RAD2DEG,
            t("cm_q"),
        ),
        function(
            "aero/coefficient/Cmadot",
            "Pitch due to alpha-dot (HARV analytic fit CMAD per rad of alphadot c/2V)",
            [*qSc, *ad_hat],
            None,
            table1(AL, ad_alpha, cmad, ind),
        ),
    ]
    yaw = [
        function(
            "aero/coefficient/Cnb",
            "Yaw due to sideslip (HARV cn_b, per deg)",
            [*qSb, "aero/beta-deg"],
            None,
            t("cn_b"),
        ),
        ctrl(qSb, "cn_del", del_, ks, "Yaw due to left stabilator", "Cndhl"),
        ctrl(qSb, "cn_der", der, ks, "Yaw due to right stabilator", "Cndhr"),
        ctrl(qSb, "cn_da", da, kf, "Yaw due to aileron", "Cnda"),
        ctrl(qSb, "cn_dr", dr, kf, "Yaw due to rudder", "Cndr"),
        function(
            "aero/coefficient/Cnp",
            "Yaw due to roll rate (HARV cn_p per deg of p b/2V)",
            [*qSb, *p_hat],
            RAD2DEG,
            t("cn_p"),
        ),
        function(
            "aero/coefficient/Cnr",
            "Yaw damping (HARV cn_r per deg of r b/2V)",
            [*qSb, *r_hat],
            RAD2DEG,
            t("cn_r"),
        ),
    ]

    def axis(name, funcs):
        body = "\n".join("  " + f.replace("\n", "\n  ") for f in funcs)
        return f'  <axis name="{name}">\n{body}\n  </axis>'

    axes = [
        axis("DRAG", drag),
        axis("SIDE", side),
        axis("LIFT", lift),
        axis("ROLL", roll),
        axis("PITCH", pitch),
        axis("YAW", yaw),
    ]
    return (
        " <aerodynamics>\n"
        + "\n".join(" " + x.replace("\n", "\n ") for x in axes)
        + ("\n </aerodynamics>")
    )


HEADER_NOTE = """
  F/A-18 model of nnfc-gym, written by tools/build_f18.py; do not edit by hand.

  Aerodynamics: NASA F/A-18 High Alpha Research Vehicle (HARV) simulation database
  (Napolitano, NASA CR-194838; Iliff and Wang), 27 angles of attack, -14 to 90 deg.
  Every HARV derivative is per degree: control and sideslip terms per degree of deflection
  or beta, rate terms per degree of the non-dimensional rate (p b/2V, q c/2V, r b/2V), so
  each rate function carries the factor 57.29578. Alpha-dot terms are the HARV analytic
  fits CLAD and CMAD (per rad of alphadot c/2V), tabulated every degree.
  Mass, inertia and geometry: Buttrill, Arbuckle and Hoffler, NASA TM-107601 (36,100 lbf,
  all carried as one mass so the source inertias hold exactly; no fuel burn).
  Products of inertia: the source gives Ixz = -2305 slug ft^2 as the body-axis product
  integral(x z dm); JSBSim's default negated_crossproduct_inertia="true" takes the
  inertia-tensor element, so the file holds +2305.
  CG at 23.8% MAC (FS 456.88 in, WL 105.35 in); aero reference at 25.5% MAC and 0.449 ft
  above the CG (body z = -0.449 ft).

  Mach effects (the HARV data are low-speed only). Engineering estimates, each a table:
   - CLbasic: lift-slope compressibility factor k(M) on attached-flow lift (full below
     alpha 10 deg, none above 30 deg). Subsonic from the DATCOM/Helmbold lift-slope ratio
     (A = 3.5, half-chord sweep 20 deg, kappa 0.95) on the wing's 60% share of the slope;
     peak 1.20 at M 0.95; supersonic decay to 0.78 at M 1.6 (linear-theory trend blended
     to F-16 / F/A-18 data).
   - CDcomp: the compressibility lift increment acts along the body normal: dCL tan(alpha).
   - CDwave: transonic wave drag, +0.028 at M 1.1 (F-16 JSBSim model: +0.023).
   - Cmac: aft shift of the aerodynamic centre, 0 up to M 0.8, 0.09 MAC at M 1.0, 0.16 at
     M 1.2, 0.17 beyond: dCm = -dh(M) CL_basic (more pitch stiffness past Mach 1).
   - Control effectiveness factors: stabilators 1.08 at M 0.8 falling to 0.64 at M 1.3 and
     0.58 at M 1.6; flap-type rudder and aileron 1.06 at M 0.8, 0.47 at M 1.3, 0.40 at M 1.6.
  Valid to Mach 1.6; tables hold their end values beyond their ranges (JSBSim clamps).

  Propulsion: two GE F404 engines as body-axis thrust forces (external_reactions) whose
  magnitude comes from systems/f18-engines.xml: the F404 simple real-time model's
  maximum-afterburner thrust table, extended past Mach 0.9 (see that file), a power-lever
  lag and rate limit. JSBSim's own turbine model is not used: the public data are this
  simple model, and FGTurbine would impose a spool model with no data to tune it.
"""


def build_aircraft(mass: dict, aero: dict) -> str:
    cg_x, cg_z = mass["cg_fuselage_station_in"], mass["cg_waterline_in"]
    mac = mass["mean_aero_chord_ft"]
    rp_x = cg_x + (mass["aero_reference_fraction_of_mac"] - mass["cg_fraction_of_mac"]) * mac * 12
    rp_z = cg_z - mass["aero_reference_z_from_cg_ft"] * 12.0
    noz = mass["engine_nozzle_from_cg_ft"]
    noz_x = cg_x - noz["x"] * 12.0
    noz_z = cg_z - noz["z"] * 12.0
    mg = mass["main_gear_from_cg_ft"]
    mg_x = cg_x + abs(mg["x"]) * 12.0
    mg_z = cg_z - mg["z"] * 12.0
    ng_x = mg_x - 16.0 * 12.0
    inert = mass["inertia_slug_ft2"]
    w = mass["weight_lbf"]

    def gear(name, x, y, z):
        return f"""  <contact type="BOGEY" name="{name}">
   <location unit="IN"> <x> {fmt(x)} </x> <y> {fmt(y)} </y> <z> {fmt(z)} </z> </location>
   <static_friction> 0.8 </static_friction>
   <dynamic_friction> 0.5 </dynamic_friction>
   <rolling_friction> 0.02 </rolling_friction>
   <spring_coeff unit="LBS/FT"> 60000 </spring_coeff>
   <damping_coeff unit="LBS/FT/SEC"> 12000 </damping_coeff>
   <max_steer unit="DEG"> 0 </max_steer>
   <brake_group> NONE </brake_group>
   <retractable> 0 </retractable>
  </contact>"""

    def engine_force(side: str, y: float):
        return f"""  <force name="{side}-engine" frame="BODY" unit="LBS">
   <function>
    <property>propulsion/{side}-engine/thrust-lbs</property>
   </function>
   <location unit="IN"> <x> {fmt(noz_x)} </x> <y> {fmt(y)} </y> <z> {fmt(noz_z)} </z> </location>
   <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction>
  </force>"""

    return f"""<?xml version="1.0"?>
<fdm_config name="F/A-18 (nnfc-gym, NASA HARV data)" version="2.0" release="BETA">
 <fileheader>
  <author> nnfc-gym </author>
  <filecreationdate> 2026-12-12 </filecreationdate>
  <version> 1.0 </version>
  <description> F/A-18 from public NASA HARV data, with Mach effects </description>
  <reference refID="NASA CR-194838" author="Napolitano et al." title="F/A-18 HARV aerodynamic database" date="1994"/>
  <reference refID="NASA TM-107601" author="Buttrill, Arbuckle, Hoffler" title="Simulation model of a twin-tail, high performance airplane" date="1992"/>
  <note>{HEADER_NOTE}</note>
 </fileheader>

 <metrics>
  <wingarea unit="FT2"> {fmt(mass["wing_area_ft2"])} </wingarea>
  <wingspan unit="FT"> {fmt(mass["wing_span_ft"])} </wingspan>
  <chord unit="FT"> {fmt(mac)} </chord>
  <location name="AERORP" unit="IN"> <x> {fmt(rp_x)} </x> <y> 0 </y> <z> {fmt(rp_z)} </z> </location>
  <location name="EYEPOINT" unit="IN"> <x> {fmt(cg_x - 300)} </x> <y> 0 </y> <z> {fmt(cg_z + 30)} </z> </location>
  <location name="VRP" unit="IN"> <x> {fmt(cg_x)} </x> <y> 0 </y> <z> {fmt(cg_z)} </z> </location>
 </metrics>

 <mass_balance>
  <ixx unit="SLUG*FT2"> {fmt(inert["Ixx"])} </ixx>
  <iyy unit="SLUG*FT2"> {fmt(inert["Iyy"])} </iyy>
  <izz unit="SLUG*FT2"> {fmt(inert["Izz"])} </izz>
  <ixy unit="SLUG*FT2"> 0 </ixy>
  <ixz unit="SLUG*FT2"> {fmt(-inert["Ixz"])} </ixz>
  <iyz unit="SLUG*FT2"> 0 </iyz>
  <emptywt unit="LBS"> {fmt(w)} </emptywt>
  <location name="CG" unit="IN"> <x> {fmt(cg_x)} </x> <y> 0 </y> <z> {fmt(cg_z)} </z> </location>
 </mass_balance>

 <ground_reactions>
{gear("NOSE", ng_x, 0.0, mg_z)}
{gear("LEFT_MAIN", mg_x, -61.2, mg_z)}
{gear("RIGHT_MAIN", mg_x, 61.2, mg_z)}
 </ground_reactions>

 <external_reactions>
{engine_force("left", -NOZZLE_Y_FT * 12)}
{engine_force("right", NOZZLE_Y_FT * 12)}
 </external_reactions>

 <system file="f18-fcs"/>
 <system file="f18-engines"/>

{build_aero(aero)}
</fdm_config>
"""


def build_fcs() -> str:
    blocks = []
    for name, (lo, hi, rate, bw) in ACTUATORS.items():
        blocks.append(f"""  <actuator name="fcs/{name}-actuator">
   <input> fcs/{name}-cmd-deg </input>
   <lag> {fmt(bw)} </lag>
   <rate_limit> {fmt(rate)} </rate_limit>
   <clipto> <min> {fmt(lo)} </min> <max> {fmt(hi)} </max> </clipto>
   <output> fcs/{name}-actuator-deg </output>
  </actuator>
  <switch name="fcs/{name}-position">
   <default value="fcs/{name}-actuator-deg"/>
   <test logic="AND" value="failures/{name}-stuck-deg">
     failures/{name}-stuck GE 0.5
   </test>
   <output> fcs/{name}-pos-deg </output>
  </switch>
  <fcs_function name="fcs/{name}-effective">
   <function>
    <product>
     <property> fcs/{name}-pos-deg </property>
     <property> failures/{name}-effectiveness </property>
    </product>
   </function>
   <output> fcs/{name}-effective-deg </output>
  </fcs_function>""")
    props = "\n".join(
        f"""  <property value="0"> fcs/{n}-cmd-deg </property>
  <property value="1"> failures/{n}-effectiveness </property>
  <property value="0"> failures/{n}-stuck </property>
  <property value="0"> failures/{n}-stuck-deg </property>"""
        for n in ACTUATORS
    )
    chans = "\n".join(blocks)
    rows = "\n".join(
        f"   {n}: {lo:+g}..{hi:+g} deg, {r:g} deg/s, lag {b:g} rad/s"
        for n, (lo, hi, r, b) in ACTUATORS.items()
    )
    return f"""<?xml version="1.0"?>
<system name="f18-fcs">
 <!--
  Surface actuators and failure injection of the nnfc-gym F/A-18 (written by tools/build_f18.py).

  Inputs (deg): fcs/left-stab-cmd-deg, fcs/right-stab-cmd-deg, fcs/rudder-cmd-deg,
  fcs/aileron-cmd-deg. Ailerons are held neutral by default (the paper's CAS uses the two
  stabilators and the rudder); a user may command them.
  Each surface: first-order actuator (lag), rate limit and position limits, then
   - stuck failure: failures/NAME-stuck = 1 holds the surface at failures/NAME-stuck-deg;
   - effectiveness failure: the aerodynamics sees fcs/NAME-effective-deg =
     fcs/NAME-pos-deg * failures/NAME-effectiveness (0.7 = 30% loss). Every control term of
     the model is linear in deflection, so this scales the surface's forces and moments.
  Both may be set at any time during a run and act at the next step.
  Limits (F/A-18: stabilators -24..+10.5 deg at 40 deg/s, rudder +/-30 deg at 82 deg/s):
{rows}
  Actuator bandwidths are estimates (first-order models, as in the paper's simulation).
 -->
{props}
 <channel name="surfaces">
{chans}
 </channel>
</system>
"""


def extend_thrust(thr: dict) -> tuple[list[float], list[float], np.ndarray]:
    mach = list(thr["mach"])
    t = np.array(thr["thrust_lbf"], dtype=float)
    slope = (t[:, -1] - t[:, -2]) / (mach[-1] - mach[-2])
    ext_m = [1.0, 1.1, 1.2, 1.3, 1.4, 1.6]
    cols = []
    for m in ext_m:
        dm1 = min(m, 1.2) - 0.9
        dm2 = max(0.0, min(m, 1.4) - 1.2)
        cols.append(t[:, -1] + slope * dm1 + 0.5 * slope * dm2)
    return mach + ext_m, list(thr["altitude_ft"]), np.column_stack([t, *cols])


def build_engines(thr: dict) -> str:
    mach, alt, t = extend_thrust(thr)
    lag = thr["engine_lag_time_constant_s"]
    rates = thr["engine_rate_limit_pla_per_s"]
    tau = lag["afterburner_pla_gt_87"]
    tau_dry = lag["dry_pla_le_87"]
    rate = rates["afterburner"] / PLA_MAX_DEG
    rate_dry = rates["dry"] / PLA_MAX_DEG
    ind = "     "
    tab = table2("velocities/mach", "position/h-sl-ft", mach, alt, t.T, ind)
    frac = table1(
        "propulsion/pla-norm",
        [x for x, _ in THRUST_FRACTION],
        [y for _, y in THRUST_FRACTION],
        ind,
    )
    engines = "\n".join(
        f"""  <fcs_function name="propulsion/{side}-engine/thrust">
   <function>
    <product>
     <property> propulsion/max-thrust-per-engine-lbs </property>
     <property> propulsion/thrust-fraction </property>
    </product>
   </function>
   <output> propulsion/{side}-engine/thrust-lbs </output>
  </fcs_function>"""
        for side in ("left", "right")
    )
    return f"""<?xml version="1.0"?>
<system name="f18-engines">
 <!--
  Two GE F404 engines of the nnfc-gym F/A-18 (written by tools/build_f18.py).

  Input: fcs/throttle-cmd-norm, the power lever angle over {PLA_MAX_DEG:g} deg
  (0 = off stop, {PLA_IDLE_DEG / PLA_MAX_DEG:.3f} = idle PLA {PLA_IDLE_DEG:g} deg,
  {PLA_MIL_DEG / PLA_MAX_DEG:.3f} = military PLA {PLA_MIL_DEG:g} deg, 1 = maximum afterburner).
  Power-lever dynamics (F404 simple real-time model): rate limit
  {rates["afterburner"]:g} PLA deg/s in afterburner ({rates["dry"]:g} dry), then a first-order lag,
  time constant {tau:g} s in afterburner ({tau_dry:g} s dry).
  Thrust per engine = maximum-afterburner thrust(Mach, altitude) x fraction(PLA).
  Thrust fraction: idle 0.04 and military 0.67 of maximum afterburner (F404-GE-400 ratings,
  600 / 10,700 / 16,000 lbf sea-level static), taken independent of Mach and altitude.
  Maximum-afterburner thrust: the F404 model's table to Mach 0.9. Beyond it (assumption): each
  altitude row keeps the slope of its last segment (0.8 to 0.9) to Mach 1.2, half that slope to
  Mach 1.4 (ram recovery rising, inlet pressure recovery falling), then holds to Mach 1.6.
 -->
 <property value="0.8"> fcs/throttle-cmd-norm </property>
 <channel name="engines">
  <switch name="propulsion/pla-rate-limit">
   <default value="{fmt(rate)}"/>
   <test logic="AND" value="{fmt(rate_dry)}">
     propulsion/pla-norm LE {fmt(PLA_MIL_DEG / PLA_MAX_DEG)}
     fcs/throttle-cmd-norm LE {fmt(PLA_MIL_DEG / PLA_MAX_DEG)}
   </test>
  </switch>
  <switch name="propulsion/pla-lag">
   <default value="{fmt(1.0 / tau)}"/>
   <test logic="AND" value="{fmt(1.0 / tau_dry)}">
     propulsion/pla-norm LE {fmt(PLA_MIL_DEG / PLA_MAX_DEG)}
   </test>
  </switch>
  <actuator name="propulsion/pla">
   <input> fcs/throttle-cmd-norm </input>
   <lag> propulsion/pla-lag </lag>
   <rate_limit> propulsion/pla-rate-limit </rate_limit>
   <clipto> <min> 0 </min> <max> 1 </max> </clipto>
   <output> propulsion/pla-norm </output>
  </actuator>
  <fcs_function name="propulsion/thrust-fraction">
   <function>
{frac}
   </function>
  </fcs_function>
  <fcs_function name="propulsion/max-thrust-per-engine-lbs">
   <function>
{tab}
   </function>
  </fcs_function>
{engines}
 </channel>
</system>
"""


def build_all() -> dict[Path, str]:
    """Return {path: text} of every generated file."""
    mass = json.loads((SRC / "harv_mass_geometry.json").read_text())
    aero = json.loads((SRC / "harv_aero_tables.json").read_text())
    thr = json.loads((SRC / "f404_max_ab_thrust.json").read_text())
    return {
        OUT / "f18" / "f18.xml": build_aircraft(mass, aero),
        OUT / "systems" / "f18-fcs.xml": build_fcs(),
        OUT / "systems" / "f18-engines.xml": build_engines(thr),
    }


def main() -> None:
    for path, text in build_all().items():
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(text)
        tmp.replace(path)
        print(f"wrote {path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
