"""RL at scale: the task builder, training on the twin, the Ray Tune sweep, worker lifetime."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from agents.rl.train import resolve_config, task_from_args, train
from agents.rl.wrappers import TASK_PRESETS, TaskObserver, TaskSpec, TaskState, make_env
from nnfc_gym.env import OBS_FIELDS

POSED = TASK_PRESETS["posed"]


def _obs(p_cmd, p, nz_cmd, nz, beta=0.0):
    o = np.zeros(len(OBS_FIELDS), dtype=np.float32)
    f = OBS_FIELDS.index
    o[f("p_cmd_deg_s")], o[f("nz_cmd_g")] = p_cmd, nz_cmd
    o[f("p_err_deg_s")], o[f("nz_err_g")], o[f("beta_err_deg")] = p_cmd - p, nz_cmd - nz, -beta
    o[f("p_deg_s")], o[f("nz_g")], o[f("beta_deg")] = p, nz, beta
    return o


def test_task_state_integrals_filters_previous_action_and_costs_by_hand():
    spec = TaskSpec(
        integrals=True,
        prev_action=True,
        filtered_commands=True,
        reward="nmae",
        w_smooth=2.0,
        integral_tau_s=1.0,
        filter_tau_s=(0.5, 0.5, 0.5),
    )
    dt = 0.1
    st = TaskState(spec, 2, dt)
    first = np.stack([_obs(0, 0, 1, 1), _obs(0, 0, 1, 1)])
    st.reset_rows([0, 1], first)
    nxt = np.stack([_obs(60, 50, 3, 2, 1.0), _obs(0, 0, 1, 1)])
    a = np.array([[0.5, 0.0, 0.0], [0.0, 0.0, 0.0]])
    cost = st.advance_rows([0, 1], nxt, a)
    # nMAE per decision: 100 * mean(10/120, 1/7, 1/2); smoothness 2 * 0.25
    assert cost[0] == pytest.approx(100 * (10 / 120 + 1 / 7 + 1 / 2) / 3 + 0.5)
    assert cost[1] == 0.0
    feats = st.features_rows([0, 1], nxt)
    assert feats.shape == (2, len(OBS_FIELDS) + len(spec.extra_fields)) == (2, 34)
    k = len(OBS_FIELDS)
    np.testing.assert_allclose(feats[0, k : k + 3], [1.0, 0.1, -0.1], rtol=1e-6)  # dt * error
    np.testing.assert_allclose(feats[0, k + 3 : k + 6], [0.5, 0, 0])  # previous action
    g = 1 - math.exp(-dt / 0.5)
    np.testing.assert_allclose(feats[0, k + 6 : k + 9], [60 * g, 1 + 2 * g, 0], rtol=1e-6)
    np.testing.assert_allclose(
        feats[0, k + 9 : k + 12], [60 * g - 50, 1 + 2 * g - 2, -1], rtol=1e-5
    )
    st.advance_rows([0], nxt[:1], a[:1])  # a leaky integral: I <- exp(-dt/tau) I + dt e
    assert st.integral[0, 0] == pytest.approx(math.exp(-0.1) * 1.0 + 1.0)


def test_policy_side_observer_matches_the_training_env_features():
    """TaskObserver (RLPolicy's side) computes, decision by decision, what TaskFeatures gave
    the agent in training on the JSBSim env (the same TaskState underneath)."""
    featured = make_env("high-g-turn", task=POSED, monitor=False)
    plain = make_env("high-g-turn", monitor=False)
    obs, _ = featured.reset(seed=0)
    raw, _ = plain.reset(seed=0)
    observer = TaskObserver(POSED, featured.unwrapped.dt)
    rng = np.random.default_rng(0)
    for _ in range(5):
        seen = observer.observe(raw[None], np.array([True]))
        np.testing.assert_allclose(seen[0], obs, rtol=1e-6, atol=1e-6)
        a = rng.uniform(-0.2, 0.2, 3).astype(np.float32)
        observer.acted(np.array([True]), a[None])
        obs, *_ = featured.step(a)
        raw, *_ = plain.step(a)
    featured.close()
    plain.close()


def test_task_presets_and_cli_overrides():
    spec = task_from_args("posed", ["integrals=false", "effectiveness_range=[0.9, 1.1]"])
    assert not spec.integrals and spec.prev_action and spec.effectiveness_range == (0.9, 1.1)
    assert task_from_args("default") == TaskSpec()
    dr = task_from_args("randomized", ["aero_scale_range=[0.9, 1.1]"])
    assert dr.randomizes_model and dr.aero_scale_range == (0.9, 1.1) and dr.integrals
    assert POSED.randomizes_model and POSED.aero_scale_range == (1.0, 1.0)  # control power only
    with pytest.raises(ValueError, match="cg_shift_in_range"):
        TaskSpec(cg_shift_in_range=(3.0, -3.0))
    with pytest.raises(SystemExit, match="task-set"):
        task_from_args("default", ["no_such_field=1"])
    with pytest.raises(ValueError, match="reward"):
        TaskSpec(reward="huber")


def test_twin_config_defaults_and_replay_ratio():
    ppo = resolve_config("ppo", 1, plant="twin")
    assert (ppo.n_envs, ppo.vec_env, ppo.hp["n_steps"]) == (256, "twin", 64)
    sac = resolve_config("sac", 1, plant="twin", n_envs=32, replay_ratio=0.5)
    assert (sac.hp["train_freq"], sac.hp["gradient_steps"]) == (1, 16)
    assert resolve_config("ppo", 1).plant == "jsbsim"  # the default is unchanged
    with pytest.raises(ValueError, match="SAC"):
        resolve_config("ppo", 1, replay_ratio=1.0)
    with pytest.raises(ValueError, match="plant"):
        resolve_config("ppo", 1, plant="xplane")


def test_nnfc_train_and_sweep_options_come_from_one_mapping():
    from agents.rl.sweep import build_parser as sweep_parser
    from agents.rl.train import build_parser, train_options

    argv = ["--algo", "ppo", "--timesteps", "10", "--out", "x", "--plant", "twin",
            "--scenario", "rl-train", "--task", "posed", "--task-set", "w_smooth=0",
            "--set", "n_epochs=5", "--n-envs", "32", "--quiet"]  # fmt: skip
    opts = train_options(build_parser().parse_args(argv))
    assert opts["plant"] == "twin" and opts["scenario"] == "rl-train"
    assert opts["n_envs"] == 32 and opts["verbose"] == 0 and opts["seed"] == 0
    assert opts["task"] == TaskSpec(**{**vars(POSED), "w_smooth": 0.0})
    assert opts["overrides"] == {"n_epochs": 5}
    assert not {"algo", "timesteps", "out", "quiet", "set", "task_set"} & set(opts)
    cfg = resolve_config("ppo", 10, **opts)  # every key is one train() takes
    assert (cfg.scenario, cfg.hp["n_epochs"], cfg.n_envs) == ("rl-train", 5, 32)
    sweep_argv = ["--algo", "sac", "--trials", "2", "--out", "y", "--n-envs", "4"]
    opts = train_options(sweep_parser().parse_args(sweep_argv))
    assert opts["plant"] == "twin" and opts["n_envs"] == 4 and "verbose" not in opts
    assert "trials" not in opts and "address" not in opts


def test_ppo_on_the_twin_records_and_flies_on_jsbsim(tmp_path):
    """Trains on the twin, records, and evaluates on JSBSim."""
    from agents.rl.policies import make_ppo

    out = tmp_path / "ppo"
    rec = train(
        "ppo",
        64,
        out,
        plant="twin",
        scenario="rl-train",
        n_envs=4,
        task=TASK_PRESETS["randomized"],  # posed, with the model drawn per aircraft
        eval_freq=32,
        eval_episodes=1,
        eval_scenario="",
        checkpoint_freq=64,
        final_eval_episodes=0,
        overrides={"n_steps": 16, "batch_size": 32, "n_epochs": 1},
        progress_bar=False,
        verbose=0,
    )
    on_disk = json.loads((out / "training.json").read_text())
    assert on_disk["plant"] == "twin" and on_disk["vec_env"] == "TwinTask"
    assert on_disk["scenario"] == "rl-train" and on_disk["twin_gap"] is None  # no eval
    assert on_disk["task"]["integrals"] and rec["timesteps"] == 64
    assert on_disk["task"]["cg_shift_in_range"] == [-6.0, 6.0]  # the draws' ranges, recorded
    assert on_disk["normalization"]["fields"][-12:] == list(POSED.extra_fields)
    held = on_disk["evaluations"]["eval_heldout"]
    assert held and held[0]["episodes"] == 1  # evaluated on JSBSim during training
    assert (out / "checkpoints" / "ppo_64_steps.safetensors").is_file()
    assert (out / "best" / "best_model.safetensors").is_file()
    policy = make_ppo(out / "model.safetensors")
    env = make_env("high-g-turn", incremental=False, monitor=False, slim_info=False)
    obs, _ = env.reset(seed=0)
    for _ in range(8):
        action, _ = policy.predict(obs)
        assert action.shape == (3,) and np.all(np.abs(action) <= 1)
        obs, *_ = env.step(action)
    env.close()


def test_subproc_workers_end_with_a_killed_parent():
    """An env factory from watched_factories (what nnfc-train gives SubprocVecEnv) makes the
    worker that runs it end when the parent is SIGKILLed (plain processes here: the same
    factory, without SB3's import cost)."""
    script = textwrap.dedent("""
        import functools, multiprocessing, time
        from agents.rl.cpus import watched_factories

        def serve(make):
            make()
            time.sleep(600)

        fns = watched_factories([functools.partial(int, 0)] * 2)
        ctx = multiprocessing.get_context("fork")
        procs = [ctx.Process(target=serve, args=(fn,)) for fn in fns]
        for p in procs:
            p.start()
        print(" ".join(str(p.pid) for p in procs), flush=True)
        time.sleep(600)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    try:
        pids = [int(p) for p in proc.stdout.readline().split()]
        assert len(pids) == 2 and all(_alive(p) for p in pids)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    deadline = time.monotonic() + 30
    while any(_alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(_alive(p) for p in pids)


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/status") as fh:
            return "\nState:\tZ" not in fh.read()
    except FileNotFoundError:
        return False


def test_two_trial_sweep_on_local_ray(tmp_path):
    ray = pytest.importorskip("ray")
    pytest.importorskip("ray.tune")
    from agents.rl.sweep import SEARCH_SPACES, sweep

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        best = sweep(
            "ppo",
            2,
            32,
            tmp_path,
            plant="twin",
            n_envs=2,
            eval_freq=0,
            eval_scenario="",
            checkpoint_freq=0,
            final_eval_episodes=1,
            overrides={"n_steps": 16, "batch_size": 32, "n_epochs": 1},
        )
    finally:
        ray.shutdown()
    space = json.loads((tmp_path / "search_space.json").read_text())
    assert space["space"] == SEARCH_SPACES["ppo"]
    trials = json.loads((tmp_path / "trials.json").read_text())["trials"]
    assert len(trials) == 2 and all(t["error"] is None for t in trials)
    on_disk = json.loads((tmp_path / "best_config.json").read_text())
    assert on_disk["score"] == max(t["score"] for t in trials) == best["score"]
    assert set(on_disk["config"]) == set(SEARCH_SPACES["ppo"])
    assert on_disk["hyperparameters"]["n_steps"] == 16  # the trial's own, as run
    assert os.path.isfile(os.path.join(on_disk["out"], "training.json"))


def test_twin_domain_randomization_uses_the_twins_failure_api():
    from agents.rl.twin_env import make_twin_venv

    spec = TaskSpec(effectiveness_range=(0.5, 0.5), stuck_probability=1.0, noise_scale=1.0,
                    loss_probability=1.0, loss_effectiveness_range=(0.4, 0.4))  # fmt: skip
    venv = make_twin_venv(3, "high-g-turn", task=spec, seed=0)
    obs = venv.reset()
    np.testing.assert_allclose(venv.twin.control_power[:3], 0.5)  # stabilators and rudder
    np.testing.assert_allclose(venv.twin.effectiveness, 1.0)  # no failure before its onset
    assert np.all(np.isfinite(venv.stuck_onset_s))  # every aircraft has a stuck onset drawn
    assert np.all(np.isfinite(venv.loss_onset_s))
    f = OBS_FIELDS.index
    # noise on the measured p; the error field sees it negated, commands untouched
    assert np.all(obs[:, f("p_deg_s")] != 0.0)
    err = obs[:, f("p_cmd_deg_s")] - obs[:, f("p_deg_s")]
    np.testing.assert_allclose(obs[:, f("p_err_deg_s")], err, atol=1e-5)
    venv.stuck_onset_s[:] = 0.0  # onset now: the next step sticks one surface per aircraft
    venv.loss_onset_s[:] = 0.0  # and one surface per aircraft keeps 40 % of its effect
    venv.step(np.zeros((3, 3), dtype=np.float32))
    assert venv.twin.stuck[:3].sum(axis=0).tolist() == [1, 1, 1]
    assert (venv.twin.effectiveness[:3] == 0.4).sum(axis=0).tolist() == [1, 1, 1]
    venv.close()


MODEL_DR = TaskSpec(aero_scale_range=(0.85, 1.15), effectiveness_range=(0.7, 1.3),
                    inertia_scale_range=(0.9, 1.1), cg_shift_in_range=(-6.0, 6.0),
                    actuator_bandwidth_range=(0.5, 1.0))  # fmt: skip


def _flown(spec, seed, n=3, steps=25):
    """Model draws and alpha (deg) of ``n`` aircraft flying high-g-turn's same episode with
    one constant action (a pull and a roll) on the twin."""
    from agents.rl.twin_env import make_twin_venv

    venv = make_twin_venv(n, "high-g-turn", task=spec, seed=seed)
    venv.reset()
    draws = venv.model_draws()
    alpha = []
    for _ in range(steps):
        venv.step(np.tile(np.float32([-0.3, 0.2, 0.0]), (n, 1)))
        alpha.append(venv.twin.report["alpha_deg"].copy())
    venv.close()
    return draws, np.array(alpha)


def test_twin_model_draws_reach_the_aircraft_and_repeat_with_the_seed():
    draws, alpha = _flown(MODEL_DR, seed=1)
    again, alpha_again = _flown(MODEL_DR, seed=1)
    other, _ = _flown(MODEL_DR, seed=2)
    for k, v in draws.items():
        np.testing.assert_array_equal(v, again[k])
        assert not np.array_equal(v, other[k]), k
    np.testing.assert_array_equal(alpha, alpha_again)
    lo, hi = MODEL_DR.cg_shift_in_range
    assert np.all((lo <= draws["cg_shift_in"]) & (draws["cg_shift_in"] <= hi))
    assert np.all(draws["control_power"][3] == 1.0)  # the aileron, not an action surface
    # the same episode on every aircraft: the drawn models fly apart, the nominal ones not
    assert np.ptp(alpha[-1]) > 0.05
    _, nominal = _flown(TaskSpec(), seed=1)
    assert np.ptp(nominal, axis=1).max() == 0.0


def test_twin_autoreset_draws_a_new_model_and_trims_it(tmp_path):
    from agents.rl.twin_env import make_twin_venv

    short = tmp_path / "short.toml"
    short.write_text('description = "four decisions"\nduration_s = 0.09\ndt_s = 0.0058\n'
                     'throttle = 1.0\n[initial]\nmach = 0.7\naltitude_ft = 10000.0\n'
                     '[[commands]]\np_deg_s = 0.0\nnz_g = 1.0\n')  # fmt: skip
    venv = make_twin_venv(4, str(short), task=MODEL_DR, seed=0)
    venv.reset()
    first = venv.model_draws()
    for _ in range(10):
        obs, _, dones, _ = venv.step(np.zeros((4, 3), dtype=np.float32))
        if dones.any():
            break
    assert dones.all()
    x = venv.twin.report
    assert np.all(x["time_s"] == 0.0)
    assert not np.array_equal(venv.model_draws()["cg_shift_in"], first["cg_shift_in"])
    # trimmed as drawn: the trim of a fresh twin given the new models
    from nnfc_gym.twin import F18Twin

    ref = F18Twin(4)
    ref.set_uncertainty(slice(None), **venv.model_draws())
    t = ref.trim(slice(None), mach=0.7, altitude_ft=10_000.0, throttle=1.0)
    assert t["ok"].all()
    np.testing.assert_allclose(x["alpha_deg"], t["alpha_deg"], atol=1e-6)
    np.testing.assert_allclose(x["left_stab_deg"], t["stabilator_deg"], atol=1e-6)
    # and the new episode's first observation shows that trim (not the old model's)
    f = OBS_FIELDS.index
    np.testing.assert_allclose(obs[:, f("alpha_deg")], t["alpha_deg"], atol=1e-4)
    for stab in ("left_stab_deg", "right_stab_deg"):
        np.testing.assert_allclose(obs[:, f(stab)], t["stabilator_deg"], atol=1e-4)
    venv.close()
