"""The baselines table from ONE ``nnfc-bench run`` over deterministic and stochastic scenarios
(``--seeds N --deterministic-once``), on a tiny subset: 2 agents x 2 short scenarios."""

from __future__ import annotations

import contextlib
import importlib.util
import io
import json
from pathlib import Path

import scenarios
from nnfc_gym.bench import cli

REPO = Path(__file__).resolve().parent.parent

TURN = """\
description = "the high-g turn's start, cut to 0.3 s"
duration_s = 0.3
dt_s = 0.0058
throttle = 1.0

[initial]
mach = 0.6
altitude_ft = 10000.0

[[commands]]
p_deg_s = 10.0
nz_g = 1.0
end_when = "phi_deg >= 20"

[[commands]]
p_deg_s = 0.0
nz_g = 5.0
"""
NOISE = (
    TURN
    + """
[sensor_noise]
p_deg_s = 0.2
nz_g = 0.02
"""
)


def _table_module():
    spec = importlib.util.spec_from_file_location(
        "baselines_table", REPO / "tools/baselines_table.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_one_run_gives_every_column_deterministic_once_and_seeded_means(tmp_path):
    det, noisy = tmp_path / "high-g-turn.toml", tmp_path / "sensor-noise.toml"
    det.write_text(TURN)
    noisy.write_text(NOISE)
    assert not scenarios.load(det).depends_on_seed and scenarios.load(noisy).depends_on_seed
    out = tmp_path / "o"
    argv = ["run", "--agents", "ndi,gain-scheduled", "--scenario-file", str(det),
            "--scenario-file", str(noisy), "--seeds", "2", "--deterministic-once",
            "--out", str(out), "--workers", "1", "--quiet"]  # fmt: skip
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        assert cli.main(argv) == 0
    doc = json.loads((out / "results.json").read_text())
    flown = sorted((r["agent"], r["scenario"], r["seed"]) for r in doc["runs"])
    assert flown == sorted(
        [(a, "high-g-turn", 0) for a in ("ndi", "gain-scheduled")]
        + [(a, "sensor-noise", s) for a in ("ndi", "gain-scheduled") for s in range(2)]
    )
    agg = {(a["agent"], a["scenario"]): a for a in doc["aggregates"]}
    assert agg[("ndi", "sensor-noise")]["runs"] == 2 and agg[("ndi", "high-g-turn")]["runs"] == 1
    mod = _table_module()
    rows = [[c.strip() for c in line.split("|")[1:-1]] for line in
            mod.table(doc).splitlines()[2:]]  # fmt: skip
    assert [r[0] for r in rows] == ["ndi", "gain-scheduled"]
    head = [c.strip() for c in mod.table(doc).splitlines()[0].split("|")[1:-1]]
    col = head.index
    for r in rows:
        assert r[col("stable runs")] == "3/3"
        hg = next(x for x in doc["runs"] if x["agent"] == r[0] and x["scenario"] == "high-g-turn")
        # the deterministic scenario's cell is its one run's value, with no interval
        assert r[col("RMS nz err (g)")] == f"{hg['metrics']['rms_nz_error_g']:.3g}"
        assert r[col("nMAE, stable runs (%)")] != "-"
    # the seeded runs differ (the noise), so the mean nMAE averages three distinct values
    nm = [x["metrics"]["nmae_pct"] for x in doc["runs"] if x["agent"] == "ndi"]
    assert len(set(nm)) == 3
