"""The studies on Dask distributed (mrf-py's wheel, `python -m mrf_bearing_py`)
against the in-process `mrf-tools` commands: a LocalCluster of 2 worker
processes gives the same tables, and the same numbers to the bit, as
`mrf-tools tune-study`, `mrf-tools tune` and `mrf-tools sweep`."""

import json
import os
import subprocess
import sys

import pytest

from conftest import ROOT, TOOLS

# Small enough for seconds: 1 s loops at 1 ms, 6 agents x 4 iterations, 2 seeds.
LOOP = ["--stop-time", "1", "--step", "1e-3"]
STUDY = ["--seeds", "2", "--population", "6", "--iterations", "4", *LOOP]
SWEEP = ["--monte-carlo", "23", "--seed", "5", "--g2-gain", "0.8", "1.2", "--limit-current", "3", *LOOP]


@pytest.fixture(scope="module")
def client(binding):
    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as c:
        yield c


def tools(*args):
    return subprocess.run([str(TOOLS), *args], check=True, capture_output=True, text=True).stdout


def driver_cli(*args):
    return subprocess.run([sys.executable, "-m", "mrf_bearing_py", *args], cwd=ROOT,
                          capture_output=True, text=True)


def files(folder, *names):
    return {n: (folder / n).read_text() for n in names}


def test_tune_study_on_two_workers_prints_and_writes_the_in_process_study(binding, tmp_path):
    expected = tools("tune-study", *STUDY, "--out", str(tmp_path / "a"))
    run = driver_cli("tune-study", "--workers", "2", *STUDY, "--out", str(tmp_path / "b"),
                     "--throughput-json", str(tmp_path / "t.json"))
    assert run.returncode == 0, run.stderr
    assert run.stdout == expected.replace(str(tmp_path / "a"), str(tmp_path / "b"))
    names = ("tuning.md", "tuning_history.csv")
    # The history holds every run's best ITAE after each iteration in full
    # (shortest round-trip digits): equal text is equal bits.
    assert files(tmp_path / "b", *names) == files(tmp_path / "a", *names)
    throughput = json.loads((tmp_path / "t.json").read_text())
    assert (throughput["tasks"], throughput["workers"], throughput["worker_threads"]) == (4 * 2, 2, 2)


def test_each_tuning_task_gives_the_gains_of_mrf_tools_tune_to_the_bit(binding, client, tmp_path):
    spec = json.loads(binding._native.default_spec_json())
    spec.update(stop_time_s=1.0, step_s=1e-3, limit_current_a=4.0, robust_spread=0.2)
    name, md, _, _, runs = binding.tune_study(client, spec, 2, 6, 4)
    assert name == "tuning_limited_robust"
    assert "current limited to +/- 4 A, worst case over G1 and G2 gains +/- 20 %" in md
    assert len(runs) == 8
    for optimizer, seed, (gains, itae, history, _) in runs:
        if seed != 2:
            continue
        out = tmp_path / f"{optimizer}-{seed}"
        tools("tune", "--optimizer", optimizer.lower(), "--seed", str(seed), "--population", "6",
              "--iterations", "4", *LOOP, "--limit-current", "4", "--robust", "0.2", "--out", str(out))
        record = json.loads((out / "result.json").read_text())
        assert [record["kp_a_per_um"], record["ki_a_per_um_s"], record["kd_a_s_per_um"]] == gains
        assert record["itae_um_s2"] == itae == history[-1]


def test_a_sweep_on_two_workers_is_the_in_process_sweep_to_the_bit(binding, client, tmp_path):
    tools("sweep", *SWEEP, "--out", str(tmp_path / "a"))
    args = binding.parser().parse_args(["sweep", *SWEEP, "--points-per-task", "4"])
    md, csv, throughput = binding.sweep(client, binding.loop_spec(args),
                                        binding.sweep_spec(args, None), args.points_per_task)
    # Every number of the CSV in full: equal text is equal bits.
    assert csv == (tmp_path / "a" / "sweep.csv").read_text()
    assert md == (tmp_path / "a" / "sweep.md").read_text()
    assert throughput["tasks"] == 6, "23 points in batches of 4"
    rows = csv.splitlines()[1:]
    assert len(rows) == 23
    # The points vary G2's gain as asked, each its own draw, and every loop
    # (current limited to 3 A) has a finite, positive ITAE.
    g2 = [float(r.split(",")[4]) for r in rows]
    assert min(g2) >= 0.8 and max(g2) <= 1.2 and len(set(g2)) == 23
    assert all(float(r.split(",")[8]) > 0 for r in rows)


def test_mistakes_are_refused_with_the_option_before_a_cluster_starts(binding):
    run = driver_cli("tune-study", "--robust", "1.5", "--scheduler", "tcp://127.0.0.1:1")
    assert run.returncode == 2 and run.stderr.strip() == "error: --robust 1.5: the spread must be in [0, 1)"
    run = driver_cli("sweep", "--kd", "2", "1", "--scheduler", "tcp://127.0.0.1:1")
    assert run.returncode == 2 and "--kd 2 1" in run.stderr
    run = driver_cli("tune-study", "--seeds", "0")
    assert run.returncode == 2 and "--seeds 0: must be at least 1" in run.stderr
