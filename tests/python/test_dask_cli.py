"""The Dask driver's command line (`python -m mrf_bearing_py`) when something
is wrong: mistaken options and outputs refused before any work, schedulers
that do not answer, workers lost while the tasks run. Each mistake is one
line on stderr, exit status 2 for the command line and 1 for the cluster,
within a bound of time, and nothing written."""

import contextlib
import http.server
import json
import os
import pathlib
import socket
import subprocess
import sys
import threading
import time

import pytest

DASK = pathlib.Path(sys.executable).parent / "dask"
# 8 tasks of about 0.1 s of CPU each (5 s loops at 1e-4 s, 10 agents x 10
# iterations): long enough for a worker to be killed in the middle.
STUDY = ["tune-study", "--seeds", "2", "--population", "10", "--iterations", "10"]
# A study that runs for minutes if it is not refused first (the defaults:
# 40 runs of 30 x 100 evaluations).
WHOLE_STUDY = ["tune-study"]


def driver(*args, cwd, timeout=30):
    """The driver run in `cwd`: (completed process, its wall time s)."""
    start = time.monotonic()
    run = subprocess.run([sys.executable, "-m", "mrf_bearing_py", *args], cwd=cwd,
                         capture_output=True, text=True, timeout=timeout)
    return run, time.monotonic() - start


def one_line(stderr):
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr
    return lines[0]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("args, refusal", [
    ([*WHOLE_STUDY, "--out", "/proc/x"],
     "error: --out /proc/x: cannot write into this folder: No such file or directory"),
    (["sweep", "--monte-carlo", "100000", "--out", "/etc/passwd"],
     "error: --out /etc/passwd: cannot write into this folder: Not a directory"),
    ([*WHOLE_STUDY, "--throughput-json", "/proc/x/t.json"],
     "error: --throughput-json /proc/x: cannot write into this folder: No such file or directory"),
])
def test_an_output_that_cannot_be_written_is_refused_before_any_work(binding, tmp_path, args, refusal):
    run, seconds = driver(*args, cwd=tmp_path)
    assert (run.returncode, one_line(run.stderr)) == (2, refusal)
    assert run.stdout == "" and seconds < 10
    assert list(tmp_path.iterdir()) == [], "nothing written, not even out/"


@pytest.mark.parametrize("args, refusal", [
    (["sweep", "--grid", "0"], "--grid 0: must be at least 1"),
    (["sweep", "--monte-carlo", "0"], "--monte-carlo 0: must be at least 1"),
    ([*WHOLE_STUDY, "--seeds", "0"], "--seeds 0: must be at least 1"),
    ([*WHOLE_STUDY, "--population", "3"], "--population 3: must be at least 4"),
    (["sweep", "--kp", "nan"], "--kp nan: give finite numbers"),
    (["sweep", "--kd", "100", "inf"], "--kd 100 inf: give finite numbers"),
    ([*WHOLE_STUDY, "--kp-bounds", "1", "nan"], "--kp-bounds 1 nan: give finite numbers"),
    ([*WHOLE_STUDY, "--stop-time", "nan"], "--stop-time nan: must be a finite number"),
    (["sweep", "--step", "1"], "--step 1: longer than a tenth of --stop-time 5"),
    ([*WHOLE_STUDY, "--scheduler", "tcp://127.0.0.1:notaport"], "--scheduler tcp://127.0.0.1:notaport: not HOST:PORT"),
    ([*WHOLE_STUDY, "--connect-timeout", "0"], "--connect-timeout 0: must be more than 0 s"),
])
def test_a_mistaken_number_is_one_line_and_exit_2_before_any_work(binding, tmp_path, args, refusal):
    run, seconds = driver(*args, cwd=tmp_path)
    line = one_line(run.stderr)
    assert run.returncode == 2 and line.startswith(f"error: {refusal}"), line
    # The driver's own words: not mrf-tools' advice for `reproduce`.
    assert "reproduce" not in line and seconds < 10
    assert list(tmp_path.iterdir()) == []


@contextlib.contextmanager
def http_server(port):
    """An HTTP server on `port` (0: a free one), as the scheduler's dashboard:
    it accepts connections and never answers Dask's handshake. OSError if
    the port is taken."""
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), http.server.SimpleHTTPRequestHandler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield server.server_address[1]
    finally:
        server.shutdown()
        server.server_close()


def test_a_port_that_gives_no_dask_answer_is_named_after_the_connect_timeout(binding, tmp_path):
    with http_server(0) as port:
        run, seconds = driver(*WHOLE_STUDY, "--scheduler", f"tcp://127.0.0.1:{port}",
                              "--connect-timeout", "1", cwd=tmp_path)
    assert run.returncode == 1 and seconds < 10
    assert one_line(run.stderr) == (
        f"error: --scheduler tcp://127.0.0.1:{port}: accepts connections but gave no Dask answer "
        "within 1 s (--connect-timeout): is it the scheduler's port (`dask scheduler` prints it, "
        "8786 by default)?")
    assert list(tmp_path.iterdir()) == []


def test_the_dashboard_port_is_told_apart_from_the_scheduler_port(binding, tmp_path):
    with contextlib.ExitStack() as stack:
        try:
            stack.enter_context(http_server(8787))
        except OSError:
            pytest.skip("port 8787 is taken on this machine")
        run, seconds = driver(*WHOLE_STUDY, "--scheduler", "127.0.0.1:8787", "--connect-timeout", "1",
                              cwd=tmp_path)
    assert run.returncode == 1 and seconds < 10
    assert one_line(run.stderr) == (
        "error: --scheduler tcp://127.0.0.1:8787: accepts connections but gave no Dask answer within "
        "1 s (--connect-timeout): 8787 is the dashboard's port, the scheduler's is 8786")


def test_a_port_nothing_listens_on_is_said_after_the_connect_timeout(binding, tmp_path):
    port = free_port()
    run, seconds = driver(*WHOLE_STUDY, "--scheduler", f"tcp://127.0.0.1:{port}", "--connect-timeout", "1",
                          cwd=tmp_path)
    assert run.returncode == 1 and seconds < 10
    assert one_line(run.stderr) == (
        f"error: --scheduler tcp://127.0.0.1:{port}: cannot connect within 1 s (--connect-timeout): "
        f"Connection refused; is `dask scheduler` running on 127.0.0.1, listening on port {port}?")


def test_an_unknown_host_is_said_at_once(binding, tmp_path):
    # .invalid never resolves (RFC 2606); the default --connect-timeout of 10 s
    # is not waited for.
    run, seconds = driver(*WHOLE_STUDY, "--scheduler", "tcp://no-such-host.invalid:8786", cwd=tmp_path)
    assert run.returncode == 1 and seconds < 8
    assert one_line(run.stderr).startswith(
        "error: --scheduler tcp://no-such-host.invalid:8786: unknown host 'no-such-host.invalid'")


@contextlib.contextmanager
def dask_scheduler(folder):
    """A `dask scheduler` process on a free port: (address, a client of it, the process)."""
    from distributed import Client

    file = folder / "scheduler.json"
    process = subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                "--scheduler-file", str(file)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_until(lambda: file.exists() and file.stat().st_size > 0, "the scheduler's file")
        address = json.loads(file.read_text())["address"]
        with Client(address, timeout=30) as client:
            yield address, client, process
    finally:
        process.kill()
        process.wait()


@pytest.fixture(scope="module")
def scheduler(binding, tmp_path_factory):
    """A scheduler the tests share, each with its own workers: (address, a client of it)."""
    with dask_scheduler(tmp_path_factory.mktemp("dask")) as (address, client, _):
        yield address, client


def wait_until(condition, what, timeout=60):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"no {what} after {timeout} s")
        time.sleep(0.05)


def worker_addresses(client):
    return {w["name"]: address for address, w in client.scheduler_info()["workers"].items()}


@contextlib.contextmanager
def dask_workers(scheduler, *names):
    """`dask worker` processes named `names`, without a nanny (so that a
    killed one stays dead): {name: (address, process)}."""
    address, client = scheduler
    processes = {name: subprocess.Popen(
        [DASK, "worker", address, "--nthreads", "1", "--no-nanny", "--name", name],
        env={**os.environ, "RAYON_NUM_THREADS": "1"},
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for name in names}
    try:
        wait_until(lambda: set(worker_addresses(client)) == set(names), "workers " + " ".join(names))
        addresses = worker_addresses(client)
        yield {name: (addresses[name], process) for name, process in processes.items()}
    finally:
        for process in processes.values():
            process.kill()
            process.wait()
        if client.status == "running":  # the next test starts on a scheduler without workers
            wait_until(lambda: not worker_addresses(client), "worker's leaving")


def kill_once_busy(client, worker, process, study):
    """Kills `worker` once it runs a task of the `study` (a process)."""
    wait_until(lambda: study.poll() is not None or client.processing(workers=[worker]).get(worker),
               f"task on {worker}")
    assert study.poll() is None, study.communicate()
    process.kill()


@contextlib.contextmanager
def started_driver(*args, cwd):
    """The driver as a process, killed at the end if it still runs (a hang)."""
    process = subprocess.Popen([sys.executable, "-m", "mrf_bearing_py", *args], cwd=cwd,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        yield process
    finally:
        process.kill()
        process.wait()


def test_a_lost_worker_is_said_and_the_worker_left_finishes_the_study(binding, scheduler, tmp_path):
    address, client = scheduler
    args = [*STUDY, "--scheduler", address, "--out", "out", "--throughput-json", "t.json"]
    with dask_workers(scheduler, "survivor", "victim") as workers, \
            started_driver(*args, cwd=tmp_path) as study:
        victim, victim_process = workers["victim"]
        kill_once_busy(client, victim, victim_process, study)
        stdout, stderr = study.communicate(timeout=60)
    assert study.returncode == 0, stderr
    lost, throughput_line = stderr.splitlines()
    assert lost == f"worker {victim} lost: its tasks go to the 1 worker left"
    # The victim's results died with it and were computed again: one worker did the work.
    assert throughput_line.startswith("8 tuning tasks on 1 worker (1 thread) in ")
    throughput = json.loads((tmp_path / "t.json").read_text())
    assert (throughput["tasks"], throughput["workers"], throughput["worker_threads"]) == (8, 1, 1)
    # The study is the one run in this process, to the bit.
    spec = json.dumps(binding.study_spec(binding.parser().parse_args(STUDY)))
    runs = [(o, s, binding._native.tune_run(spec, o, s, 10, 10)) for o, s in binding._native.study_tasks(2)]
    _, md, csv = binding._native.study_report(spec, 10, 10, 2, runs)
    assert (tmp_path / "out" / "tuning.md").read_text() == md
    assert (tmp_path / "out" / "tuning_history.csv").read_text() == csv


def test_with_every_worker_lost_the_driver_says_so_and_stops(binding, scheduler, tmp_path):
    address, client = scheduler
    with dask_workers(scheduler, "only") as workers, \
            started_driver(*STUDY, "--scheduler", address, "--no-worker-timeout", "1", cwd=tmp_path) as study:
        only, process = workers["only"]
        kill_once_busy(client, only, process, study)
        killed = time.monotonic()
        stdout, stderr = study.communicate(timeout=30)
    assert study.returncode == 1 and time.monotonic() - killed < 10
    lost, stopped = stderr.splitlines()
    assert lost == (f"worker {only} lost, no worker left: waiting up to 1 s for one to join "
                    "(--no-worker-timeout)")
    assert stopped.startswith("error: no Dask worker for 1 s (--no-worker-timeout), ")
    assert stopped.endswith(f"tasks not done: nothing written; start workers (`dask worker {address}`) "
                            "and run the study again")
    assert stdout == "" and list(tmp_path.iterdir()) == []


def test_a_scheduler_without_workers_is_said_and_the_driver_stops(binding, scheduler, tmp_path):
    address, client = scheduler
    assert not worker_addresses(client)
    run, seconds = driver(*STUDY, "--scheduler", address, "--no-worker-timeout", "0", cwd=tmp_path)
    assert run.returncode == 1 and seconds < 10
    assert run.stderr.splitlines() == [
        "the scheduler has no worker",
        "error: no Dask worker (--no-worker-timeout), 8 of 8 tasks not done: nothing written; start "
        f"workers (`dask worker {address}`) and run the study again"]
    assert list(tmp_path.iterdir()) == []


def test_a_lost_scheduler_is_said_and_the_driver_stops(binding, tmp_path_factory, tmp_path):
    with dask_scheduler(tmp_path_factory.mktemp("lost")) as (address, client, process):
        with dask_workers((address, client), "only") as workers, \
                started_driver(*STUDY, "--scheduler", address, cwd=tmp_path) as study:
            kill_once_busy(client, workers["only"][0], process, study)
            stdout, stderr = study.communicate(timeout=30)
            client.close()
    assert study.returncode == 1, stderr
    assert one_line(stderr).startswith(f"error: lost the scheduler at {address} (")
    assert stdout == "" and list(tmp_path.iterdir()) == []
