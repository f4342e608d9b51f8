"""The controllers' per-step float paths against the public array functions they replace."""

import math

import gymnasium as gym
import numpy as np
import pytest

import agents
import nnfc_gym  # noqa: F401  (registers the env)
from agents.basis import gaussian_exponent_coeffs, gaussian_rbf
from agents.cas import (
    G_FPS2,
    CASConfig,
    CommandAugmentation,
    LiftSlopeTable,
    Signals,
    body_accel_from_euler_accel,
    body_accel_values,
    euler_rate_dot_values,
    euler_rate_matrix,
    euler_rate_matrix_dot,
    reference_time_constant,
)
from agents.fl_policy import ControlDerivativeTable, _required_coefficients
from agents.gains import AttitudeLoopGains
from agents.nn1 import NN1, rbf_units
from agents.nn2 import (
    NN2,
    NN2Config,
    _newton_channel,
    adaptation_rate,
    error_signal,
    nn2_base,
    nn2_basis_channels,
    solve_fixed_point,
    solve_u_ad,
)
from nnfc_gym.plant import F18Model
from nnfc_gym.plant.xmlfunc import interp2_scalar

RNG = np.random.default_rng(20260101)
TOL = 1e-12


def _close(a, b, tol=TOL):
    np.testing.assert_allclose(np.asarray(a, float), np.asarray(b, float), rtol=tol, atol=tol)


def test_euler_kinematics_values_match_the_matrices():
    for _ in range(200):
        phi, theta = RNG.uniform(-3.0, 3.0), RNG.uniform(-1.4, 1.4)
        pd, td = RNG.uniform(-2.0, 2.0, 2)
        sp, cp, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
        rows = euler_rate_dot_values(sp, cp, st, ct, math.tan(theta), pd, td)
        _close(np.reshape(rows, (3, 3)), euler_rate_matrix_dot(phi, theta, pd, td))
        w, xddot = RNG.uniform(-1.0, 1.0, 3), RNG.uniform(-3.0, 3.0, 3)
        xdot = euler_rate_matrix(phi, theta) @ w
        tw = euler_rate_matrix_dot(phi, theta, xdot[0], xdot[1]) @ w
        a = xddot - tw
        _close(
            body_accel_values(*a, sp, cp, st, ct), body_accel_from_euler_accel(xddot, w, phi, theta)
        )


def test_required_coefficients_match_the_model():
    model = F18Model()
    j = tuple(model.inertia_slug_ft2.ravel().tolist())
    arm = model.nozzles_from_cg_ft.mean(axis=0)
    ref = np.array([model.span_ft, model.chord_ft, model.span_ft]) * model.wing_area_ft2
    for _ in range(200):
        phi, theta = RNG.uniform(-3.0, 3.0), RNG.uniform(-1.4, 1.4)
        w, xddot = RNG.uniform(-1.0, 1.0, 3), RNG.uniform(-3.0, 3.0, 3)
        qbar, thrust = RNG.uniform(50.0, 2000.0), RNG.uniform(0.0, 40000.0)
        sp, cp, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
        xdot = euler_rate_matrix(phi, theta) @ w
        tw = euler_rate_matrix_dot(phi, theta, xdot[0], xdot[1]) @ w
        jw = model.inertia_slug_ft2 @ w
        p, q, r = w
        bias = (
            q * jw[2] - r * jw[1],
            r * jw[0] - p * jw[2] - arm[2] * thrust,
            p * jw[1] - q * jw[0] + arm[1] * thrust,
        )
        got = _required_coefficients(
            tuple(xddot), tuple(tw), (sp, cp, st, ct, math.tan(theta)), j, bias,
            tuple((qbar * ref).tolist()),
        )  # fmt: skip
        wdot = body_accel_from_euler_accel(xddot, w, phi, theta)
        want = model.required_moment_coefficients(wdot, p, q, r, qbar, thrust)
        # relative to the largest coefficient: each is a difference of large moments (lbf ft)
        np.testing.assert_allclose(got, want, rtol=TOL, atol=TOL * np.abs(want).max())


def test_engine_and_control_tables_in_floats_match_the_arrays():
    model = F18Model()
    table = ControlDerivativeTable(model)
    for _ in range(500):
        mach, h, throttle = RNG.uniform(-0.1, 1.8), RNG.uniform(-1000.0, 60000.0), RNG.random()
        got = model.thrust_function(throttle)(mach, h)
        _close(got, float(model.thrust_lbf(mach, h, throttle)))
        alpha = RNG.uniform(-20.0, 45.0)
        np.testing.assert_array_equal(np.reshape(table.b_values(alpha, mach), (3, 3)),
                                      table.b(alpha, mach))  # fmt: skip


def test_expanded_gaussian_exponents_match_the_direct_evaluation():
    cfg = NN2Config()
    net = NN1.load()
    nn2 = NN2(cfg)
    policy = agents.make("nn1+nn2")
    q, g, phi2, units1, (alpha0, mach0), _, _ = policy._gaussians
    for _ in range(500):
        mach, alpha_deg = RNG.uniform(0.2, 1.8), RNG.uniform(-15.0, 40.0)
        want2 = gaussian_rbf(mach, cfg.centres_array, cfg.widths_array)
        want1 = rbf_units(alpha_deg, mach, net._centres, net._widths)
        dm, da = mach - mach0, alpha_deg - alpha0
        got = np.exp(gaussian_exponent_coeffs(cfg.centres_array, cfg.widths_array, 1.0)
                     @ [1.0, dm, dm * dm])  # fmt: skip
        _close(got, want2, 2e-13)
        got = np.exp(gaussian_exponent_coeffs(net._centres, net._widths, (10.0, 1.0))
                     @ [1.0, da, da * da, dm, dm * dm])  # fmt: skip
        _close(got, want1[:-1], 2e-13)
        np.dot(q, (1.0, dm, dm * dm, da, da * da), out=g)  # the policy's shared pass
        np.exp(g, out=g)
        _close(phi2[:, 0], want2, 2e-13)
        _close(units1, want1, 2e-13)
        nn2.output_values(mach, math.radians(alpha_deg), 20000.0, 0.1, 0.2, 0.3)
        _close(nn2._phi_flat, want2, 2e-13)


def test_lift_lookup_matches_interp2_scalar():
    lift = LiftSlopeTable(F18Model())
    for _ in range(500):
        a_lim, alpha = RNG.uniform(-20.0, 45.0), math.radians(RNG.uniform(-20.0, 45.0))
        mach, qbar = RNG.uniform(0.0, 1.8), RNG.uniform(50.0, 2000.0)
        nz, za = lift.nz_limit_and_z_alpha(a_lim, alpha, mach, qbar)
        assert nz == lift.nz_at_alpha(a_lim, mach, qbar)
        assert za == lift.z_alpha(alpha, mach, qbar)
        cla = interp2_scalar(math.degrees(alpha), mach, lift._rows, lift._cols, lift._data)
        assert za == max(qbar * lift.s_over_w * max(cla, 0.5), 0.5)


class _ArrayCAS:
    """CommandAugmentation.update and .hedge written on numpy arrays (the reference)."""

    def __init__(self, cfg: CASConfig, lift: LiftSlopeTable):
        self.cfg, self.lift = cfg, lift
        self.tau_nz = reference_time_constant(cfg.nz_settling_s, cfg.nz_lag_s)
        self.tau = np.array(cfg.rate_prefilter_s)
        self.started, self.psi_prev, self.psi_turns = False, 0.0, 0.0
        self.nz_m = self.nz_d = 1.0
        self.nz_int = 0.0
        self.h, self.h_dot = np.zeros(3), np.zeros(3)
        self.x_c = self.xdot_c = self.xddot_c = self.omega_cf = np.zeros(3)

    def hedge(self, nu_h):
        w, dt = self.cfg.hedge_recovery_rad_s, self.cfg.dt_s
        h_ddot = -2.0 * w * self.h_dot - w * w * self.h - nu_h
        self.h_dot = self.h_dot + h_ddot * dt
        self.h = self.h + self.h_dot * dt

    def update(self, s: Signals):
        cfg, dt = self.cfg, self.cfg.dt_s
        psi = s.euler[2]
        if self.started:
            d = psi - self.psi_prev
            if d > math.pi:
                self.psi_turns -= 2.0 * math.pi
            elif d < -math.pi:
                self.psi_turns += 2.0 * math.pi
        self.psi_prev = psi
        x = np.array([s.euler[0], s.euler[1], psi + self.psi_turns])
        t = euler_rate_matrix(x[0], x[1])
        if not self.started:
            self.started = True
            self.x_c, self.xdot_c, self.omega_cf = x.copy(), t @ s.omega, s.omega.copy()
            self.nz_m = self.nz_d = s.nz
        v = max(s.vt_fps, 50.0)
        nz_cmd = min(s.nz_cmd, self.lift.nz_at_alpha(cfg.alpha_limit_deg, s.mach, s.qbar_psf))
        nz_dot_m = (nz_cmd - self.nz_m) / self.tau_nz
        self.nz_m += nz_dot_m * dt
        z_alpha = self.lift.z_alpha(s.alpha, s.mach, s.qbar_psf)
        self.nz_d += (self.nz_m - self.nz_d) * dt / (cfg.nz_lag_s + dt)
        w = cfg.nz_pi_bandwidth_rad_s
        e_nz = self.nz_d - s.nz
        self.nz_int += e_nz * dt
        cth = math.cos(x[1])
        q_c = (
            (G_FPS2 / v) * (self.nz_m - cth * math.cos(x[0]))
            + nz_dot_m / z_alpha
            + (2.0 * w * e_nz + w * w * self.nz_int) / z_alpha
        )
        ca = max(math.cos(s.alpha), 0.2)
        r_c = (
            s.omega[0] * math.tan(s.alpha)
            + G_FPS2 * cth * math.sin(x[0]) / (v * ca)
            + cfg.beta_gain * s.beta
        )
        self.omega_cf = self.omega_cf + (np.array([s.p_cmd, q_c, r_c]) - self.omega_cf) * dt / (
            self.tau + dt
        )
        xdot_c = t @ self.omega_cf
        self.xddot_c = self.xddot_c + ((xdot_c - self.xdot_c) / dt - self.xddot_c) * dt / (
            cfg.xddot_filter_s + dt
        )
        self.xdot_c = xdot_c
        self.x_c = self.x_c + xdot_c * dt
        return x, self.x_c + self.h, self.xdot_c + self.h_dot, self.xddot_c


def _signals(k: int) -> Signals:
    mach = 0.9 + 0.1 * math.sin(0.01 * k)
    return Signals(
        p_cmd=RNG.uniform(-1.0, 1.0), nz_cmd=RNG.uniform(0.5, 6.0),
        omega=RNG.uniform(-0.5, 0.5, 3), alpha=RNG.uniform(-0.1, 0.4),
        beta=RNG.uniform(-0.05, 0.05),
        euler=np.array([RNG.uniform(-3.1, 3.1), RNG.uniform(-1.2, 1.2), RNG.uniform(-3.1, 3.1)]),
        nz=RNG.uniform(0.0, 6.0), mach=mach, altitude_ft=20000.0,
        qbar_psf=RNG.uniform(200.0, 900.0), vt_fps=mach * 1037.0,
    )  # fmt: skip


def test_cas_float_path_matches_the_array_reference():
    model = F18Model()
    cas = CommandAugmentation(CASConfig(), model)
    ref = _ArrayCAS(CASConfig(), cas.lift)
    for k in range(300):
        s = _signals(k)
        for got, want in zip(cas.update(s), ref.update(s), strict=True):
            _close(got, want)
        _close(cas.t, euler_rate_matrix(s.euler[0], s.euler[1]))
        nu = RNG.normal(0.0, 0.5, 3) if k % 3 else np.zeros(3)
        cas.hedge(nu)
        ref.hedge(nu)
        _close(cas.h, ref.h)
        _close(cas.h_dot, ref.h_dot)


def test_nn1_float_path_matches_the_batched_network():
    net = NN1.load()
    n = 200
    st = dict(
        alpha_deg=RNG.uniform(-8.0, 28.0, n), mach=RNG.uniform(0.5, 1.3, n),
        altitude_ft=RNG.uniform(0.0, 40000.0, n), p_rad_s=RNG.uniform(-1.5, 1.5, n),
        q_rad_s=RNG.uniform(-1.5, 1.5, n), r_rad_s=RNG.uniform(-1.0, 1.0, n),
        c_required=RNG.normal(0.0, [0.02, 0.1, 0.02], (n, 3)),
    )  # fmt: skip
    want = net.deflections(**st)
    for i in range(n):
        args = [st[k][i] for k in ("alpha_deg", "mach", "altitude_ft", "p_rad_s", "q_rad_s")]
        got = net.deflections_values(*args, st["r_rad_s"][i], *st["c_required"][i])
        _close(got, want[i], 1e-10)  # the batched einsum sums in another order
        _close(net.deflections_one(*args, st["r_rad_s"][i], st["c_required"][i]), got)


def test_newton_channel_matches_solve_fixed_point():
    for _ in range(300):
        cs = RNG.normal(0.0, [0.5, 0.3, 0.1, 0.05]).tolist()
        v, scale, a0 = RNG.uniform(-3.0, 3.0), RNG.uniform(1.0, 5.0), RNG.uniform(-0.5, 0.5)
        a, g, ok, margin, it = _newton_channel(cs, v, 1.0 / scale, a0, 10, 1e-10)
        assert (abs(g) <= 1e-10) == ok
        res = solve_fixed_point(np.array([cs]), np.array([v]), scale, u_ad0=np.array([a0]))
        assert ok == bool(res.converged[0])
        if ok:
            _close(a, res.u_ad[0])
            _close(margin, res.margin[0])
            assert it == res.iterations


@pytest.mark.parametrize(
    "options", [{}, {"dead_zone": 1e-4}, {"sigma": 0.01}, {"w_max": 0.05}], ids=str
)
def test_nn2_float_path_matches_the_reference_functions(options):
    cfg = NN2Config(gamma=(50.0, 100.0, 200.0), **options)
    gains = AttitudeLoopGains.from_spec()
    nn, ref = NN2(cfg), NN2(cfg)
    nn.weights[:] = ref.weights[:] = RNG.normal(0.0, 0.01, (3, cfg.n_basis))
    u_ad_prev = np.zeros(3)
    for _ in range(40):
        mach, alpha, h = RNG.uniform(0.4, 1.5), RNG.uniform(-0.05, 0.4), RNG.uniform(0.0, 4e4)
        v = RNG.uniform(-1.0, 1.0, 3) * cfg.u_scale_array
        w0 = nn.weights.copy()
        u_ad, conv = nn.output_values(mach, alpha, h, *v)
        fp = solve_u_ad(w0, nn2_base(mach, alpha, h, cfg), v, cfg, u_ad0=u_ad_prev)
        # both stop at |residual| <= 1e-10, the vectorized solve when every channel is there
        np.testing.assert_allclose(u_ad, fp.u_ad, rtol=0, atol=cfg.fixed_point_tol)
        assert conv == tuple(fp.converged.tolist())
        u_ad_prev = np.array(u_ad)
        e, ed = RNG.normal(0.0, 0.02, 3), RNG.normal(0.0, 0.1, 3)
        nn.update_values(0.0058, tuple(e), tuple(ed), gains.kp, gains.kd)
        beta = nn2_basis_channels(mach, alpha, h, v - u_ad_prev, cfg)
        s = error_signal(e, ed, gains.kp, gains.kd)
        _close(nn.s, s)
        if not options:  # plain Eq. 31: one Euler step of adaptation_rate
            _close(nn.weights, w0 + 0.0058 * adaptation_rate(s, beta, cfg.gamma))
        # the array API, run in lockstep, keeps the same state
        u_ad_ref, beta_ref, _ = ref.output(mach, alpha, h, v)
        _close(u_ad_ref, u_ad)
        ref.update(0.0058, e, ed, beta_ref, gains.kp, gains.kd)
        _close(beta_ref, beta, 1e-10)
        _close(ref.weights, nn.weights)
        if "dead_zone" in options:
            np.testing.assert_array_equal(nn.dead_zone_active, ref.dead_zone_active)


def test_fast_predict_equals_the_checked_path_and_refuses_nan():
    env = gym.make("nnfc_gym/F18-v0", scenario="high-g-turn").unwrapped
    obs, _ = env.reset(seed=0)
    fast, checked = agents.make("nn1+nn2"), agents.make("nn1+nn2")
    for _ in range(200):
        a, _ = fast.predict(obs)
        b, _ = checked.predict(obs[None, :].astype(np.float64))  # batch of one: general path
        np.testing.assert_array_equal(a, b[0])
        assert a.dtype == np.float32 and a.shape == (3,)
        obs, *_ = env.step(a)
    for k, val in fast.diagnostics.items():
        want = checked.diagnostics[k]
        if val is None:
            assert want is None
        else:
            np.testing.assert_array_equal(val, want)
    for bad in (np.nan, np.inf):
        o = obs.copy()
        o[5] = bad
        with pytest.raises(ValueError, match="non-finite observation"):
            fast.predict(o)
