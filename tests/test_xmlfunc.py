"""The JSBSim function evaluator: one program, the same numbers at a point and over a batch."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from nnfc_gym.plant import F18Model
from nnfc_gym.plant.paths import AIRCRAFT_XML, TURBINE_XML
from nnfc_gym.plant.xmlfunc import (
    Program,
    interp1,
    interp1_point,
    interp2,
    interp2_point,
    parse_table,
)


def _tables():
    for path in (AIRCRAFT_XML, TURBINE_XML):
        yield from (parse_table(el) for el in ET.parse(path).getroot().iter("table"))


def test_one_variable_tables_are_np_interp_at_a_point_and_over_a_batch():
    rng = np.random.default_rng(1)
    for t in (t for t in _tables() if t.cols is None):
        lo, hi = t.rows[0], t.rows[-1]
        x = np.concatenate([rng.uniform(lo - 5, hi + 5, 200), t.rows, [lo - 1e9, hi + 1e9]])
        want = np.interp(x, t.rows, t.data)
        np.testing.assert_array_equal(interp1(x, t.rows, t.data), want)
        rows, data = t.rows.tolist(), t.data.tolist()
        np.testing.assert_array_equal([interp1_point(v, rows, data) for v in x.tolist()], want)
        assert np.isnan(interp1(np.nan, t.rows, t.data))


def test_two_variable_tables_clamp_and_agree_at_a_point_and_over_a_batch():
    rng = np.random.default_rng(2)
    for t in (t for t in _tables() if t.cols is not None):
        r = np.concatenate([rng.uniform(t.rows[0] - 5, t.rows[-1] + 5, 200), t.rows[:3]])
        c = np.concatenate([rng.uniform(t.cols[0] - 1, t.cols[-1] + 1, 200), t.cols[:3]])
        got = interp2(r, c, t.rows, t.cols, t.data)
        point = [
            interp2_point(a, b, t.rows.tolist(), t.cols.tolist(), t.data.tolist())
            for a, b in zip(r.tolist(), c.tolist(), strict=True)
        ]
        np.testing.assert_array_equal(point, got)
        # at the breakpoints the table's own values; beyond the ends the edge's
        np.testing.assert_array_equal(interp2(t.rows[:3], t.cols[:3], t.rows, t.cols, t.data),
                                      t.data[np.arange(3), np.arange(3)])  # fmt: skip
        assert interp2(t.rows[-1] + 10, t.cols[0] - 10, t.rows, t.cols, t.data) == t.data[-1, 0]


def test_aero_gives_the_same_numbers_at_each_point_as_over_a_batch():
    model = F18Model()
    rng = np.random.default_rng(3)
    n = 40
    names = ("alpha_deg", "beta_deg", "mach", "p_rad_s", "q_rad_s", "r_rad_s", "aileron_deg",
             "alphadot_rad_s", "qbar_psf", "vt_fps")  # fmt: skip
    lows = (-20, -15, 0.05, -2, -2, -2, -25, -0.3, 10, 0.01)
    highs = (70, 15, 1.8, 2, 2, 2, 25, 0.3, 1500, 1800)
    state = {k: rng.uniform(lo, hi, n) for k, lo, hi in zip(names, lows, highs, strict=True)}
    d = rng.uniform(-25, 25, (n, 3))
    batch = model.aero(**state, left_stab_deg=d[:, 0], right_stab_deg=d[:, 1],
                       rudder_deg=d[:, 2])  # fmt: skip
    for k in range(n):
        (p,) = model.aero_points([tuple(d[k])], **{name: float(v[k]) for name, v in state.items()})
        for field, value in zip(p._fields, p, strict=True):
            np.testing.assert_array_equal(value, getattr(batch, field)[k], err_msg=field)


def test_aero_points_equal_the_batched_aero_and_a_fresh_evaluation():
    model = F18Model()
    rng = np.random.default_rng(4)
    d = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (-3.5, 2.0, 7.25))
    arr = np.array(d)
    for _ in range(10):
        state = dict(alpha_deg=rng.uniform(-20, 70), beta_deg=rng.uniform(-15, 15),
                     mach=rng.uniform(0.1, 1.8), p_rad_s=rng.uniform(-2, 2),
                     q_rad_s=rng.uniform(-1, 1), r_rad_s=rng.uniform(-1, 1),
                     aileron_deg=rng.uniform(-5, 5), qbar_psf=rng.uniform(10, 1500),
                     vt_fps=rng.uniform(100, 1800))  # fmt: skip
        points = model.aero_points(d, **state)
        batch = model.aero(**state, left_stab_deg=arr[:, 0], right_stab_deg=arr[:, 1],
                           rudder_deg=arr[:, 2])  # fmt: skip
        for k, p in enumerate(points):
            for field, value in zip(p._fields, p, strict=True):
                np.testing.assert_array_equal(value, getattr(batch, field)[k], err_msg=field)
            # re-evaluating only what reads the deflections equals evaluating afresh
            assert p == model.aero_points([d[k]], **state)[0]
    with pytest.raises(ValueError, match="qbar_psf"):
        model.aero_points(d, **{**state, "qbar_psf": 0.0})


def test_thrust_per_point_equals_the_arrays():
    model = F18Model()
    thrust = model.thrust_function(0.8)
    mach, h = np.linspace(0.1, 1.9, 7), np.linspace(0.0, 60e3, 7)
    want = model.thrust_lbf(mach, h, 0.8)
    np.testing.assert_array_equal([thrust(m, a) for m, a in zip(mach, h, strict=True)], want)


def test_unsupported_elements_are_refused():
    el = ET.fromstring("<product><property>a</property><pow/></product>")
    with pytest.raises(ValueError, match="<pow>"):
        Program([el])
