"""Tests for the scenarios package: shipped files, sampling, command schedules, validation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import scenarios
from scenarios import CommandSchedule, Condition, Limits, ScenarioError, parse_condition
from scenarios.schema import Range

SHIPPED_DIR = Path(scenarios.__file__).parent
SHIPPED = sorted(p.stem for p in SHIPPED_DIR.glob("*.toml"))
EXPECTED = {
    "high-g-turn",
    "high-g-turn-grid",
    "high-g-turn-outside",
    "left-stab-loss-30",
    "pitch-doublet",
    "roll-doublet",
    "wind-up-turn",
    "stuck-rudder",
    "turbulence",
    "sensor-noise",
    "rl-train",
    "rl-train-turns",
}
GRID_IDS = [
    "high-g-turn-grid/m0.5-h10000",
    "high-g-turn-grid/m0.6-h10000",
    "high-g-turn-grid/m0.7-h10000",
    "high-g-turn-grid/m0.8-h10000",
    "high-g-turn-grid/m0.9-h10000",
    "high-g-turn-grid/m0.7-h20000",
    "high-g-turn-grid/m0.8-h20000",
    "high-g-turn-grid/m0.9-h20000",
]

LEVEL = {"phi_deg": 0.0}


def rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


# ------------------------------------------------------------------ shipped files


def test_expected_files_are_shipped():
    assert set(SHIPPED) == EXPECTED


@pytest.mark.parametrize("sid", SHIPPED)
def test_every_shipped_file_loads(sid):
    sc = scenarios.load(sid)
    assert sc.id == sid
    assert sc.description and "\n" not in sc.description
    assert sc.source.endswith(f"{sid}.toml")
    assert scenarios.load(SHIPPED_DIR / f"{sid}.toml") == sc
    for member in scenarios.expand(sc):
        ep = member.sample(rng())
        assert ep.duration_s == sc.duration_s > 0
        assert 0 < ep.dt_s <= 0.1
        assert ep.commands.update(0.0, {s: 0.0 for s in scenarios.SIGNALS})[2] == 0.0


def test_available_ids_are_unique_and_mark_grids():
    items = scenarios.available()
    ids = [i for i, _ in items]
    assert len(ids) == len(set(ids))
    assert sorted(ids) == SHIPPED
    desc = dict(items)
    assert desc["high-g-turn-grid"].startswith("[grid: 8 members]")
    assert not desc["high-g-turn"].startswith("[grid")
    assert all("/" not in i for i in ids)


def test_paper_maneuver_values():
    sc = scenarios.load("high-g-turn")
    assert (sc.initial.mach.low, sc.initial.altitude_ft.low) == (0.6, 10000.0)
    assert sc.initial.mach.is_fixed and sc.initial.altitude_ft.is_fixed
    assert sc.throttle == 1.0 and sc.duration_s == 30.0 and sc.dt_s == 0.0058
    first, second = sc.commands
    assert (first.p_deg_s, first.nz_g) == (10.0, 1.0)
    assert first.end_when == Condition("phi_deg", ">=", 80.0)
    assert (second.p_deg_s, second.nz_g, second.end_when, second.end_time_s) == (0, 5, None, None)
    assert not sc.failures and sc.turbulence is None and sc.sensor_noise is None
    assert not sc.is_random


def test_failure_and_disturbance_scenarios():
    (f,) = scenarios.load("left-stab-loss-30").failures
    assert (f.surface, f.kind, f.value, f.onset_s, f.position_deg) == (
        "left_stabilator",
        "effectiveness",
        0.7,
        0.0,
        None,
    )
    (f,) = scenarios.load("stuck-rudder").failures
    assert (f.surface, f.kind, f.value, f.onset_s, f.position_deg) == (
        "rudder",
        "stuck",
        None,
        2.0,
        None,
    )
    turb = scenarios.load("turbulence").turbulence
    assert turb is not None
    assert (turb.model, turb.severity, turb.wind_speed_20ft_kt) == ("milspec", "moderate", 30.0)
    noise = scenarios.load("sensor-noise").sensor_noise
    assert noise is not None
    assert noise.as_dict() == {
        "p_deg_s": 0.2,
        "q_deg_s": 0.2,
        "r_deg_s": 0.2,
        "alpha_deg": 0.1,
        "beta_deg": 0.1,
        "nz_g": 0.02,
        "phi_deg": 0.1,
        "theta_deg": 0.1,
    }


# ------------------------------------------------------------------ grids


def test_grid_expands_into_eight_loadable_members():
    grid = scenarios.load("high-g-turn-grid")
    assert grid.is_grid and len(grid.members) == 8
    members = scenarios.expand("high-g-turn-grid")
    assert [m.id for m in members] == GRID_IDS
    for m in members:
        assert not m.is_grid and m.grid_id == "high-g-turn-grid"
        assert scenarios.load(m.id) == m
        assert m.commands == scenarios.load("high-g-turn").commands
    m = scenarios.load("high-g-turn-grid/m0.7-h20000")
    assert (m.initial.mach.low, m.initial.altitude_ft.low) == (0.7, 20000.0)
    assert scenarios.expand("high-g-turn") == [scenarios.load("high-g-turn")]


def test_grid_cannot_be_sampled():
    with pytest.raises(ScenarioError, match="grid"):
        scenarios.load("high-g-turn-grid").sample(rng())


def test_unknown_grid_member():
    with pytest.raises(ScenarioError, match=r"m0\.6-h20000.*available"):
        scenarios.load("high-g-turn-grid/m0.6-h20000")
    with pytest.raises(ScenarioError, match="not a grid"):
        scenarios.load("high-g-turn/m0.6-h10000")


# ------------------------------------------------------------------ sampling


@pytest.mark.parametrize("sid", [s for s in SHIPPED if s != "high-g-turn-grid"])
def test_same_seed_gives_equal_episode(sid):
    sc = scenarios.load(sid)
    assert sc.sample(rng(7)) == sc.sample(rng(7))


def test_fixed_scenario_is_independent_of_seed():
    sc = scenarios.load("high-g-turn")
    a, b = sc.sample(rng(1)), sc.sample(rng(2))
    assert a == b
    assert (a.mach, a.altitude_ft, a.heading_deg, a.throttle) == (0.6, 10000.0, 0.0, 1.0)
    assert a.plant_seed is None


def test_turbulence_episode_gets_a_plant_seed():
    sc = scenarios.load("turbulence")
    a, b = sc.sample(rng(1)), sc.sample(rng(2))
    assert isinstance(a.plant_seed, int) and a.plant_seed != b.plant_seed
    assert a.plant_seed == sc.sample(rng(1)).plant_seed


def test_rl_train_draws_differ_by_seed_and_stay_in_range():
    sc = scenarios.load("rl-train")
    assert sc.is_random and sc.random_commands is not None
    a, b = sc.sample(rng(1)), sc.sample(rng(2))
    assert a.segments != b.segments
    assert (a.mach, a.altitude_ft) != (b.mach, b.altitude_ft)
    for seed in range(20):
        ep = sc.sample(rng(seed))
        assert 0.5 <= ep.mach < 0.9 and 5000 <= ep.altitude_ft < 30000
        assert 0 <= ep.heading_deg < 360
        ends = [s.end_time_s for s in ep.segments]
        assert ends[-1] is None and all(e is not None for e in ends[:-1])
        lengths = np.diff([0.0, *ends[:-1]])
        assert np.all((lengths >= 1.0) & (lengths <= 4.0))
        assert ends[-2] < ep.duration_s if len(ends) > 1 else True
        for s in ep.segments:
            assert -60 <= s.p_deg_s <= 60 and -1 <= s.nz_g <= 6


def test_rl_train_turns_holds_nz_under_short_rolls():
    sc = scenarios.load("rl-train-turns")
    assert sc.random_commands.lengths == (Range(0.5, 2.5), Range(4.0, 12.0))
    for seed in range(10):
        segs = sc.sample(rng(seed)).segments
        assert all(4.0 - 1e-9 <= x <= 12.0 + 1e-9 for x in _runs(segs, "nz_g", but=1.0))
        assert all(0.5 - 1e-9 <= x <= 2.5 + 1e-9 for x in _runs(segs, "p_deg_s", but=0.0))
        assert all(-40 <= s.p_deg_s <= 40 and 0 <= s.nz_g <= 5 for s in segs)


def test_rl_train_zero_probabilities_are_used():
    sc = scenarios.load("rl-train")
    segs = [s for seed in range(50) for s in sc.sample(rng(seed)).segments]
    p_zero = np.mean([s.p_deg_s == 0.0 for s in segs])
    nz_one = np.mean([s.nz_g == 1.0 for s in segs])
    assert 0.2 < p_zero < 0.4 and 0.2 < nz_one < 0.4


def test_jitter_is_drawn_from_rng(tmp_path):
    path = write(
        tmp_path,
        BASE.replace(
            'end_when = "phi_deg >= 80"', 'end_when = "phi_deg >= 80"\np_jitter_deg_s = 1.0'
        )
        + "nz_jitter_g = 0.5\n",
    )
    sc = scenarios.load(path)
    assert sc.is_random
    a, b = sc.sample(rng(3)), sc.sample(rng(4))
    assert a == sc.sample(rng(3)) and a != b
    for ep in (a, b):
        assert 9.0 <= ep.segments[0].p_deg_s <= 11.0 and ep.segments[0].p_deg_s != 10.0
        assert 4.5 <= ep.segments[1].nz_g <= 5.5 and ep.segments[1].nz_g != 5.0
        assert ep.segments[0].nz_g == 1.0


# ------------------------------------------------------------------ command schedules


def test_high_g_turn_schedule_switches_in_the_same_call():
    ep = scenarios.load("high-g-turn").sample(rng())
    cs = ep.commands
    assert cs.update(0.0, {"phi_deg": 0.0}) == (10.0, 1.0, 0.0)
    assert cs.update(7.9, {"phi_deg": 79.99}) == (10.0, 1.0, 0.0)
    assert cs.segment_index == 0
    assert cs.update(8.0, {"phi_deg": 80.0}) == (0.0, 5.0, 0.0)
    assert (cs.segment_index, cs.segment_start_s) == (1, 8.0)
    # the last segment holds whatever the signals do
    assert cs.update(20.0, {"phi_deg": 0.0}) == (0.0, 5.0, 0.0)
    copy = cs.copy()
    cs.reset()
    assert (cs.segment_index, cs.segment_start_s) == (0, 0.0)
    assert copy.segment_index == 1
    assert copy.update(21.0, LEVEL) == (0.0, 5.0, 0.0)
    assert cs.update(0.0, LEVEL) == (10.0, 1.0, 0.0)
    assert cs.required_signals == {"phi_deg"}


def test_end_time_switching_with_accumulated_time():
    ep = scenarios.load("pitch-doublet").sample(rng())
    cs = ep.commands
    seen = {}
    n = round(ep.duration_s / 0.005)
    for k in range(n):
        t = 0.0 + k * 0.005
        seen.setdefault(cs.update(t, {})[1], t)
    assert list(seen) == [1.0, 3.0, -1.0]
    assert seen[3.0] == pytest.approx(1.0, abs=1e-6)
    assert seen[-1.0] == pytest.approx(2.5, abs=1e-6)
    assert cs.segment_index == 3 and cs.update(9.0, {}) == (0.0, 1.0, 0.0)
    assert cs.segment_start_s == pytest.approx(4.0, abs=1e-6)


def test_float_time_a_hair_below_end_still_switches():
    cs = CommandSchedule(scenarios.load("pitch-doublet").commands)
    assert cs.update(sum([0.1] * 10) - 1e-12, {}) == (0.0, 3.0, 0.0)


def test_whichever_end_comes_first():
    sc = scenarios.load("wind-up-turn")
    cs = sc.sample(rng()).commands
    assert cs.update(1.0, {"phi_deg": 30.0}) == (30.0, 1.0, 0.0)
    assert cs.update(2.4, {"phi_deg": 61.0}) == (0.0, 2.0, 0.0)  # condition first
    cs.reset()
    assert cs.update(3.0, {"phi_deg": 40.0}) == (0.0, 2.0, 0.0)  # time first
    nz = [cs.update(t, {"phi_deg": 60.0})[1] for t in (5.9, 6.0, 9.0, 12.0, 15.0, 17.9)]
    assert nz == [2.0, 3.0, 4.0, 5.0, 6.0, 6.0]


def test_several_segments_can_end_in_one_call():
    cs = CommandSchedule(scenarios.load("roll-doublet").commands)
    assert cs.update(5.0, {}) == (0.0, 1.0, 0.0)
    assert cs.segment_index == 3


# ------------------------------------------------------------------ conditions and limits


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("phi_deg >= 80", Condition("phi_deg", ">=", 80.0)),
        ("  abs( beta_deg )<2.5 ", Condition("beta_deg", "<", 2.5, use_abs=True)),
        ("nz_g > -1e-1", Condition("nz_g", ">", -0.1)),
        ("time_s<=12", Condition("time_s", "<=", 12.0)),
    ],
)
def test_parse_condition(text, expected):
    assert parse_condition(text) == expected


def test_condition_holds():
    c = parse_condition("abs(phi_deg) >= 80")
    assert c.holds({"phi_deg": -80.0}) and not c.holds({"phi_deg": 79.0})
    assert not parse_condition("phi_deg >= 80").holds({"phi_deg": -85.0})
    assert parse_condition("q_deg_s < 0").holds({"q_deg_s": -0.1})


@pytest.mark.parametrize(
    "text", ["phi_deg == 80", "phi_deg >=", "80 <= phi_deg", "__import__('os') > 1", "phi > 1"]
)
def test_parse_condition_rejects(text):
    with pytest.raises(ValueError):
        parse_condition(text)


def test_limits_violated():
    lim = Limits()
    ok = {"alpha_deg": 5.0, "beta_deg": 0.0, "nz_g": 1.0, "mach": 0.6, "altitude_ft": 10000.0}
    assert lim.violated(ok) is None
    assert lim.violated({**ok, "alpha_deg": 41.0}) == "alpha_deg"
    assert lim.violated({**ok, "mach": 1.7}) == "mach"
    assert lim.violated({**ok, "altitude_ft": 400.0}) == "altitude_floor_ft"


# ------------------------------------------------------------------ bad input

BASE = """\
description = "test"
duration_s = 30.0

[initial]
mach = 0.6
altitude_ft = 10000.0

[[commands]]
p_deg_s = 10.0
nz_g = 1.0
end_when = "phi_deg >= 80"

[[commands]]
p_deg_s = 0.0
nz_g = 5.0
"""


def write(tmp_path: Path, text: str, name: str = "bad-case.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def load_error(tmp_path: Path, text: str) -> str:
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError) as info:
        scenarios.load(path)
    message = str(info.value)
    assert "bad-case.toml" in message
    assert isinstance(info.value, ValueError)
    return message


def test_base_is_valid(tmp_path):
    sc = scenarios.load(write(tmp_path, BASE))
    assert sc.id == "bad-case" and sc.dt_s == 0.0058 and sc.throttle == 1.0
    assert sc.limits == Limits()


def test_wrong_type(tmp_path):
    msg = load_error(tmp_path, BASE.replace("mach = 0.6", 'mach = "fast"'))
    assert msg.endswith(
        "bad-case.toml: field 'initial.mach': expected a number or [low, high], got 'fast'"
    )
    msg = load_error(tmp_path, BASE.replace("duration_s = 30.0", "duration_s = true"))
    assert "field 'duration_s'" in msg and "got true" in msg
    msg = load_error(tmp_path, BASE.replace("p_deg_s = 0.0", "p_deg_s = [1, 2]"))
    assert "field 'commands[1].p_deg_s'" in msg


def test_unknown_field_with_suggestion(tmp_path):
    msg = load_error(tmp_path, BASE.replace("mach = 0.6", "mahc = 0.6"))
    assert "field 'initial.mahc'" in msg
    assert "did you mean 'mach'?" in msg
    assert "mach, altitude_ft, heading_deg" in msg
    msg = load_error(tmp_path, "durration_s = 3.0\n" + BASE)
    assert "field 'durration_s'" in msg and "did you mean 'duration_s'?" in msg
    msg = load_error(tmp_path, BASE.replace("nz_g = 5.0", "nz_cmd_g = 5.0"))
    assert "field 'commands[1].nz_cmd_g'" in msg and "did you mean 'nz_g'?" in msg


def test_missing_field(tmp_path):
    msg = load_error(tmp_path, BASE.replace('description = "test"\n', ""))
    assert "field 'description': missing required field" in msg
    msg = load_error(tmp_path, BASE.replace("altitude_ft = 10000.0\n", ""))
    assert "field 'initial.altitude_ft': missing required field" in msg
    commandless = BASE.split("[[commands]]")[0]
    msg = load_error(tmp_path, commandless)
    assert "field 'commands'" in msg and "missing" in msg


@pytest.mark.parametrize(
    ("condition", "words"),
    [
        ("phi_deg => 80", ["malformed"]),
        ("phi_deg >= eighty", ["malformed"]),
        ("bank_deg >= 80", ["unknown signal 'bank_deg'"]),
        ("abs(phi) >= 80", ["unknown signal 'phi'", "did you mean 'phi_deg'?"]),
    ],
)
def test_bad_condition(tmp_path, condition, words):
    msg = load_error(tmp_path, BASE.replace("phi_deg >= 80", condition))
    assert "field 'commands[0].end_when'" in msg
    for w in words:
        assert w in msg


def test_low_greater_than_high(tmp_path):
    msg = load_error(tmp_path, BASE.replace("mach = 0.6", "mach = [0.9, 0.5]"))
    assert "field 'initial.mach'" in msg and "low 0.9 > high 0.5" in msg
    msg = load_error(tmp_path, BASE + "\n[limits]\nalpha_deg = [40.0, -15.0]\n")
    assert "field 'limits.alpha_deg'" in msg


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ("mach = 0.6", "mach = 2.5", "initial.mach"),
        ("mach = 0.6", "mach = [0.5, 2.1]", "initial.mach[1]"),
        ("altitude_ft = 10000.0", "altitude_ft = 70000.0", "initial.altitude_ft"),
        ("altitude_ft = 10000.0", "altitude_ft = 100.0", "initial.altitude_ft"),
        ("duration_s = 30.0", "duration_s = 0.0", "duration_s"),
        ("duration_s = 30.0", "duration_s = 30.0\ndt_s = 0.2", "dt_s"),
        ("duration_s = 30.0", "duration_s = 30.0\ndt_s = 0", "dt_s"),
        ("duration_s = 30.0", "duration_s = 30.0\nthrottle = 1.5", "throttle"),
    ],
)
def test_out_of_range(tmp_path, old, new, where):
    msg = load_error(tmp_path, BASE.replace(old, new))
    assert f"field '{where}'" in msg


def test_bad_failures(tmp_path):
    fail = '\n[[failures]]\nsurface = "left_stabilator"\nkind = "effectiveness"\nvalue = 3.0\n'
    assert "field 'failures[0].value'" in load_error(tmp_path, BASE + fail)
    msg = load_error(tmp_path, BASE + fail.replace("left_stabilator", "left_stab"))
    assert "field 'failures[0].surface'" in msg and "did you mean 'left_stabilator'?" in msg
    msg = load_error(tmp_path, BASE + fail.replace("value = 3.0", ""))
    assert "field 'failures[0].value': missing required field" in msg
    msg = load_error(tmp_path, BASE + fail.replace('"effectiveness"', '"stuck"'))
    assert "field 'failures[0].value'" in msg
    ok = BASE + fail.replace('"effectiveness"', '"stuck"').replace("value", "position_deg")
    (f,) = scenarios.load(write(tmp_path, ok, "ok.toml")).failures
    assert (f.kind, f.value, f.position_deg) == ("stuck", None, 3.0)


def test_bad_turbulence_and_noise(tmp_path):
    msg = load_error(tmp_path, BASE + '\n[turbulence]\nseverity = "strong"\n')
    assert "field 'turbulence.severity'" in msg and "light | moderate | severe" in msg
    msg = load_error(tmp_path, BASE + "\n[sensor_noise]\np_deg_s = -0.1\n")
    assert "field 'sensor_noise.p_deg_s'" in msg
    sc = scenarios.load(write(tmp_path, BASE + '\n[turbulence]\nseverity = "severe"\n', "t.toml"))
    assert sc.turbulence is not None
    assert (sc.turbulence.severity, sc.turbulence.wind_speed_20ft_kt) == ("severe", 45.0)


def test_bad_timeline(tmp_path):
    msg = load_error(tmp_path, BASE.replace('end_when = "phi_deg >= 80"\n', ""))
    assert "field 'commands[0]'" in msg and "unreachable" in msg
    msg = load_error(tmp_path, BASE + "end_time_s = 12.0\n")
    assert "field 'commands[1].end_time_s'" in msg and "last segment" in msg
    two_times = BASE.replace('end_when = "phi_deg >= 80"', "end_time_s = 5.0")
    two_times = two_times.replace("nz_g = 5.0", "nz_g = 5.0\nend_time_s = 4.0\n[[commands]]")
    msg = load_error(tmp_path, two_times)
    assert "field 'commands[1].end_time_s'" in msg and "must increase" in msg
    msg = load_error(tmp_path, BASE.split("[[commands]]")[0] + "[commands]\np_deg_s = 1.0\n")
    assert "field 'commands': expected an array of tables ([[commands]]), got a table" in msg
    both = BASE + "\n[random_commands]\nsegment_s = 1.0\np_deg_s = 0.0\nnz_g = 1.0\n"
    assert "field 'random_commands'" in load_error(tmp_path, both)


def test_bad_grid(tmp_path):
    grid = BASE + "\n[grid]\nmembers = [{ mach = 0.5 }, { mach = 0.5 }]\n"
    assert "duplicate member id 'bad-case/m0.5-h10000'" in load_error(tmp_path, grid)
    grid = BASE + "\n[grid]\nmembers = [{ mach = [0.5, 0.6] }]\n"
    assert "field 'grid.members[0].mach'" in load_error(tmp_path, grid)
    grid = BASE + "\n[grid]\nmembers = [{ mach = 0.5, alt_ft = 1.0 }]\n"
    msg = load_error(tmp_path, grid)
    assert "field 'grid.members[0].alt_ft'" in msg and "did you mean 'altitude_ft'?" in msg
    ok = BASE + "\n[grid]\nmembers = [{ mach = 0.55 }, { mach = 1.0, altitude_ft = 5000.0 }]\n"
    sc = scenarios.load(write(tmp_path, ok, "g.toml"))
    assert [m.id for m in scenarios.expand(sc)] == ["g/m0.55-h10000", "g/m1.0-h5000"]


def test_unknown_id_lists_available_with_suggestion():
    with pytest.raises(ScenarioError) as info:
        scenarios.load("hi-g-turn")
    msg = str(info.value)
    assert "unknown scenario id 'hi-g-turn'" in msg
    assert "did you mean 'high-g-turn'?" in msg
    assert all(sid in msg for sid in SHIPPED)


def test_toml_syntax_error(tmp_path):
    msg = load_error(tmp_path, BASE.replace("mach = 0.6", "mach = 0.6 0.7"))
    assert "invalid TOML" in msg and "line 5" in msg


def test_missing_file(tmp_path):
    with pytest.raises(ScenarioError, match=r"nope\.toml: no such file"):
        scenarios.load(tmp_path / "nope.toml")


# ------------------------------------------------------------------ bounds (issue 13, 15)


def _base_dict(**extra):
    data = {
        "id": "bounds",
        "description": "bounds",
        "duration_s": 10.0,
        "initial": {"mach": 0.6, "altitude_ft": 10000.0},
        "commands": [{"p_deg_s": 0.0, "nz_g": 1.0}],
    }
    data.update(extra)
    return data


@pytest.mark.parametrize(
    ("extra", "where"),
    [
        ({"duration_s": float("inf")}, "duration_s"),
        ({"duration_s": 1e6}, "duration_s"),
        ({"dt_s": 1e-300}, "dt_s"),
        ({"duration_s": 86400.0, "dt_s": 1e-4}, "duration_s"),  # 8.6e8 plant steps
    ],
)
def test_durations_and_steps_are_finite_and_bounded(extra, where):
    with pytest.raises(ScenarioError) as info:
        scenarios.from_dict(_base_dict(**extra), file="b.toml")
    assert info.value.field == where and "b.toml" in str(info.value)


def test_random_schedule_segment_count_is_bounded():
    data = _base_dict(duration_s=86400.0)
    del data["commands"]
    data["random_commands"] = {"segment_s": [0.01, 1.0], "p_deg_s": 0.0, "nz_g": 1.0}
    with pytest.raises(ScenarioError) as info:
        scenarios.from_dict(data, file="r.toml")
    assert info.value.field == "random_commands.segment_s" and "segments" in str(info.value)
    data["random_commands"]["segment_s"] = [10.0, 20.0]  # 8,640 segments at most: fine
    sc = scenarios.from_dict(data, file="r.toml")
    assert len(sc.sample(rng()).segments) <= scenarios.schema.MAX_RANDOM_SEGMENTS


def _random_dict(duration_s: float = 30.0, **fields):
    data = _base_dict(duration_s=duration_s)
    del data["commands"]
    data["random_commands"] = {"p_deg_s": [-60.0, 60.0], "nz_g": [-1.0, 6.0], **fields}
    return data


def _runs(segments, name: str, but: float | None = None) -> list[float]:
    """Lengths (s) of the runs of one command value over a drawn timeline (the last run
    reaches the end and is left out; so are runs of the value ``but``, where two drawn
    segments of it in a row make one run)."""
    ends = [s.end_time_s for s in segments[:-1]]
    values = [getattr(s, name) for s in segments]
    changes = [(t, a) for t, a, b in zip(ends, values, values[1:], strict=False) if a != b]
    starts = [0.0, *(t for t, _ in changes)]
    return [t - t0 for t0, (t, a) in zip(starts, changes, strict=False) if a != but]


def test_separate_p_and_nz_lengths_time_each_command_on_its_own_timeline():
    sc = scenarios.from_dict(_random_dict(p_segment_s=[0.5, 1.5], nz_segment_s=[8.0, 12.0]))
    rc = sc.random_commands
    assert rc.segment_s is None and rc.lengths == (Range(0.5, 1.5), Range(8.0, 12.0))
    for seed in range(10):
        segs = sc.sample(rng(seed)).segments
        ends = [s.end_time_s for s in segs]
        assert ends[-1] is None and all(np.diff([0.0, *ends[:-1]]) > 0)
        assert all(0.5 - 1e-9 <= x <= 1.5 + 1e-9 for x in _runs(segs, "p_deg_s"))
        nz_runs = _runs(segs, "nz_g")
        assert nz_runs and all(8.0 - 1e-9 <= x <= 12.0 + 1e-9 for x in nz_runs)
    a, b = sc.sample(rng(3)).segments, sc.sample(rng(3)).segments
    assert a == b  # all randomness from the rng
    # one given: the other command keeps segment_s
    one = scenarios.from_dict(_random_dict(segment_s=[1.0, 2.0], nz_segment_s=[8.0, 12.0]))
    assert one.random_commands.lengths == (Range(1.0, 2.0), Range(8.0, 12.0))
    segs = one.sample(rng(0)).segments
    assert all(1.0 - 1e-9 <= x <= 2.0 + 1e-9 for x in _runs(segs, "p_deg_s"))


@pytest.mark.parametrize(
    ("fields", "where", "text"),
    [
        ({"segment_s": 1.0, "p_segment_s": 1.0, "nz_segment_s": 5.0}, "segment_s", "not used"),
        ({"p_segment_s": 1.0}, "segment_s", "missing required field"),
        ({"segment_s": 1.0, "p_segment_s": 0.001}, "p_segment_s", "< dt_s"),
        ({"p_segment_s": [2.0, 1.0], "nz_segment_s": 5.0}, "p_segment_s", "low"),
        ({"p_segment_s": "short", "nz_segment_s": 5.0}, "p_segment_s", "number or [low, high]"),
        ({"segment_s": 1.0, "nz_segment_s": 0.003}, "nz_segment_s", "< dt_s"),
    ],
)
def test_separate_lengths_are_validated_with_the_field_named(fields, where, text):
    with pytest.raises(ScenarioError) as info:
        scenarios.from_dict(_random_dict(duration_s=40.0, **fields), file="r.toml")
    assert info.value.field == f"random_commands.{where}", str(info.value)
    assert text in str(info.value) and "r.toml" in str(info.value)


def test_segment_bound_counts_both_timelines():
    data = _random_dict(duration_s=86400.0, segment_s=[10.0, 20.0])  # 8,640 segments at most
    assert scenarios.from_dict(data).random_commands.most_segments(86400.0) == 8640.0
    data["random_commands"]["nz_segment_s"] = [20.0, 30.0]  # and 4,320 more
    with pytest.raises(ScenarioError) as info:
        scenarios.from_dict(data, file="r.toml")
    assert info.value.field == "random_commands.segment_s" and "1.3e+04 segments" in str(info.value)


def test_misspelled_separate_length_is_suggested(tmp_path):
    text = BASE.split("[[commands]]")[0] + (
        "[random_commands]\np_segments_s = 1.0\nsegment_s = 1.0\np_deg_s = 0.0\nnz_g = 1.0\n"
    )
    msg = load_error(tmp_path, text)
    assert "random_commands.p_segments_s" in msg and "did you mean 'p_segment_s'" in msg


def test_start_at_the_altitude_floor_is_refused_at_load(tmp_path):
    text = BASE + "\n[limits]\naltitude_floor_ft = 10000.0\n"
    msg = load_error(tmp_path, text)
    assert "field 'initial.altitude_ft'" in msg and "at or below" in msg


def test_spike_sensor_failure_is_parsed_and_validated(tmp_path):
    spike = '\n[[failures]]\nkind = "spike"\nsignal = "q_deg_s"\nvalue = 100.0\nonset_s = 5.0\n'
    (f,) = scenarios.load(write(tmp_path, BASE + spike, "s.toml")).failures
    assert (f.kind, f.signal, f.value, f.onset_s, f.samples, f.surface) == (
        "spike", "q_deg_s", 100.0, 5.0, 1, None,
    )  # fmt: skip
    assert f.is_sensor
    msg = load_error(tmp_path, BASE + spike.replace("q_deg_s", "q_rad_s"))
    assert "field 'failures[0].signal'" in msg and "did you mean 'q_deg_s'?" in msg
    msg = load_error(tmp_path, BASE + spike + "samples = 0\n")
    assert "field 'failures[0].samples'" in msg
    msg = load_error(tmp_path, BASE + spike + 'surface = "rudder"\n')
    assert "field 'failures[0].surface'" in msg
    msg = load_error(tmp_path, BASE + spike.replace("value = 100.0\n", ""))
    assert "field 'failures[0].value': missing required field" in msg


def test_initial_position_is_part_of_the_scenario(tmp_path):
    text = BASE.replace("altitude_ft = 10000.0", "altitude_ft = 10000.0\nlatitude_deg = 36.2\n"
                        "longitude_deg = -115.0")  # fmt: skip
    ep = scenarios.load(write(tmp_path, text, "pos.toml")).sample(rng())
    assert (ep.latitude_deg, ep.longitude_deg) == (36.2, -115.0)
    msg = load_error(tmp_path, BASE.replace("altitude_ft = 10000.0", "altitude_ft = 1e4\n"
                                            "latitude_deg = 95.0"))  # fmt: skip
    assert "field 'initial.latitude_deg'" in msg


@pytest.mark.parametrize(
    "kind, fields, parsed",
    [
        ("hard_over", 'surface = "rudder"\nlimit = "low"\n', {"surface": "rudder", "limit": "low"}),
        ("sensor_bias", 'signal = "mach"\nvalue = -0.05\n', {"signal": "mach", "value": -0.05}),
        ("sensor_delay", 'signal = "nz_g"\ndelay_s = 0.1\n', {"signal": "nz_g", "value": 0.1}),
    ],
)
def test_hard_over_and_sensor_failures_are_parsed(tmp_path, kind, fields, parsed):
    text = BASE + f'\n[[failures]]\nkind = "{kind}"\nonset_s = 2.0\n' + fields
    (f,) = scenarios.load(write(tmp_path, text, "k.toml")).failures
    assert f.kind == kind and f.onset_s == 2.0 and f.is_sensor == (kind != "hard_over")
    assert {k: getattr(f, k) for k in parsed} == parsed


@pytest.mark.parametrize(
    "table, field, words",
    [
        ('kind = "hard_over"\nsurface = "rudder"\n', "limit", "missing required field"),
        ('kind = "hard_over"\nsurface = "rudder"\nlimit = "top"\n', "limit", "low | high"),
        ('kind = "hard_over"\nsurface = "rudder"\nlimit = "low"\nvalue = 1.0\n', "value",
         "not used for kind = 'hard_over' (it takes: surface, limit)"),
        ('kind = "sensor_bias"\nsignal = "nz_g"\n', "value", "missing required field"),
        ('kind = "sensor_bias"\nsignal = "nzg"\nvalue = 1.0\n', "signal", "did you mean 'nz_g'"),
        ('kind = "sensor_bias"\nsignal = "nz_g"\nvalue = 1e6\n', "value", "[-10000, 10000]"),
        ('kind = "sensor_delay"\nsignal = "nz_g"\nvalue = 0.1\n', "value", "delay_s"),
        ('kind = "sensor_delay"\nsignal = "nz_g"\ndelay_s = 0.0\n', "delay_s", "[0.001, 10]"),
        ('kind = "sensor_delay"\nsurface = "rudder"\nsignal = "nz_g"\ndelay_s = 0.1\n', "surface",
         "not used"),
    ],
)  # fmt: skip
def test_hard_over_and_sensor_failure_errors_name_the_field(tmp_path, table, field, words):
    msg = load_error(tmp_path, BASE + "\n[[failures]]\n" + table)
    assert f"field 'failures[0].{field}'" in msg and words in msg


def test_depends_on_seed_marks_the_stochastic_shipped_scenarios():
    loaded = [scenarios.load(sid) for sid, _ in scenarios.available()]
    seeded = {sc.id for sc in loaded if not sc.is_grid and sc.depends_on_seed}
    assert {"rl-train", "sensor-noise", "turbulence"} <= seeded
    for sid in ("high-g-turn", "left-stab-loss-30", "stuck-rudder", "pitch-doublet"):
        assert sid not in seeded
    assert all(not m.depends_on_seed for m in scenarios.expand("high-g-turn-grid"))
