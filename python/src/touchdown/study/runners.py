"""Point runners: one coupled run of a study point's inputs on a worker, and the row's result
columns from its series (`metrics`).

`NativeRunner` (the default) drives one `touchdown-cosim serve` process (crates/cosim; the
protocol is in docs/studies.md, "The native point runner"). That process opens the packaged
FMUs through the `fmi` crate, instantiates RotorTdb and OrbitIdentifier once and resets them
between points, so a study runs exactly what users get, at the speed of the Rust master.
`FmpyRunner` is the same coupling in fmpy's loop (touchdown.cosim), kept as `--master fmpy`
for cross-checks (tests/python/test_sweep.py compares the two on a small study). Both return
the same series, from which `metrics` builds the row.

The native master travels to the workers with the FMUs (engine.FmuPlugin); scripts/build-fmus
builds it for the machine that builds it (x86-64 Linux), so a remote cluster needs workers of
that kind, or `--master fmpy`.
"""
from __future__ import annotations

import base64
import json
import os
import subprocess
from pathlib import Path

import numpy as np

from .. import scoring
from ..cosim import System
from ..paths import IDENTIFIER_FMU, MASTER_BINARY, PLANT_FMU

PROTOCOL = 1  # of `touchdown-cosim serve`

PLANT_RECORD = ["orbit_truth", "contact_force", "tdb_temperature", "speed", "inner_race_speed",
                "model_validity"]
IDENT_RECORD = ["orbit_class", "ready"]


class FmpyRunner:
    """The fmpy point runner: a RotorTdb and an OrbitIdentifier instance, reused point after
    point through fmi2Reset; the FMUs' warnings and errors are kept for the table."""

    def __init__(self, fmus: dict[str, Path], tag: str, unzipdir: Path | None = None):
        self.log: list[str] = []
        self.system = System(fmu_dir=fmus[PLANT_FMU].parent, tag=tag, log=self.log, unzipdir=unzipdir)

    def run_point(self, inputs: dict) -> dict[str, np.ndarray]:
        """One coupled run of a point's inputs; the series `metrics` scores. Raises on an FMU
        failure."""
        stop, step = inputs["stop_time"], inputs["step"]
        s = self.system
        if s.used:
            s.reset()
        del self.log[:]
        s.start(stop, inputs["plant"], [inputs["identifier"]])
        ident = s.identifiers[0]
        tr = s.run(stop, step, record={s.plant: PLANT_RECORD, ident: IDENT_RECORD})
        s.terminate()
        return {"time": tr.time, **tr[s.plant], **tr[ident]}

    def messages(self) -> list[str]:
        """The FMUs' last log messages, for the error of a failed point."""
        return self.log[-3:]

    def recover(self):
        """After a failed point: back to a state the next point can start from (raises if the
        instances cannot be reset)."""
        self.system.reset()

    def free(self):
        self.system.free()


def metrics(cols: dict, warmup: float) -> dict:
    """The table's result columns from one run's time series."""
    t = cols["time"]
    truth, ident, ready = cols["orbit_truth"].astype(int), cols["orbit_class"].astype(int), cols["ready"]
    m = scoring.after(t, warmup)
    ts = scoring.shares(truth, m)
    ids = scoring.shares(ident, m)
    dominant = int(np.argmax(ts))
    row = {"truth_class": dominant, "ident_class": int(np.argmax(ids))}
    row.update({f"truth_share_{k}": float(ts[i]) for i, k in enumerate(scoring.CLASS_KEYS)})
    row.update({f"ident_share_{k}": float(ids[i]) for i, k in enumerate(scoring.CLASS_KEYS)})
    row.update(
        accuracy=scoring.accuracy(ident, truth, m),
        truth_onset=scoring.first_time(t, truth == dominant),
        latency=scoring.first_time(t, ready & (ident == dominant)),
        peak_contact_force=float(np.max(cols["contact_force"])),
        peak_tdb_temperature=float(np.max(cols["tdb_temperature"])),
        final_speed=float(cols["speed"][-1]),
        final_inner_race_speed=float(cols["inner_race_speed"][-1]),
        final_truth=int(truth[-1]),
        final_ident=int(ident[-1]),
    )
    # Over the whole run, warm-up included: a plant beyond its ranges at the drop is as
    # invalid as later.
    validity = cols["model_validity"].astype(int)
    row.update(
        model_validity=int(np.bitwise_or.reduce(validity)),
        invalid_onset=scoring.first_time(t, validity != 0),
    )
    return row


def _json_value(v):
    """Start values as JSON: NumPy scalars as the Python numbers they hold."""
    if isinstance(v, np.generic):
        return v.item()
    raise TypeError(f"start value {v!r} of type {type(v).__name__} is not a number or a boolean")


class NativeRunner:
    """One `touchdown-cosim serve` worker process per Dask worker thread; its FMU pair is made
    once and reset for every point. A worker process that dies under a point is replaced on
    the next point (`recover`)."""

    needs_master = True

    def __init__(self, files: dict[str, Path], tag: str, unzipdir: Path | None = None):
        self.binary = Path(files[MASTER_BINARY])
        self.fmu_dir = Path(files[PLANT_FMU]).parent
        if Path(files[IDENTIFIER_FMU]).parent != self.fmu_dir:
            raise ValueError("NativeRunner: both FMUs must be in one folder")
        self.tag = tag
        self.record = {"plant": PLANT_RECORD, "identifier": IDENT_RECORD}
        self.log: list[str] = []
        self.proc: subprocess.Popen | None = None
        self.next_id = 0
        self._start()

    def _start(self):
        if not os.access(self.binary, os.X_OK):
            raise RuntimeError(f"native master {self.binary} is missing or not executable "
                               f"(build it with scripts/build-fmus, or use --master fmpy)")
        self.proc = subprocess.Popen([str(self.binary), "serve", "--fmu-dir", str(self.fmu_dir)],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                                     bufsize=1)
        line = self.proc.stdout.readline()
        ready = json.loads(line) if line.strip() else {"ready": False, "error": "no ready line"}
        if not ready.get("ready"):
            self.proc.wait()
            raise RuntimeError(f"touchdown-cosim serve did not start: {ready.get('error')}")
        if ready.get("protocol") != PROTOCOL:
            self.free()
            raise RuntimeError(f"touchdown-cosim serve speaks protocol {ready.get('protocol')}, "
                               f"this package protocol {PROTOCOL}: rebuild with scripts/build-fmus")

    def run_point(self, inputs: dict) -> dict[str, np.ndarray]:
        """One coupled run of a point's inputs: the series `metrics` scores, as
        `FmpyRunner.run_point` returns them. Raises on a refused or failed point."""
        if self.proc is None or self.proc.poll() is not None:
            self._start()
        self.next_id += 1
        step = inputs["step"]
        request = {"id": self.next_id, "plant": inputs["plant"], "identifier": inputs["identifier"],
                   "stop_time": inputs["stop_time"], "step": step, "record": self.record}
        self.log = []
        try:
            self.proc.stdin.write(json.dumps(request, default=_json_value) + "\n")
            self.proc.stdin.flush()
            line = self.proc.stdout.readline()
        except BrokenPipeError:
            line = ""
        if not line:
            status = self.proc.wait()
            raise RuntimeError(f"touchdown-cosim serve ended under this point (exit status {status})")
        r = json.loads(line)
        self.log = list(r.get("log", []))
        if r.get("id") != self.next_id:
            raise RuntimeError(f"touchdown-cosim serve answered request {r.get('id')!r}, "
                               f"expected {self.next_id}")
        if not r["ok"]:
            self.log = []  # the error ends with what the FMUs logged
            raise RuntimeError(r["error"])
        cols = {"time": np.arange(r["steps"] + 1) * step}
        for unit in ("plant", "identifier"):
            for name, s in r["series"][unit].items():
                cols[name] = np.frombuffer(base64.b64decode(s["data"]), dtype=s["dtype"])
        return cols

    def messages(self) -> list[str]:
        """The FMUs' last log messages, for the error of a failed point."""
        return self.log[-3:]

    def recover(self):
        """After a failed point: the worker process frees and renews its instances itself; one
        that died is restarted here."""
        if self.proc is None or self.proc.poll() is not None:
            self._start()

    def free(self):
        if self.proc is not None:
            if self.proc.poll() is None:
                self.proc.stdin.close()
                try:
                    self.proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()
            self.proc = None


def point_result(runner, inputs: dict) -> tuple[dict, bool]:
    """One point through `runner`: its metrics with status 'ok', or status 'error' with the
    error and the runner's messages, after which the runner is asked to recover. Gives the
    row's fields and whether the runner can go on (False: its recovery failed too).
    KeyboardInterrupt propagates."""
    try:
        series = runner.run_point(inputs)
        return {**metrics(series, inputs["warmup"]), "status": "ok"}, True
    except BaseException as e:  # noqa: BLE001 - the point is recorded, the study goes on
        if isinstance(e, KeyboardInterrupt):
            raise
        detail = "; ".join(runner.messages())
        fields = {"status": "error", "error": f"{type(e).__name__}: {e}" + (f" [{detail}]" if detail else "")}
    try:
        runner.recover()
    except Exception:  # noqa: BLE001 - a runner that cannot recover is replaced
        return fields, False
    return fields, True

