"""`mrf-tools tune-study` and `mrf-tools sweep` as tasks on Dask distributed.

    python -m mrf_bearing_py tune-study --scheduler tcp://HOST:8786 --seeds 10
    python -m mrf_bearing_py sweep --workers 2 --monte-carlo 1000

A study is one task per (optimizer, seed), a sweep one task per batch of
points; every task calls the Rust evaluator (`mrf_bearing_py._native`), so
the tables printed and written are those of the in-process `mrf-tools`
commands to the bit. Without --scheduler a LocalCluster of --workers
processes (one thread each) runs the tasks. The throughput (tasks, the
workers that ran them, wall time, time inside the evaluator per task, the
engine's overhead) goes to stderr; stdout is what `mrf-tools` prints.

As `mrf-tools`, the driver checks its options and --out before any work: a
mistake is one line on stderr and exit status 2, with nothing written. A
scheduler that cannot be reached within --connect-timeout, or a study left
without any worker for --no-worker-timeout, is one line and exit status 1.
"""

import argparse
import asyncio
import contextlib
import json
import logging
import math
import os
import pathlib
import socket
import sys
import tempfile
import threading
import time

from . import _native

OPTIMIZERS = ("GA", "PSO", "GWO", "IGWO")
# What `dask scheduler` listens on, and the dashboard beside it (HTTP), the
# port most often given by mistake.
SCHEDULER_PORT = 8786
DASHBOARD_PORT = 8787
# How often the driver looks at the workers while the tasks run.
POLL_S = 0.25
# tr, Mp and ts need at least this many communication steps after the
# setpoint step (mrf-tools' MIN_STEPS_AFTER_SETPOINT, tools/src/cli/validate.rs).
MIN_STEPS_AFTER_SETPOINT = 10


class UsageError(Exception):
    """A mistake of the command line: one line on stderr, exit status 2."""


class StudyFailed(Exception):
    """The study cannot run or finish (no scheduler, no worker): one line, exit status 1."""


def timed(f, *args):
    """f(*args) and its (wall s, CPU s, worker, worker threads); the CPU time
    is the worker process's, which runs one task at a time (one thread per
    worker)."""
    from distributed import get_worker

    wall, cpu = time.perf_counter(), time.process_time()
    value = f(*args)
    worker = get_worker()
    return value, (time.perf_counter() - wall, time.process_time() - cpu,
                   worker.address, worker.state.nthreads)


def tune_task(spec_json, optimizer, seed, population, iterations):
    """One tuning run on a worker: (optimizer, seed, run, timing)."""
    run, timing = timed(_native.tune_run, spec_json, optimizer, seed, population, iterations)
    return optimizer, seed, run, timing


def sweep_task(spec_json, points):
    """A batch of sweep points on a worker: (metrics per point, timing)."""
    return timed(_native.sweep_run, spec_json, points)


def plural(n, word):
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


class Throughput:
    """Wall time of a batch of tasks against the time they spent computing."""

    def __init__(self):
        self.start = time.perf_counter()

    def report(self, what, timings):
        """The figures of tasks with `timings` [(wall, CPU, worker, threads)]:
        the workers counted are those whose results were gathered (a lost
        worker's results are computed again on another)."""
        wall_s = time.perf_counter() - self.start
        n = len(timings)
        threads_of = {worker: threads for _, _, worker, threads in timings}
        workers, threads = len(threads_of), sum(threads_of.values())
        task_wall = sum(t[0] for t in timings)
        figures = {
            "tasks": n, "workers": workers, "worker_threads": threads, "wall_s": wall_s,
            "tasks_per_s": n / wall_s, "task_wall_s": task_wall / n,
            "task_cpu_s": sum(t[1] for t in timings) / n,
            # What the engine adds per task: the wall time beyond the tasks' own,
            # spread over the worker threads (serialising, scheduling, gathering).
            "overhead_per_task_s": max(0.0, wall_s * threads - task_wall) / n,
        }
        print(f"{n} {what} tasks on {plural(workers, 'worker')} ({plural(threads, 'thread')}) "
              f"in {wall_s:.3f} s: {figures['tasks_per_s']:.3f} tasks/s; per task "
              f"{figures['task_wall_s'] * 1e3:.1f} ms in the evaluator "
              f"({figures['task_cpu_s'] * 1e3:.1f} ms CPU), "
              f"{figures['overhead_per_task_s'] * 1e3:.1f} ms in the engine", file=sys.stderr)
        return figures


def live_workers(client):
    return set(client.scheduler_info(n_workers=-1)["workers"])


def gather(client, futures, no_worker_timeout):
    """The results of `futures` once all are done. A worker that leaves is
    said on stderr when it is noticed (Dask gives its tasks to the others);
    with no worker at all for `no_worker_timeout` s, or without the
    scheduler, the study stops (StudyFailed) rather than wait for ever."""
    from distributed.client import FutureCancelledError, FuturesCancelledError

    address = client.scheduler.address
    try:
        return wait_and_gather(client, futures, no_worker_timeout)
    except (FutureCancelledError, FuturesCancelledError, OSError) as e:
        # Dask cancels every future when it loses the scheduler (OSError:
        # when the driver asked it something just then).
        raise StudyFailed(f"lost the scheduler at {address} ({type(e).__name__}): nothing written; "
                          "is `dask scheduler` still running?") from None


class WorkerWatch:
    """The scheduler's workers, each change said on stderr: a worker lost,
    and those that join once one was lost or none was there."""

    def __init__(self, client, waiting):
        self.client, self.waiting = client, waiting
        self.workers = live_workers(client)
        self.lost_any = False
        if not self.workers:
            say("the scheduler has no worker" + waiting)

    def look(self):
        """The workers now."""
        now = live_workers(self.client)
        for worker in sorted(self.workers - now):
            self.lost_any = True
            if now:
                say(f"worker {worker} lost: its tasks go to the {plural(len(now), 'worker')} left")
            else:
                say(f"worker {worker} lost, no worker left" + self.waiting)
        if self.lost_any or not self.workers:
            for worker in sorted(now - self.workers):
                say(f"worker {worker} joined")
        self.workers = now
        return now


def wait_and_gather(client, futures, no_worker_timeout):
    from distributed import KilledWorker, wait

    watch = WorkerWatch(client, f": waiting up to {no_worker_timeout:g} s for one to join "
                        "(--no-worker-timeout)" if no_worker_timeout > 0 else "")
    alone_since = None
    while True:
        try:
            wait(futures, timeout=POLL_S)
            break
        except (TimeoutError, asyncio.TimeoutError):
            pass
        if watch.look():
            alone_since = None
            continue
        alone_since = alone_since or time.monotonic()
        if time.monotonic() - alone_since >= no_worker_timeout:
            done = sum(f.done() for f in futures)
            waited = f" for {no_worker_timeout:g} s" if no_worker_timeout > 0 else ""
            raise StudyFailed(
                f"no Dask worker{waited} (--no-worker-timeout), {len(futures) - done} of "
                f"{len(futures)} tasks not done: nothing written; start workers "
                f"(`dask worker {client.scheduler.address}`) and run the study again")
    watch.look()  # a worker lost in the last interval is said too
    try:
        return client.gather(futures)
    except KilledWorker as e:
        raise StudyFailed(f"a task was running on every worker that died under it, "
                          f"so Dask gave it up: {e}") from None


def say(line):
    print(line, file=sys.stderr, flush=True)


def tune_study(client, spec, seeds, population, iterations, no_worker_timeout=30.0):
    """The study on `client`'s workers: (file stem, Markdown, history CSV,
    throughput, the runs [(optimizer, seed, (gains, ITAE, history, evaluations))])."""
    spec_json = json.dumps(spec)
    clock = Throughput()
    futures = [client.submit(tune_task, spec_json, optimizer, seed, population, iterations,
                             key=f"tune-{optimizer}-{seed}-{population}x{iterations}-{hash(spec_json)}",
                             pure=False)
               for optimizer, seed in _native.study_tasks(seeds)]
    results = gather(client, futures, no_worker_timeout)
    throughput = clock.report("tuning", [r[3] for r in results])
    runs = [(optimizer, seed, run) for optimizer, seed, run, _ in results]
    name, md, csv = _native.study_report(spec_json, population, iterations, seeds, runs)
    return name, md, csv, throughput, runs


def sweep(client, spec, sweep_spec, points_per_task, no_worker_timeout=30.0):
    """The sweep on `client`'s workers: (Markdown, CSV, throughput)."""
    spec_json = json.dumps(spec)
    points = _native.sweep_points(json.dumps(sweep_spec))
    batches = [points[i:i + points_per_task] for i in range(0, len(points), points_per_task)]
    clock = Throughput()
    futures = client.map(sweep_task, [spec_json] * len(batches), batches, pure=False,
                         key=[f"sweep-{i}-{hash(spec_json)}" for i in range(len(batches))])
    results = gather(client, futures, no_worker_timeout)
    throughput = clock.report("sweep", [r[1] for r in results])
    metrics = [m for batch, _ in results for m in batch]
    md, csv = _native.sweep_report(spec_json, list(zip(points, metrics)))
    return md, csv, throughput


def scheduler_address(text):
    """`text` as (address, scheme, host, port), the port 8786 if not given;
    UsageError if it is no Dask address."""
    from distributed.comm.addressing import parse_address, parse_host_port
    from distributed.comm.registry import get_backend

    def refuse(why):
        return UsageError(f"--scheduler {text}: {why}; give the address `dask scheduler` prints, "
                          f"tcp://HOST:{SCHEDULER_PORT}")

    try:
        scheme, location = parse_address(text)
        get_backend(scheme)
    except ValueError as e:
        raise refuse(str(e)) from None
    if scheme not in ("tcp", "tls", "ws", "wss"):
        return text, scheme, None, None  # no host and port to check (ucx, inproc)
    try:
        host, port = parse_host_port(location, default_port=SCHEDULER_PORT)
    except ValueError:
        raise refuse("not HOST:PORT") from None
    if not host or not 0 < port < 65536:
        raise refuse("not HOST:PORT with a port from 1 to 65535")
    bracketed = f"[{host}]" if ":" in host else host
    return f"{scheme}://{bracketed}:{port}", scheme, host, port


def resolve(host, port, timeout):
    """Raises OSError if `host` has no address; gives up looking after
    `timeout` s (getaddrinfo has no timeout of its own, so it runs on a
    thread that is left behind if it hangs)."""
    outcome = []
    lookup = threading.Thread(daemon=True, target=lambda: outcome.append(
        _try(socket.getaddrinfo, host, port, type=socket.SOCK_STREAM)))
    lookup.start()
    lookup.join(timeout)
    if not outcome:
        raise OSError(f"looking up {host!r} took more than {timeout:g} s")
    if isinstance(outcome[0], OSError):
        raise outcome[0]


def _try(f, *args, **kwargs):
    try:
        return f(*args, **kwargs)
    except OSError as e:
        return e


async def identity(address):
    """The answer of the Dask server at `address` to `identity`."""
    from distributed.comm import connect
    from distributed.security import Security

    comm = await connect(address, **Security().get_connection_args("client"))
    try:
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def reach_scheduler(text, timeout):
    """The address of a Dask scheduler that answered within `timeout` s, or
    StudyFailed saying what answered instead and what to try. Dask's own
    client would retry an unknown host until its timeout and wait for ever
    on a port that accepts connections but does not speak Dask (the
    dashboard's 8787)."""
    address, _, host, port = scheduler_address(text)
    if host is None:
        return address
    deadline = time.monotonic() + timeout
    try:
        resolve(host, port, timeout)
    except OSError as e:
        raise StudyFailed(f"--scheduler {address}: unknown host {host!r} "
                          f"({e.strerror or e}): check the name") from None
    # Anything listening? Refused connections are tried again until the
    # deadline: the scheduler may be starting beside the driver.
    while True:
        try:
            socket.create_connection((host, port), timeout=max(0.1, deadline - time.monotonic())).close()
            break
        except OSError as e:
            if time.monotonic() + 0.2 >= deadline:
                raise StudyFailed(
                    f"--scheduler {address}: cannot connect within {timeout:g} s (--connect-timeout): "
                    f"{e.strerror or e}; is `dask scheduler` running on {host}, listening on port "
                    f"{port}?") from None
            time.sleep(0.2)
    wrong_port = (f"{DASHBOARD_PORT} is the dashboard's port, the scheduler's is {SCHEDULER_PORT}"
                  if port == DASHBOARD_PORT else
                  f"is it the scheduler's port (`dask scheduler` prints it, {SCHEDULER_PORT} by default)?")
    try:
        answer = asyncio.run(asyncio.wait_for(identity(address), max(0.1, deadline - time.monotonic())))
    except (TimeoutError, asyncio.TimeoutError):
        raise StudyFailed(f"--scheduler {address}: accepts connections but gave no Dask answer "
                          f"within {timeout:g} s (--connect-timeout): {wrong_port}") from None
    except Exception as e:  # whatever the other end said, it is no Dask scheduler
        raise StudyFailed(f"--scheduler {address}: not a Dask scheduler ({type(e).__name__}: {e}): "
                          f"{wrong_port}") from None
    kind = answer.get("type") if isinstance(answer, dict) else None
    if kind != "Scheduler":
        raise StudyFailed(f"--scheduler {address}: a Dask {kind or 'server'}, not the scheduler: "
                          "give the scheduler's address (`dask scheduler` prints it)")
    return address


@contextlib.contextmanager
def connect(scheduler, workers, connect_timeout=10.0):
    """A client of the scheduler at `scheduler`, or of a LocalCluster of `workers` processes."""
    from dask.distributed import Client, LocalCluster

    # The driver says itself, in one line each, what goes wrong (a worker
    # lost, none left, the scheduler lost); Dask's own logs in this process
    # (the client's, the LocalCluster's scheduler and nannies) would add
    # warnings and tracebacks of its internals.
    # Dask's logging config gives some of its loggers levels of their own.
    for name in ["distributed", *logging.root.manager.loggerDict]:
        if name.split(".")[0] in ("distributed", "tornado"):
            logging.getLogger(name).setLevel(logging.CRITICAL)
    if scheduler:
        address = reach_scheduler(scheduler, connect_timeout)
        try:
            client = Client(address, timeout=connect_timeout)
        except (OSError, TimeoutError) as e:
            raise StudyFailed(f"--scheduler {address}: {e}") from None
        with client:
            yield client
        return
    # One task per core: each run's population is evaluated on one thread
    # (the results do not depend on it), not on rayon's pool of every core.
    os.environ.setdefault("RAYON_NUM_THREADS", "1")
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        yield client


class Parser(argparse.ArgumentParser):
    """argparse, its mistakes one line (UsageError) instead of the usage and exit."""

    def error(self, message):
        raise UsageError(f"{message} (`{self.prog} --help` lists the options)")


def loop_spec(args):
    """The study spec of the loop options (the JSON of tools' StudySpec)."""
    spec = json.loads(_native.default_spec_json())
    spec.update(stop_time_s=args.stop_time, step_s=args.step, setpoint_um=args.setpoint,
                limit_current_a=args.limit_current)
    return spec


def add_common(p):
    p.add_argument("--scheduler", help="address of a Dask scheduler, e.g. tcp://host:8786 "
                   "[default: a LocalCluster on this machine]")
    p.add_argument("--connect-timeout", type=float, default=10.0,
                   help="seconds to wait for --scheduler to answer [default: 10]")
    p.add_argument("--no-worker-timeout", type=float, default=30.0,
                   help="with no worker left, seconds to wait for one to join before stopping "
                        "(exit status 1); 0 stops at once [default: 30]")
    p.add_argument("--workers", type=int, default=2,
                   help="worker processes of the LocalCluster (without --scheduler) [default: 2]")
    p.add_argument("--limit-current", type=float, help="limit the coil current to +/- this many A")
    p.add_argument("--stop-time", type=float, default=5.0, help="stop time of each run [s]")
    p.add_argument("--step", type=float, default=1e-4, help="communication step [s]")
    p.add_argument("--setpoint", type=float, default=10.0, help="setpoint step height [um]")
    p.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out"), help="output folder")
    p.add_argument("--throughput-json", type=pathlib.Path,
                   help="also write the throughput figures to this JSON file")


def parser():
    top = Parser(prog="python -m mrf_bearing_py", description=__doc__.split("\n\n")[0])
    sub = top.add_subparsers(dest="command", required=True)
    ts = sub.add_parser("tune-study", help="every optimizer over several seeds (mrf-tools tune-study)")
    add_common(ts)
    ts.add_argument("--seeds", type=int, default=10, help="seeds per optimizer")
    ts.add_argument("--population", type=int, default=30, help="candidates per iteration, at least 4")
    ts.add_argument("--iterations", type=int, default=100, help="iterations of each run")
    ts.add_argument("--robust", type=float, help="worst ITAE over G1, G2 gains +/- this fraction")
    for name, (low, high), unit in (("kp", (0.001, 800.0), "A/um"), ("ki", (0.001, 10.0), "A/(um s)"),
                                    ("kd", (0.001, 200.0), "A s/um")):
        ts.add_argument(f"--{name}-bounds", type=float, nargs=2, default=[low, high],
                        help=f"bounds of {name.capitalize()} [{unit}] [default: {low:g} {high:g}]")
    sw = sub.add_parser("sweep", help="grid or Monte Carlo over gains and plant (mrf-tools sweep)")
    add_common(sw)
    for name, default in (("kp", [200.0, 800.0]), ("ki", [0.001]), ("kd", [100.0, 200.0]),
                          ("g1-gain", [0.7, 1.3]), ("g2-gain", [1.0])):
        sw.add_argument(f"--{name}", type=float, nargs="+", default=default,
                        help=f"one value or a range [default: {' '.join(map(str, default))}]")
    # No default in argparse, so that --grid given with --monte-carlo is seen.
    sw.add_argument("--grid", type=int, help="points per swept range of the grid [default: 3]")
    sw.add_argument("--monte-carlo", type=int, help="draw this many points instead of a grid")
    sw.add_argument("--seed", type=int, default=1, help="seed of the Monte Carlo draw")
    sw.add_argument("--points-per-task", type=int, default=50,
                    help="sweep points per Dask task [default: 50]")
    return top


def study_spec(args, p=None):
    spec = loop_spec(args)
    spec.update(robust_spread=args.robust, kp_bounds=list(args.kp_bounds),
                ki_bounds=list(args.ki_bounds), kd_bounds=list(args.kd_bounds))
    return spec


def sweep_spec(args, p=None):
    ranges = {}
    for name in ("kp", "ki", "kd", "g1_gain", "g2_gain"):
        values = getattr(args, name)
        ranges[name] = {"low": values[0], "high": values[-1]}
    if args.monte_carlo is not None:
        ranges["sampling"] = {"monte_carlo": {"samples": args.monte_carlo, "seed": args.seed}}
    else:
        grid = 3 if args.grid is None else args.grid
        ranges["sampling"] = {"grid": {"points_per_axis": grid}}
    return ranges


def shown(values):
    return " ".join(f"{v:g}" for v in (values if isinstance(values, list) else [values]))


# (option, least value): a count below it would run nothing or be refused by
# a worker after the cluster has started.
COUNTS = (("workers", 1), ("points_per_task", 1), ("seeds", 1), ("iterations", 1),
          ("population", 4), ("grid", 1), ("monte_carlo", 1), ("seed", 0))
FLOATS = ("connect_timeout", "no_worker_timeout", "limit_current", "stop_time", "step", "setpoint",
          "robust", "kp_bounds", "ki_bounds", "kd_bounds", "kp", "ki", "kd", "g1_gain", "g2_gain")


def option(name):
    return "--" + name.replace("_", "-")


def check_options(args):
    """The checks of mrf-tools' command line that argparse cannot make, before
    any work: UsageError naming the option. The loop and the ranges are
    checked further by the Rust spec (check_spec, sweep_points)."""
    for name, least in COUNTS:
        value = getattr(args, name, None)
        if value is not None and value < least:
            raise UsageError(f"{option(name)} {value}: must be at least {least}")
    for name in FLOATS:
        value = getattr(args, name, None)
        values = value if isinstance(value, list) else [value]
        if value is not None and not all(math.isfinite(v) for v in values):
            raise UsageError(f"{option(name)} {shown(value)}: "
                             + ("give finite numbers" if isinstance(value, list) else "must be a finite number"))
    for name in ("kp", "ki", "kd", "g1_gain", "g2_gain"):
        values = getattr(args, name, [])
        if len(values) > 2:
            raise UsageError(f"{option(name)} {shown(values)}: one value or two")
    for name in ("kp_bounds", "ki_bounds", "kd_bounds"):
        low, high = getattr(args, name, (0, 1))
        if not low < high:
            raise UsageError(f"{option(name)} {low:g} {high:g}: give two finite numbers, low below high")
    if getattr(args, "monte_carlo", None) is not None and args.grid is not None:
        raise UsageError(f"--grid {args.grid} --monte-carlo {args.monte_carlo}: give one of the two")
    if not args.connect_timeout > 0:
        raise UsageError(f"--connect-timeout {args.connect_timeout:g}: must be more than 0 s")
    if not args.no_worker_timeout >= 0:
        raise UsageError(f"--no-worker-timeout {args.no_worker_timeout:g}: must be 0 s or more")
    if 0 < args.step < args.stop_time and args.stop_time / args.step < MIN_STEPS_AFTER_SETPOINT * (1 - 1e-9):
        raise UsageError(
            f"--step {args.step:g}: longer than a tenth of --stop-time {args.stop_time:g}; tr, Mp and "
            f"ts need at least {MIN_STEPS_AFTER_SETPOINT} communication steps: use --step "
            f"{args.stop_time / MIN_STEPS_AFTER_SETPOINT:g} or less")
    if args.scheduler:
        scheduler_address(args.scheduler)
    writable_folder("--out", args.out)
    if args.throughput_json:
        writable_file("--throughput-json", args.throughput_json)


def writable_folder(name, folder):
    """Refuses a folder that cannot be made or written into, as mrf-tools
    does, but leaves nothing behind: the folders it makes to try are removed
    (the study may still fail, and must then have written nothing)."""
    missing, existing = [], folder
    while not existing.exists() and existing != existing.parent:
        missing.append(existing)
        existing = existing.parent
    made = []
    try:
        for path in reversed(missing):
            path.mkdir()
            made.append(path)
        # Creating a file is the only sure test (permissions, read-only mounts, root).
        with tempfile.TemporaryFile(dir=folder, prefix=".mrf-bearing-py-write-test"):
            pass
    except OSError as e:
        raise UsageError(f"{name} {folder}: cannot write into this folder: {e.strerror or e}") from None
    finally:
        for path in reversed(made):
            path.rmdir()


def writable_file(name, file):
    if file.is_dir():
        raise UsageError(f"{name} {file}: is a folder; give a file name")
    writable_folder(name, file.parent)


def write(out, files):
    out.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (out / name).write_text(text)


def run(argv):
    args = parser().parse_args(argv)
    check_options(args)
    try:
        if args.command == "tune-study":
            spec = study_spec(args)
            _native.check_spec(json.dumps(spec))  # mistakes refused before the cluster starts
            with connect(args.scheduler, args.workers, args.connect_timeout) as client:
                name, md, csv, throughput, _ = tune_study(client, spec, args.seeds, args.population,
                                                       args.iterations, args.no_worker_timeout)
            write(args.out, {f"{name}.md": md, f"{name}_history.csv": csv})
            print(md)
            print(f"wrote {args.out}/{name}.md and {name}_history.csv")
        else:
            spec, sweeping = loop_spec(args), sweep_spec(args)
            _native.check_spec(json.dumps(spec))
            _native.sweep_points(json.dumps(sweeping))
            with connect(args.scheduler, args.workers, args.connect_timeout) as client:
                md, csv, throughput = sweep(client, spec, sweeping, args.points_per_task,
                                            args.no_worker_timeout)
            write(args.out, {"sweep.md": md, "sweep.csv": csv})
            print(md)
            print(f"wrote {args.out}/sweep.md and sweep.csv")
    except ValueError as e:  # the Rust spec's refusals, each naming its option
        raise UsageError(str(e)) from None
    if args.throughput_json:
        args.throughput_json.write_text(json.dumps(throughput, indent=1) + "\n")
    return 0


def main(argv=None):
    """The command line; its exit status (2: a mistake of the options, 1: the
    study could not run or finish)."""
    try:
        return run(argv)
    except UsageError as e:
        say(f"error: {e}")
        return 2
    except StudyFailed as e:
        say(f"error: {e}")
        return 1
    except KeyboardInterrupt:
        say("interrupted: nothing written")
        return 130
