"""The batched twin: its fused kernel against F18Model, integrators, trim, systems, failures."""

import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from nnfc_gym.plant import STATE_INDEX, F18Model, F18Plant
from nnfc_gym.twin import F18Twin
from nnfc_gym.twin.kernel import UniformGrid
from nnfc_gym.twin.sim import INTEGRATORS, aero_kernel, aero_loads


def test_fused_kernel_matches_f18model_within_1e9(model):
    rng = np.random.default_rng(3)
    n = 4000
    al, be = rng.uniform(-20, 95, n), rng.uniform(-20, 20, n)
    ma, qb, vt = rng.uniform(0, 1.8, n), rng.uniform(10, 2500, n), rng.uniform(100, 1600, n)
    p, q, r = rng.uniform(-3, 3, (3, n))
    eff = np.stack([rng.uniform(-24, 10.5, n), rng.uniform(-24, 10.5, n),
                    rng.uniform(-30, 30, n), rng.uniform(-25, 45, n)])  # fmt: skip
    ad = rng.uniform(-1, 1, n)
    ref = model.aero(alpha_deg=al, beta_deg=be, mach=ma, p_rad_s=p, q_rad_s=q, r_rad_s=r,
                     left_stab_deg=eff[0], right_stab_deg=eff[1], rudder_deg=eff[2],
                     aileron_deg=eff[3], alphadot_rad_s=ad, qbar_psf=qb, vt_fps=vt)  # fmt: skip
    a, b = np.radians(al), np.radians(be)
    air = SimpleNamespace(alpha_deg=al, beta_deg=be, mach=ma, qbar_psf=qb, inv2v=0.5 / vt,
                          pqr_aero=np.stack([p, q, r]), adot_rad_s=ad, cos_a=np.cos(a),
                          sin_a=np.sin(a), cos_b=np.cos(b), sin_b=np.sin(b))  # fmt: skip
    f, m = aero_loads(aero_kernel(model), model, air, eff)
    qs = qb * model.wing_area_ft2
    assert np.max(np.abs(f - ref.force_body_lbf.T) / qs) < 1e-9
    assert np.max(np.abs(m - ref.moment_cg_lbf_ft.T) / (qs * model.span_ft)) < 1e-9


def test_every_aero_grid_is_a_uniform_lookup(model):
    kernel = aero_kernel(model)
    assert all(g.uniform for g in kernel._grids)
    g = UniformGrid.build("x", np.array([0.0, 0.3, 0.6, 0.8, 0.9, 0.95, 1.0]))
    v = np.array([-1.0, 0.0, 0.29999, 0.3, 0.61, 0.951, 1.0, 7.0])
    i, fr = g.locate(v)
    j = np.clip(np.searchsorted(g.x, np.clip(v, 0, 1), side="right") - 1, 0, len(g.x) - 2)
    assert np.array_equal(i, j) or np.allclose(g.x[i] + fr / g.inv_dx[i], g.x[j] + 0 * fr)


def test_the_plant_runs_the_integrators_the_twin_implements(plant):
    for prop, code in INTEGRATORS.items():
        assert plant[prop] == code, prop


def test_twin_trimmed_at_m06_10000ft_holds_altitude_and_mach_like_the_plant():
    plant = F18Plant()
    trim = plant.reset(0.6, 10_000.0)
    twin = F18Twin(3)
    t = twin.trim(mach=0.6, altitude_ft=10_000.0)
    assert t["ok"].all()
    assert abs(t["alpha_deg"][0] - trim.alpha_deg) < 1e-5
    assert abs(t["stabilator_deg"][0] - trim.stabilator_deg) < 1e-5
    assert abs(t["throttle"][0] - trim.throttle) < 1e-6
    s, s2 = trim.stabilator_deg, t["stabilator_deg"]
    cmd = np.stack([s2, s2, np.zeros(3)])
    for _ in range(int(20.0 / plant.dt_s)):
        x = plant.step(s, s, 0.0)
        twin.step(cmd)
    y = twin.state_array()
    h, m = STATE_INDEX["altitude_ft"], STATE_INDEX["mach"]
    assert abs(x[h] - 10_000.0) < 10.0 and abs(y[0, h] - 10_000.0) < 10.0
    assert abs(y[0, h] - x[h]) < 0.05  # ft, after 20 s
    assert abs(y[0, m] - x[m]) < 1e-5
    assert np.ptp(y, axis=0).max() == 0.0  # the aircraft of a batch are independent copies


def test_maneuver_agrees_with_jsbsim_over_two_seconds():
    """A 2 s roll and pull with throttle change: the multistep histories, actuator rate
    limits and engine lag in play."""
    plant = F18Plant()
    trim = plant.reset(0.7, 15_000.0)
    twin = F18Twin(1)
    twin.trim(mach=0.7, altitude_ft=15_000.0)
    s = trim.stabilator_deg
    for k in range(int(2.0 / plant.dt_s)):
        cmd = (s - 6.0 - 4.0 * np.sin(k * 0.02), s - 6.0 + 4.0 * np.sin(k * 0.02), 3.0)
        x = plant.step(*cmd, throttle=1.0)
        twin.step(np.array(cmd)[:, None], np.array([1.0]))
    y = twin.state_array()[0]
    for name, tol in (("p_deg_s", 1e-4), ("nz_g", 1e-5), ("alpha_deg", 1e-5),
                      ("altitude_ft", 1e-2), ("mach", 1e-6), ("throttle_pla_norm", 1e-8),
                      ("phi_deg", 1e-4), ("left_stab_deg", 1e-9)):  # fmt: skip
        assert abs(y[STATE_INDEX[name]] - x[STATE_INDEX[name]]) < tol, name


def test_failures_are_per_aircraft_and_act_from_the_next_step():
    twin = F18Twin(3)
    twin.trim(mach=0.6, altitude_ft=10_000.0)
    twin.set_effectiveness([1], "left_stabilator", 0.7)
    twin.set_stuck([2], "rudder", 5.0)
    cmd = np.tile(np.array([[-2.0], [-2.0], [0.0]]), (1, 3))
    twin.step(cmd)
    r = twin.report
    assert r["rudder_deg"][2] == 5.0 and r["rudder_deg"][0] == r["rudder_deg"][1]
    assert r["p_deg_s"][0] == 0.0 or abs(r["p_deg_s"][0]) < 1e-9
    twin.step(cmd)
    assert abs(r["p_deg_s"][1]) > 1e-4  # asymmetric stabilator effect rolls it
    with pytest.raises(ValueError, match="surface"):
        twin.set_stuck([0], "canard", 1.0)
    with pytest.raises(ValueError, match="effectiveness"):
        twin.set_effectiveness([0], "rudder", np.nan)
    twin.clear_failures()
    assert not twin.stuck.any() and (twin.effectiveness == 1).all()


def test_turbine_thrust_matches_jsbsim_over_throttle_steps():
    """The twin's engines (power lever, FGTurbine's throttle split and N2 with its spool
    settled, the steady thrust law) fed JSBSim's throttle, Mach and altitude frame by frame
    give JSBSim's thrust over idle / military / afterburner steps; JSBSim's N2 sits at its
    target every frame (the 1 % N2 span: its spool never limits)."""
    from nnfc_gym.twin.sim import engine_system
    from nnfc_gym.twin.systems import ActuatorState

    plant = F18Plant()
    trim = plant.reset(0.8, 20_000.0)
    eng = engine_system(F18Model())
    assert eng.n2_span == 1.0  # the premise: a 1 % span makes the spool negligible
    s = ActuatorState.settled(np.array([trim.throttle]))
    worst, steps = 0.0, [(0.0, 1.5), (1.0, 5.0), (0.669, 1.0), (0.3, 1.5), (0.9, 1.5)]
    thrusts, tps = [], []
    for thr, dur in steps:
        for _ in range(int(dur / plant.dt_s)):
            x = plant.step(trim.stabilator_deg, trim.stabilator_deg, 0.0, throttle=thr)
            mach, h = x[STATE_INDEX["mach"]], x[STATE_INDEX["altitude_ft"]]
            pla, t = eng.step(np.array([thr]), s, np.array([mach]), np.array([h]), plant.dt_s)
            assert abs(pla[0] - x[STATE_INDEX["throttle_pla_norm"]]) < 1e-12
            js = x[STATE_INDEX["thrust_lbf"]]
            worst = max(worst, abs(eng.n_engines * t[0] - js) / abs(js))
            tp = plant["fcs/throttle-pos-norm[0]"]
            n2 = eng.idle_n2 + min(tp, 1.0) * eng.n2_span
            assert plant["propulsion/engine[0]/n2"] == pytest.approx(n2, abs=1e-12)
            thrusts.append(js)
            tps.append(tp)
    assert worst < 1e-9, worst
    assert min(tps) < 0.05 and max(tps) > 1.8  # idle to full afterburner and back
    assert max(thrusts) > 3 * min(thrusts)


def test_trim_from_the_guess_table_is_the_trim_from_the_default_start():
    from nnfc_gym.twin.trim import guess_table, trim_batch

    table = guess_table()
    assert np.isfinite(table["alpha_deg"]).mean() > 0.8  # most of M 0.3-1.2, 0-40,000 ft
    mach, alt = np.array([0.45, 0.72, 0.95]), np.array([7_000.0, 18_500.0, 31_000.0])
    a = trim_batch(F18Twin(3), mach=mach, altitude_ft=alt)
    b = trim_batch(F18Twin(3), mach=mach, altitude_ft=alt, guess=False)
    assert a["ok"].all() and b["ok"].all()
    for key in ("alpha_deg", "stabilator_deg", "throttle"):
        assert np.abs(a[key] - b[key]).max() < 1e-7, key


def test_without_numba_the_package_imports_and_the_twin_says_what_to_install():
    code = (
        "import sys; sys.modules['numba'] = None\n"
        "import nnfc_gym, nnfc_gym.twin\n"
        "from nnfc_gym.twin import F18Twin\n"
        "try:\n    F18Twin(1)\nexcept ImportError as e:\n    print('ImportError:', e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "ImportError:" in out.stdout and "nnfc-gym[twin]" in out.stdout, out.stdout + out.stderr
