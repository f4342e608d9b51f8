"""The Gymnasium environment on the real JSBSim plant (no mocks)."""

import importlib
import importlib.metadata
import math
import pickle
import warnings
from collections.abc import Mapping

import gymnasium
import numpy as np
import pytest
from gymnasium.error import ResetNeeded
from gymnasium.utils.env_checker import check_env

import nnfc_gym
import scenarios
from nnfc_gym import metrics
from nnfc_gym.acmi import FT_TO_M, read_acmi
from nnfc_gym.env import (
    ACTION_SURFACES,
    END_REASONS,
    HISTORY_FIELDS,
    OBS_FIELDS,
    F18Env,
    RewardConfig,
)
from nnfc_gym.plant import MODEL_ENVELOPE, STATE_FIELDS, SURFACE_LIMITS_DEG, PlantState

ENV_ID = "nnfc_gym/F18-v0"
DT = 0.0058


def _short(duration_s=0.5, **extra) -> scenarios.Scenario:
    """A short fixed scenario (Mach 0.6, 10,000 ft, 1 g, p = 0) built from a dict."""
    data = {
        "id": "short",
        "description": "short test scenario",
        "duration_s": duration_s,
        "initial": {"mach": 0.6, "altitude_ft": 10000.0},
        "commands": [{"p_deg_s": 0.0, "nz_g": 1.0}],
    }
    data.update(extra)
    return scenarios.from_dict(data)


def _rollout(env, seed, n, action_seed=11):
    """obs (n+1, 22), rewards (n,) under small random actions about the trim."""
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    trim = env.unwrapped.trim_action
    out, rew = [obs], []
    for _ in range(n):
        a = (trim + rng.normal(0.0, 0.05, 3)).astype(np.float32)
        obs, r, term, trunc, _ = env.step(a)
        out.append(obs)
        rew.append(r)
        if term or trunc:
            break
    return np.array(out), np.array(rew)


@pytest.fixture(scope="module")
def hgt():
    return F18Env("high-g-turn")


# ------------------------------------------------------------------------------- registration
def test_registered_and_reimport_safe():
    assert ENV_ID in gymnasium.registry
    assert gymnasium.registry[ENV_ID].entry_point == "nnfc_gym.env:F18Env"
    importlib.reload(nnfc_gym)  # must not raise on double registration
    assert nnfc_gym.__version__ == importlib.metadata.version("nnfc-gym")  # one version
    env = gymnasium.make(ENV_ID, scenario="high-g-turn")
    assert isinstance(env.unwrapped, F18Env)
    assert env.unwrapped.max_episode_steps == math.ceil(30.0 / DT)
    env.close()


def test_gymnasium_check_env():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker's warnings count as failures
        check_env(gymnasium.make(ENV_ID, scenario="high-g-turn").unwrapped)
        check_env(gymnasium.make(ENV_ID, scenario="rl-train", render_mode="rgb_array").unwrapped)


def test_stable_baselines3_check_env():
    sb3_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    sb3_checker.check_env(F18Env("high-g-turn"), warn=True)


# -------------------------------------------------------------------------------- determinism
@pytest.mark.parametrize("scenario_id", ["high-g-turn", "sensor-noise", "turbulence"])
def test_seeded_determinism_bit_for_bit(scenario_id):
    a, b = F18Env(scenario_id), F18Env(scenario_id)
    oa, ra = _rollout(a, seed=3, n=300)
    _rollout(a, seed=99, n=50)  # a different episode in between must not leak into the next
    oa2, ra2 = _rollout(a, seed=3, n=300)
    ob, rb = _rollout(b, seed=3, n=300)
    assert oa.shape == (301, len(OBS_FIELDS))
    for o, r in ((oa2, ra2), (ob, rb)):
        np.testing.assert_array_equal(o, oa)
        np.testing.assert_array_equal(r, ra)
    if scenario_id != "high-g-turn":  # the seed must matter where there is randomness
        oc, _ = _rollout(b, seed=4, n=300)
        assert not np.array_equal(oc, oa)


def test_sensor_noise_only_in_observation():
    env = F18Env("sensor-noise")
    obs, info = env.reset(seed=0)
    i = OBS_FIELDS.index
    truth = env.plant.state()
    assert info["state"] == truth.as_dict()
    assert obs[i("p_deg_s")] != np.float32(truth.p_deg_s)  # noisy (truth p = 0 at trim)
    assert obs[i("mach")] == np.float32(truth.mach)  # mach is not a noisy signal
    noisy = []
    for _ in range(200):
        obs, _, _, _, info = env.step(env.trim_action)
        noisy.append(obs[i("alpha_deg")] - info["state"]["alpha_deg"])
    assert 0.07 < np.std(noisy) < 0.13  # scenario: alpha noise sd 0.1 deg


def test_random_scenario_trims_at_any_heading():
    env = F18Env("rl-train")
    psis = []
    for seed in range(6):
        _, info = env.reset(seed=seed)
        ep = info["episode"]
        assert info["state"]["psi_deg"] == pytest.approx(ep["heading_deg"] % 360.0, abs=1e-6)
        assert info["state"]["beta_deg"] == pytest.approx(0.0, abs=1e-6)
        assert info["state"]["mach"] == pytest.approx(ep["mach"], rel=1e-9)
        psis.append(ep["heading_deg"])
    assert np.ptp(psis) > 90.0


# ------------------------------------------------------------------------------- vector envs
@pytest.mark.parametrize("mode", ["sync", "async"])
def test_make_vec(mode):
    envs = gymnasium.make_vec(ENV_ID, num_envs=2, vectorization_mode=mode, scenario="high-g-turn")
    try:
        obs, info = envs.reset(seed=[1, 2])
        assert obs.shape == (2, len(OBS_FIELDS)) and obs.dtype == np.float32
        for _ in range(5):
            obs, rew, term, trunc, info = envs.step(np.zeros((2, 3), np.float32))
        assert rew.shape == (2,) and np.isfinite(rew).all()
        assert not term.any() and not trunc.any()
        np.testing.assert_allclose(info["time_s"], 5 * DT)
    finally:
        envs.close()


# ------------------------------------------------------------------------------------ actions
def test_action_mapping(hgt):
    hgt.reset(seed=0)
    lo = np.array([SURFACE_LIMITS_DEG[s][0] for s in ACTION_SURFACES])
    hi = np.array([SURFACE_LIMITS_DEG[s][1] for s in ACTION_SURFACES])
    np.testing.assert_allclose(hgt.action_to_surfaces([-1, -1, -1]), lo)
    np.testing.assert_allclose(hgt.action_to_surfaces([1, 1, 1]), hi)
    np.testing.assert_allclose(hgt.action_to_surfaces([0, 0, 0]), [-6.75, -6.75, 0.0])
    np.testing.assert_allclose(hgt.action_to_surfaces([5, -7, 2]), [10.5, -24.0, 30.0])  # clip
    deg = np.array([-3.0, 2.0, -10.0])
    np.testing.assert_allclose(hgt.action_to_surfaces(hgt.surfaces_to_action(deg)), deg, atol=1e-5)
    s = hgt.trim.stabilator_deg
    np.testing.assert_allclose(hgt.action_to_surfaces(hgt.trim_action), [s, s, 0.0], atol=1e-5)
    # out-of-box actions are clipped: the same commands as the box edge
    _, _, _, _, info = hgt.step(np.array([3.0, -3.0, 0.5], np.float32))
    assert info["surfaces_cmd_deg"] == pytest.approx(
        {"left_stabilator": 10.5, "right_stabilator": -24.0, "rudder": 15.0}
    )


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_action_names_the_entry(hgt, bad):
    hgt.reset(seed=0)
    with pytest.raises(ValueError, match=r"\[1\] right_stabilator"):
        hgt.step(np.array([0.0, bad, 0.0], np.float32))
    with pytest.raises(ValueError, match="shape"):
        hgt.step(np.zeros(4, np.float32))
    hgt.step(hgt.trim_action)  # a rejected action leaves the episode usable


# ---------------------------------------------------------------------------------- scenarios
def test_unknown_scenario_id_is_named():
    with pytest.raises(scenarios.ScenarioError, match="high-g-trun"):
        F18Env("high-g-trun")


def test_grid_id_lists_members():
    with pytest.raises(ValueError, match=r"high-g-turn-grid/m0\.5-h10000") as exc:
        gymnasium.make(ENV_ID, scenario="high-g-turn-grid")
    assert "high-g-turn-grid/m0.9-h20000" in str(exc.value)
    env = F18Env("high-g-turn-grid/m0.7-h10000")
    _, info = env.reset(seed=0)
    assert info["episode"]["mach"] == 0.7


def test_malformed_scenario_file_names_file_and_field(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text(
        'description = "x"\nduration_s = 1.0\n[initial]\nmach = "fast"\naltitude_ft = 1e4\n'
        "[[commands]]\nnz_g = 1.0\n"
    )
    with pytest.raises(scenarios.ScenarioError) as exc:
        F18Env(str(path))
    assert "broken.toml" in str(exc.value) and "initial.mach" in str(exc.value)
    assert exc.value.field == "initial.mach"


def test_scenario_object_and_reset_options():
    env = F18Env(_short(1.0))
    _, info = env.reset(seed=0, options={"mach": 0.7, "altitude_ft": 15000.0, "heading_deg": 45})
    assert info["state"]["mach"] == pytest.approx(0.7)
    assert info["state"]["altitude_ft"] == pytest.approx(15000.0)
    assert info["state"]["psi_deg"] == pytest.approx(45.0)
    with pytest.raises(ValueError, match="throttle"):
        env.reset(options={"throttle": 0.5})


# ------------------------------------------------------------------------------ episode ends
@pytest.mark.parametrize(
    ("action", "expected"),
    [([-1.0, -1.0, 0.0], {"alpha_limit", "nz_limit"}), ([1.0, 1.0, 0.0], None)],
)
def test_fixed_action_rollout_ends_with_a_reason(action, expected):
    env = gymnasium.make(ENV_ID, scenario="high-g-turn")
    env.reset(seed=0)
    a = np.array(action, np.float32)
    n = 0
    while True:
        obs, r, term, trunc, info = env.step(a)
        n += 1
        assert np.isfinite(r) and env.observation_space.contains(obs)
        if term or trunc:
            break
    assert term and not trunc
    assert info["end_reason"] in END_REASONS and info["end_reason"] != "time_limit"
    if expected is not None:
        assert info["end_reason"] in expected
    assert n < env.unwrapped.max_episode_steps
    with pytest.raises(ResetNeeded, match=info["end_reason"]):
        env.step(a)
    env.reset(seed=1)
    env.step(a)  # usable again after reset


def test_truncation_at_scenario_end():
    env = F18Env(_short(0.5))
    assert env.max_episode_steps == math.ceil(0.5 / DT) == 87
    _, info = env.reset(seed=0)
    assert info["end_reason"] is None
    for k in range(1, 88):
        _, _, term, trunc, info = env.step(env.trim_action)
        if k < 87:
            assert not (term or trunc) and info["end_reason"] is None
    assert trunc and not term and info["end_reason"] == "time_limit"
    assert info["time_s"] == pytest.approx(87 * DT)
    with pytest.raises(ResetNeeded):
        env.step(env.trim_action)


def test_ground_contact_and_altitude_floor():
    low = _short(20.0, initial={"mach": 0.6, "altitude_ft": 300.0}, limits={"altitude_floor_ft": 0})
    env = F18Env(low)
    env.reset(seed=0)
    s = env.trim.stabilator_deg
    info = _run_to_end(env, env.surfaces_to_action([s + 1.0, s + 1.0, 0.0]))  # gentle dive
    assert info["end_reason"] == "ground_contact"
    assert info["state"]["altitude_agl_ft"] < 10.0

    floor = _short(20.0, limits={"altitude_floor_ft": 9950.0})
    env = F18Env(floor)
    env.reset(seed=0)
    s = env.trim.stabilator_deg
    info = _run_to_end(env, env.surfaces_to_action([s + 1.0, s + 1.0, 0.0]))
    assert info["end_reason"] == "altitude_floor"
    assert 9900.0 < info["state"]["altitude_ft"] < 9950.0


def _run_to_end(env, action):
    while True:
        _, r, term, trunc, info = env.step(action)
        assert np.isfinite(r)
        if term or trunc:
            return info


def test_diverging_simulation_ends_with_non_finite_state():
    env = F18Env(_short(2.0))
    env.reset(seed=0)
    env.step(env.trim_action)
    # make the real JSBSim aircraft diverge: a NaN aerodynamic effectiveness poisons the moments,
    # then the rates and the whole state
    env.plant.fdm["failures/left-stab-effectiveness"] = math.nan
    last = None
    for _ in range(10):
        obs, r, term, trunc, info = env.step(env.trim_action)
        assert np.isfinite(obs).all() and np.isfinite(r)
        if term or trunc:
            break
        last = obs
    assert term and not trunc and info["end_reason"] == "non_finite_state"
    assert math.isnan(info["state"]["p_deg_s"])  # info carries the (non-finite) truth
    np.testing.assert_array_equal(obs, last)  # the last finite observation
    with pytest.raises(ResetNeeded):
        env.step(env.trim_action)
    env.reset(seed=0)  # the plant recovers at reset (failures are cleared)
    _, r, *_ = env.step(env.trim_action)
    assert np.isfinite(r)


def test_failure_applied_at_onset():
    sc = _short(
        1.0,
        failures=[
            {"surface": "left_stabilator", "kind": "effectiveness", "value": 0.7},
            {"surface": "rudder", "kind": "stuck", "position_deg": 5.0, "onset_s": 0.2},
        ],
    )
    env = F18Env(sc)
    _, info = env.reset(seed=0)
    assert info["failures"] == {"left_stabilator": {"effectiveness": 0.7}}
    seen = None
    for _ in range(60):
        _, _, _, _, info = env.step(env.surfaces_to_action([-1.0, -1.0, -10.0]))
        if "rudder" in info["failures"]:
            seen = info["time_s"] if seen is None else seen
        else:
            assert info["time_s"] < 0.2 - 1e-9
    assert seen is not None and 0.2 - 1e-9 <= seen < 0.2 + DT
    assert info["failures"]["rudder"] == {"stuck_deg": 5.0}
    assert info["state"]["rudder_deg"] == pytest.approx(5.0)  # held despite the -10 command


# ------------------------------------------------------------------------- info, reward, skip
def test_info_contents_and_reward_from_metrics():
    env = F18Env(_short(1.0))
    _, info = env.reset(seed=0)
    assert set(info) >= {
        "state",
        "commands",
        "failures",
        "segment_index",
        "time_s",
        "end_reason",
        "surfaces_cmd_deg",
        "reward_terms",
        "trim",
    }
    rng = np.random.default_rng(0)
    for _ in range(30):
        _, r, _, _, info = env.step(rng.uniform(-0.3, 0.3, 3).astype(np.float32))
    assert info["state"] == PlantState.from_array(env.plant.state_array()).as_dict()
    assert list(info["state"]) == list(STATE_FIELDS)
    assert info["commands"] == {"p_cmd_deg_s": 0.0, "nz_cmd_g": 1.0, "beta_cmd_deg": 0.0}
    terms = info["reward_terms"]
    assert r == pytest.approx(-(terms["p"] + terms["nz"] + terms["beta"] + terms["rate"]))
    # the reward is metrics.step_reward of the recorded truth
    h = env.history()
    assert list(h) == list(HISTORY_FIELDS) and h["time_s"].size == 31
    rates = [np.diff(h[k]) / DT for k in ("left_stab_deg", "right_stab_deg", "rudder_deg")]
    e = metrics.tracking_errors(
        h["p_cmd_deg_s"], h["p_deg_s"], h["nz_cmd_g"], h["nz_g"], h["beta_cmd_deg"], h["beta_deg"]
    )
    expected = metrics.step_reward(*(x[1:] for x in e), *rates, env.reward_config)
    np.testing.assert_allclose(h["reward"][1:], expected, rtol=1e-9, atol=1e-12)
    assert r == pytest.approx(expected[-1], rel=1e-12)


@pytest.mark.parametrize("frame_skip", [1, 3])
def test_reward_is_metrics_step_reward_bit_for_bit(frame_skip):
    """The env's inlined reward is exactly metrics.step_reward of each plant step, also after
    the reward config is replaced; the env step's reward is their mean."""
    cfg = RewardConfig(p_scale_deg_s=7.0, w_beta=0.3, w_rate=0.2, rate_limits_deg_s=(30, 35, 70))
    env = F18Env("roll-doublet", frame_skip=frame_skip)
    env.reset(seed=0)
    rng = np.random.default_rng(frame_skip)
    rewards = []
    for k in range(60):
        if k == 30:
            env.reward_config = cfg
        _, r, *_ = env.step(rng.uniform(-0.6, 0.6, 3).astype(np.float32))
        rewards.append(r)
    h = {k: v.tolist() for k, v in env.history().items()}
    for j in range(1, len(h["time_s"])):
        c = RewardConfig() if j <= 30 * frame_skip else cfg
        expected = metrics.step_reward(
            h["p_cmd_deg_s"][j] - h["p_deg_s"][j],
            h["nz_cmd_g"][j] - h["nz_g"][j],
            h["beta_cmd_deg"][j] - h["beta_deg"][j],
            *(
                (h[name][j] - h[name][j - 1]) * (1.0 / DT)
                for name in ("left_stab_deg", "right_stab_deg", "rudder_deg")
            ),
            c,
        )
        assert h["reward"][j] == expected
    per_env_step = np.reshape(h["reward"][1:], (-1, frame_skip)).mean(axis=1)
    np.testing.assert_allclose(rewards, per_env_step, rtol=1e-14, atol=0)
    with pytest.raises(TypeError, match="RewardConfig"):
        env.reward_config = {"w_p": 1.0}


@pytest.mark.parametrize("frame_skip", [1, 3])
def test_command_schedule_replays_from_history(frame_skip):
    """The env calls the schedule's update only where a segment may end: replaying update on
    every recorded plant step gives the recorded commands."""
    sc = _short(
        3.0,
        commands=[
            {"p_deg_s": 5.0, "nz_g": 1.0, "end_when": "time_s >= 0.1"},
            {"p_deg_s": -5.0, "nz_g": 2.0, "end_time_s": 0.3},
            {"p_deg_s": 3.0, "nz_g": 1.5, "end_when": "abs(phi_deg) > 2"},
            {"p_deg_s": 0.0, "nz_g": 1.2, "end_time_s": 1.5},
            {"p_deg_s": 0.0, "nz_g": 1.0},
        ],
    )
    env = F18Env(sc, frame_skip=frame_skip)
    env.reset(seed=0)
    s = env.trim.stabilator_deg
    roll = env.surfaces_to_action([s - 2.0, s + 2.0, 0.0])
    seen = set()
    while True:
        *_, term, trunc, info = env.step(roll)
        seen.add(info["segment_index"])
        if term or trunc:
            break
    assert seen == {0, 1, 2, 3, 4}  # every kind of end was crossed
    h = env.history()
    sched = scenarios.CommandSchedule(env.episode.commands.segments)
    for k in range(h["time_s"].size):
        p, nz, b = sched.update(float(h["time_s"][k]), {"phi_deg": float(h["phi_deg"][k])})
        assert (p, nz, b) == (h["p_cmd_deg_s"][k], h["nz_cmd_g"][k], h["beta_cmd_deg"][k])


def test_observation_is_the_documented_layout():
    """The observation, from the info's truth and commands, field by field (float32 of the
    float64 values; errors are command minus the sensed value)."""
    env = F18Env(_short(2.0, commands=[{"p_deg_s": 20.0, "nz_g": 3.0}]))
    env.reset(seed=0)
    rng = np.random.default_rng(3)
    seen = []
    for _ in range(150):
        obs, *_, info = env.step(rng.uniform(-0.5, 0.5, 3).astype(np.float32))
        # a fresh writeable array each step, sharing no memory with any earlier observation
        assert obs.flags.writeable and not any(np.shares_memory(obs, o) for o in seen[-300:])
        seen.append(obs)
        x, c = info["state"], info["commands"]
        expected = {
            **c,
            "p_err_deg_s": c["p_cmd_deg_s"] - x["p_deg_s"],
            "nz_err_g": c["nz_cmd_g"] - x["nz_g"],
            "beta_err_deg": c["beta_cmd_deg"] - x["beta_deg"],
            "sin_psi": math.sin(math.radians(x["psi_deg"])),
            "cos_psi": math.cos(math.radians(x["psi_deg"])),
            **x,
        }
        assert obs.dtype == np.float32 and obs.shape == (len(OBS_FIELDS),)
        for k, name in enumerate(OBS_FIELDS):
            assert obs[k] == pytest.approx(np.float32(expected[name]), rel=1e-6, abs=1e-6), name


def test_observation_clip_path_equals_pack_path():
    """The observation of a state is the same array whether packed directly or clipped."""
    env = F18Env(_short(2.0, commands=[{"p_deg_s": 20.0, "nz_g": 3.0}]))
    env.reset(seed=0)
    for _ in range(50):
        env.step(np.array([0.3, -0.2, 0.4], np.float32))
    x = tuple(env.plant.state_array().tolist())
    env._corrupt_from = math.inf  # the truth: packed as it is
    packed = env._sense(x, None).copy()
    env._corrupt_from = -math.inf  # as for a sensed state (nothing to add here): clipped
    clipped = env._sense(x, None)
    np.testing.assert_array_equal(packed, clipped)


def test_info_and_obs_stay_valid_after_later_steps():
    env = F18Env(_short(1.0))
    env.reset(seed=0)
    a = np.array([0.2, -0.3, 0.4], np.float32)
    obs, r, _, _, info = env.step(a)
    kept = (obs.copy(), r, {k: (dict(v) if isinstance(v, dict) else v) for k, v in info.items()})
    for _ in range(5):
        env.step(-a)
    np.testing.assert_array_equal(obs, kept[0])
    assert info == kept[2] and info["reward_terms"]["total"] == r
    assert list(info["state"]) == list(STATE_FIELDS) and len(info["state"]) == len(STATE_FIELDS)
    state = info["state"]  # a read-only view (StateView), built in O(1) per step
    assert isinstance(state, Mapping) and "mach" in state and "nope" not in state
    assert type(state.as_dict()) is dict and state.as_dict() == dict(state) == state
    assert pickle.loads(pickle.dumps(state)) == state
    with pytest.raises(KeyError):
        state["nope"]


def test_observations_across_blocks_stay_as_returned_and_history_survives_growth():
    """Observations are rows of blocks of 256 made ahead: over a block boundary each one still
    holds what it held when returned. The history keeps its rows when its array grows."""
    env = F18Env(_short(2.0))
    env.reset(seed=0)
    a = np.array([0.2, -0.3, 0.4], np.float32)
    kept = []
    for k in range(300):
        obs, *_ = env.step(a if k % 2 else -a)
        kept.append((obs, obs.copy()))
        if k == 20:
            before = env.history()
            env._grow()  # as an episode past the first capacity does
    for obs, copy in kept:
        np.testing.assert_array_equal(obs, copy)
    seen = [o for o, _ in kept]
    assert not any(np.shares_memory(seen[i], seen[j]) for i in range(250, 262) for j in range(i))
    h = env.history()
    assert h["time_s"].size == 301
    for name, column in before.items():
        np.testing.assert_array_equal(h[name][: column.size], column)


def test_reward_config_kwarg():
    env = F18Env(_short(1.0), reward=RewardConfig(w_p=0, w_nz=0, w_beta=0, w_rate=0))
    env.reset(seed=0)
    _, r, *_ = env.step(np.array([1.0, -1.0, 1.0], np.float32))
    assert r == 0.0
    env = gymnasium.make(ENV_ID, scenario=_short(1.0), reward={"w_nz": 2.0})
    assert env.unwrapped.reward_config.w_nz == 2.0


def test_frame_skip():
    one, four = F18Env(_short(1.0)), F18Env(_short(1.0), frame_skip=4)
    assert four.max_episode_steps == math.ceil(1.0 / (4 * DT))
    assert one.max_episode_steps == math.ceil(1.0 / DT)
    one.reset(seed=0)
    four.reset(seed=0)
    a = np.array([0.2, 0.3, 0.1], np.float32)
    for _ in range(4):
        o1, *_ = one.step(a)
    o4, r4, _, _, info = four.step(a)
    np.testing.assert_array_equal(o1, o4)  # same action repeated: same state
    assert info["time_s"] == pytest.approx(4 * DT)
    assert r4 == pytest.approx(np.mean(four.history()["reward"][1:]))
    assert _episode_length(four) == math.ceil(_episode_length(one) / 4)


def _episode_length(env) -> int:
    env.reset(seed=0)
    steps = 0
    while True:
        *_, term, trunc, _ = env.step(env.trim_action)
        steps += 1
        if term or trunc:
            return steps


# ----------------------------------------------------------------------------- render, acmi
def test_rgb_array_render():
    env = gymnasium.make(ENV_ID, scenario=_short(1.0), render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(20):
        env.step(env.unwrapped.trim_action)
    img = env.render()
    assert isinstance(img, np.ndarray) and img.dtype == np.uint8
    assert img.ndim == 3 and img.shape[2] == 3 and img.shape[0] > 100 and img.shape[1] > 100
    assert img.std() > 0  # something was drawn


def test_acmi_written_whole(tmp_path):
    path = tmp_path / "ep{episode}.acmi"
    env = F18Env(_short(0.3), acmi_path=path)
    env.reset(seed=0)
    _run_to_end(env, env.trim_action)
    first = tmp_path / "ep0.acmi"
    assert first.exists()  # written at the episode's end
    h = env.history()
    track = read_acmi(first)
    assert track["t_s"].size == h["time_s"].size
    np.testing.assert_allclose(track["alt_m"], h["altitude_ft"] * FT_TO_M, atol=0.01)
    np.testing.assert_allclose(track["pitch_deg"], h["theta_deg"], atol=0.01)
    assert track["type"] == "Air+FixedWing"
    env.reset(seed=1)
    for _ in range(10):
        env.step(env.trim_action)
    env.close()  # an unfinished episode is written at close
    assert read_acmi(tmp_path / "ep1.acmi")["t_s"].size == 11
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ep0.acmi", "ep1.acmi"]


# --------------------------------------------------------- boundaries (issue 13), spikes
@pytest.mark.parametrize(
    ("options", "name"),
    [({"mach": 5.0}, "'mach'"), ({"altitude_ft": 75000.0}, "'altitude_ft'"),
     ({"altitude_ft": 400.0}, "altitude_floor_ft")],
)  # fmt: skip
def test_reset_options_outside_the_envelope_are_refused(options, name):
    env = F18Env(_short(1.0))
    with pytest.raises(ValueError, match=name):
        env.reset(seed=0, options=options)
    env.reset(seed=0, options={"mach": 0.7})  # the env stays usable


def test_scenario_beyond_the_models_envelope_is_refused(monkeypatch):
    # the schema's own bounds (Mach <= 2) sit inside today's model; a model stated to hold to
    # Mach 1.6 only must refuse a Mach 2 start
    monkeypatch.setitem(MODEL_ENVELOPE, "mach", (0.1, 1.6))
    sc = _short(1.0, initial={"mach": 2.0, "altitude_ft": 60000.0}, limits={"mach": [0.15, 2.5]})
    with pytest.raises(scenarios.ScenarioError) as info:
        F18Env(sc)
    assert info.value.field == "initial.mach" and "envelope" in str(info.value)


def test_unwritable_acmi_path_is_refused_when_the_env_is_made(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    with pytest.raises(ValueError, match="acmi_path"):
        F18Env(_short(0.1), acmi_path=blocker / "track.acmi")


def test_failed_acmi_write_keeps_the_last_transition(tmp_path):
    folder = tmp_path / "tracks"
    env = F18Env(_short(0.05), acmi_path=folder / "t.acmi")
    env.reset(seed=0)
    folder.rmdir()  # made by the check when the env was made
    folder.write_text("now a file")  # the folder cannot be made any more
    with pytest.warns(RuntimeWarning, match="ACMI track not written"):
        while True:
            _, r, term, trunc, info = env.step(env.trim_action)
            if term or trunc:
                break
    assert trunc and np.isfinite(r) and info["end_reason"] == "time_limit"
    assert "t.acmi" in info["acmi_error"]


def test_spike_replaces_an_observed_signal_for_its_samples():
    spike = {"kind": "spike", "signal": "q_deg_s", "value": 100.0, "onset_s": 0.05, "samples": 2}
    env = F18Env(_short(0.2, failures=[spike]))
    ref = F18Env(_short(0.2))
    env.reset(seed=0)
    ref.reset(seed=0)
    q = OBS_FIELDS.index("q_deg_s")
    spiked = []
    for _ in range(20):
        o, r, *_, info = env.step(env.trim_action)
        o_ref, r_ref, *_, info_ref = ref.step(ref.trim_action)
        assert r == r_ref and info["state"] == info_ref["state"]  # truth untouched
        if o[q] == 100.0:
            spiked.append(info["time_s"])
        else:
            np.testing.assert_array_equal(o, o_ref)
    assert len(spiked) == 2 and 0.05 - 1e-9 <= spiked[0] < 0.05 + DT


# ------------------------------------------------------------- gymnasium tooling (issue 15)
def test_spec_max_episode_steps_for_time_aware_observation():
    env = gymnasium.make(ENV_ID, scenario=_short(0.5), frame_skip=2)
    assert env.spec.max_episode_steps == env.unwrapped.max_episode_steps == 44
    wrapped = gymnasium.wrappers.TimeAwareObservation(env)
    w = wrapped
    while isinstance(w, gymnasium.Wrapper):  # no TimeLimit: the env truncates itself
        assert not isinstance(w, gymnasium.wrappers.TimeLimit)
        w = w.env
    obs, _ = wrapped.reset(seed=0)
    assert obs.shape == (len(OBS_FIELDS) + 1,)
    steps = 0
    while True:
        *_, term, trunc, info = wrapped.step(env.unwrapped.trim_action)
        steps += 1
        if term or trunc:
            break
    assert trunc and steps == 44 and info["end_reason"] == "time_limit"


def test_render_fps_is_the_step_rate_and_frames_follow_the_episode():
    env = F18Env(_short(1.0), frame_skip=2, render_mode="rgb_array")
    assert env.metadata["render_fps"] == pytest.approx(1.0 / (2 * DT))
    assert F18Env.metadata["render_fps"] == 30  # the class default is left alone
    env.reset(seed=0)
    first = env.render()
    frames = []
    for _ in range(30):
        env.step(env.unwrapped.surfaces_to_action([-5.0, -1.0, 3.0]))
        frames.append(env.render())
    assert all(f.shape == first.shape and f.dtype == np.uint8 for f in frames)
    assert not np.array_equal(frames[0], frames[-1])  # the curves move
    env.reset(seed=0)
    np.testing.assert_array_equal(env.render(), first)  # a new episode starts afresh


def test_acmi_track_starts_at_the_scenario_position(tmp_path):
    sc = _short(0.2, initial={"mach": 0.6, "altitude_ft": 10000.0, "latitude_deg": 36.2,
                              "longitude_deg": -115.0})  # fmt: skip
    env = F18Env(sc, acmi_path=tmp_path / "p.acmi", acmi_rate_hz=50.0)
    env.reset(seed=0)
    _run_to_end(env, env.trim_action)
    track = read_acmi(tmp_path / "p.acmi")
    assert track["lat_deg"][0] == pytest.approx(36.2, abs=1e-6)
    assert track["lon_deg"][0] == pytest.approx(-115.0, abs=1e-6)
    assert 10 <= track["t_s"].size <= 12  # 0.2 s at 50 Hz, and the last sample
    assert track["coalition"] and track["color"]


def test_record_video_of_an_episode(tmp_path):
    pytest.importorskip("moviepy")  # the `video` extra
    env = gymnasium.make(ENV_ID, scenario=_short(0.1), render_mode="rgb_array")
    env = gymnasium.wrappers.RecordVideo(env, str(tmp_path / "videos"), disable_logger=True)
    env.reset(seed=0)
    _run_to_end(env, env.unwrapped.trim_action)
    env.close()
    videos = list((tmp_path / "videos").glob("*.mp4"))
    assert len(videos) == 1 and videos[0].stat().st_size > 0
