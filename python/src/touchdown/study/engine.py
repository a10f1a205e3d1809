"""Running a study: its points on Dask, every finished point appended to the table at once.

A point is one coupled run of the study's inputs, made by a *point runner* on a worker
(`run_point`, see touchdown.study.runners), then scored into the table's result columns
(`runners.metrics`). The default runner is `NativeRunner`, the Rust master (`touchdown-cosim
serve`); `FmpyRunner` is fmpy's FMU2Slave loop, kept for cross-checks. Either keeps one
RotorTdb and one OrbitIdentifier per worker thread, reused through fmi2Reset from point to
point (`FmuPlugin` hands them out). A point that fails (a refused parameter, a failed
initialisation or step, a worker that died) becomes a row with its error; the rest go on. The
FMUs (and the native master) travel from the client to the workers inside the plugin; the
workers import this installed package.
"""
from __future__ import annotations

import hashlib
import os
import socket
import sys
import threading
import time
from pathlib import Path

from distributed.diagnostics.plugin import WorkerPlugin

from ..paths import FMU_DIR, IDENTIFIER_FMU, MASTER, MASTER_BINARY, PLANT_FMU
from .runners import NativeRunner, point_result
from .spec import Study, tasks
from .table import Table

class FmuPlugin(WorkerPlugin):
    """Dask worker plugin: receives the FMUs' bytes (and the native master's, for a runner that
    needs it), writes them into the worker's directory and hands each worker thread its own
    point runner (created on first use, freed at teardown). A runner is made as
    `runner(file_paths, tag, unzipdir)` and offers `run_point(inputs)`, `messages()`,
    `recover()` and `free()` (touchdown.study.runners)."""

    idempotent = False

    def __init__(self, fmus: dict[str, bytes], key: str, runner=NativeRunner):
        self.fmus = fmus
        self.key = key
        self.make_runner = runner

    def setup(self, worker):
        base = Path(getattr(worker, "local_directory", None) or os.getcwd()) / f"touchdown-fmus-{self.key}"
        base.mkdir(parents=True, exist_ok=True)
        self.base = base
        self.paths = {}
        for name, data in self.fmus.items():
            p = base / name
            if not p.exists() or p.stat().st_size != len(data):
                tmp = p.with_suffix(".part")
                tmp.write_bytes(data)
                if name == MASTER_BINARY:
                    tmp.chmod(0o755)
                tmp.replace(p)
            self.paths[name] = p
        name = getattr(worker, "name", None)
        self.worker_name = f"{socket.gethostname()}/{name if name is not None else os.getpid()}"
        self._local = threading.local()
        self._runners: list = []
        self._lock = threading.Lock()

    def runner(self):
        runner = getattr(self._local, "runner", None)
        if runner is None:
            tag = f"{self.worker_name}-{threading.get_ident()}"
            runner = self.make_runner(self.paths, tag, self.base / "instances")
            self._local.runner = runner
            with self._lock:
                self._runners.append(runner)
        return runner

    def drop(self):
        """Forgets this thread's runner after a failure it may not recover from."""
        runner = getattr(self._local, "runner", None)
        if runner is not None:
            self._local.runner = None
            with self._lock:
                self._runners.remove(runner)
            runner.free()

    def teardown(self, worker):
        for runner in list(self._runners):
            runner.free()
        self._runners.clear()


def run_task(task: dict, plugin_name: str) -> dict:
    """A Dask task: one point. Never raises; a failure becomes a row with status 'error'."""
    from distributed import get_worker

    t0 = time.perf_counter()
    row = {"point_id": task["point_id"], "point": task["point"], **task["varied"]}
    plugin = get_worker().plugins[plugin_name]
    row["worker"] = plugin.worker_name
    row["fmu_build"] = plugin.key
    try:
        runner = plugin.runner()
    except BaseException as e:  # noqa: BLE001 - the point is recorded, the study goes on
        if isinstance(e, KeyboardInterrupt):
            raise
        row["status"] = "error"
        row["error"] = f"{type(e).__name__}: {e}"
    else:
        fields, usable = point_result(runner, task["inputs"])
        row.update(fields)
        if not usable:  # replaced by a new runner on the next point
            plugin.drop()
    row["sim_wall_time"] = time.perf_counter() - t0
    return row


# --------------------------------------------------------------------------------------------
# Client side


def _worker_files(with_master: bool) -> tuple[dict[str, bytes], str]:
    """The files a worker needs, by name, and the FMU build's key (a hash of the two FMUs: the
    table's fmu_build column)."""
    files = {}
    for name in (PLANT_FMU, IDENTIFIER_FMU):
        p = FMU_DIR / name
        if not p.exists():
            raise SystemExit(f"sweep: {p} not found; build the FMUs first (scripts/build-fmus)")
        files[name] = p.read_bytes()
    key = hashlib.sha256(b"".join(files.values())).hexdigest()[:12]
    if with_master:
        if not MASTER.exists():
            raise SystemExit(f"sweep: the native master {MASTER} was not found; build it with "
                             f"scripts/build-fmus, or run with --master fmpy")
        files[MASTER_BINARY] = MASTER.read_bytes()
    return files, key


def _progress(total: int, initial: int, enabled: bool):
    """A tqdm bar on a terminal; elsewhere (a log file, CI) a line every tenth of the study."""
    if enabled and sys.stderr.isatty():
        from tqdm import tqdm

        return tqdm(total=total, initial=initial, unit="pt", smoothing=0.1, dynamic_ncols=True)

    class Lines:
        def __init__(self):
            self.n, self.note, self.every = initial, "", max(1, total // 10)

        def update(self, k=1):
            self.n += k
            if enabled and (self.n % self.every == 0 or self.n == total):
                print(f"  {self.n}/{total} points{self.note}", file=sys.stderr, flush=True)

        def set_postfix_str(self, s):
            self.note = f", {s}"

        def close(self):
            pass

    return Lines()


def run_study(study: Study, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, max_points: int | None = None, log=print, runner=NativeRunner) -> dict:
    """Runs the points of `study` missing from its table, each with a `runner` (see FmuPlugin)
    on a worker. Returns counts and timings."""
    from distributed import Client, LocalCluster, as_completed

    all_tasks = tasks(study)
    table = Table(study.output, study.columns)
    if table.dropped_partial:
        log(f"sweep: dropped an unfinished last line of {study.output} (a write cut short)")
    known = {t["point_id"] for t in all_tasks}
    foreign = len(set(table.done) - known)
    missing = [t for t in all_tasks if t["point_id"] not in table.done]
    done_before = len(all_tasks) - len(missing)
    todo = missing[:max_points] if max_points is not None else missing
    log(f"sweep {study.name}: {len(all_tasks)} points ({study.method}), {done_before} already in "
        f"{study.output}, {len(todo)} to run" + (f"; {foreign} rows of other settings kept" if foreign else ""))
    summary = {"points": len(all_tasks), "already_done": done_before, "computed": 0, "failed": 0,
               "wall_time": 0.0, "workers": 0}
    if not todo:
        table.close()
        return summary

    cluster = None
    t_start = time.perf_counter()
    try:
        if scheduler:
            client = Client(scheduler)
        else:
            n = workers or (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                            else os.cpu_count() or 1)
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=40)
            client = Client(cluster)
        try:
            fmus, key = _worker_files(getattr(runner, "needs_master", False))
            others = sum(1 for r in table.done.values() if r.get("fmu_build") not in (None, key))
            if others:
                log(f"  note: {others} finished rows were computed with another build of the FMUs "
                    f"(column fmu_build); this build is {key}")
            plugin_name = f"touchdown-fmus-{key}-{runner.__name__}"
            client.register_plugin(FmuPlugin(fmus, key, runner), name=plugin_name)
            nworkers = len(client.scheduler_info().get("workers", {}))
            summary["workers"] = nworkers
            log(f"  on {nworkers} worker(s) at {client.scheduler.address}"
                + ("" if nworkers else ": waiting for workers to join"))
            futures = [client.submit(run_task, t, plugin_name, pure=False, key=f"point-{t['point_id']}")
                       for t in todo]
            by_key = {f.key: t for f, t in zip(futures, todo)}
            bar = _progress(len(all_tasks), done_before, progress)
            t_first = time.perf_counter()
            try:
                for fut in as_completed(futures):
                    t = by_key[fut.key]
                    try:
                        row = fut.result()
                    except Exception as e:  # a worker died, the task was lost, ...
                        row = {"point_id": t["point_id"], "point": t["point"], **t["varied"],
                               "status": "error", "error": f"{type(e).__name__}: {e}", "fmu_build": key}
                    table.append(row)
                    summary["computed"] += 1
                    if row.get("status") != "ok":
                        summary["failed"] += 1
                        bar.set_postfix_str(f"{summary['failed']} failed")
                    bar.update(1)
                    fut.release()
            finally:
                bar.close()
            summary["wall_time"] = time.perf_counter() - t_first
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()
        table.close()
    summary["total_time"] = time.perf_counter() - t_start
    return summary


