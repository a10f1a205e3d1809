"""The what-if study engine (touchdown.study, scripts/sweep.py) and its maps
(touchdown.plots.maps, scripts/sweep_plots.py): study files, sampling, a tiny study on the
local Dask cluster, a failing point, interruption and resume, a cluster started apart."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from touchdown import cosim, scoring
from touchdown.paths import ROOT
from touchdown.plots import maps
from touchdown.scenarios import load_scenario, noise_std_for_snr
from touchdown.study import cli, engine, spec, table

TINY = ROOT / "studies" / "ci_tiny.toml"


def _study(tmp_path: Path, body: str, name: str = "s") -> Path:
    p = tmp_path / f"{name}.toml"
    p.write_text(textwrap.dedent(body))
    return p


@pytest.fixture(scope="module")
def tiny_table(tmp_path_factory):
    """The CI study run once on the default local cluster (2 workers)."""
    out = tmp_path_factory.mktemp("tiny") / "ci_tiny.csv"
    assert cli.main([str(TINY), "--out", str(out), "--workers", "2", "--no-progress"]) == 0
    return out


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """An existing cluster, started apart as users do (`dask scheduler`, `dask worker`), in a
    directory of its own and without this checkout on its path: the workers import the installed
    package and the client ships the FMUs. One worker with one thread, so the FMU pair is reused
    from point to point."""
    d = tmp_path_factory.mktemp("cluster")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    sfile = d / "scheduler.json"
    procs = [subprocess.Popen([sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1",
                               "--port", "0", "--no-dashboard", "--scheduler-file", str(sfile)],
                              cwd=d, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        address = None
        while address is None and time.monotonic() < deadline:
            try:
                address = json.loads(sfile.read_text())["address"]
            except (OSError, ValueError, KeyError):
                time.sleep(0.05)
        assert address, "the scheduler did not start"
        procs.append(subprocess.Popen([sys.executable, "-m", "dask", "worker", "--scheduler-file",
                                       str(sfile), "--nthreads", "1", "--nworkers", "1",
                                       "--no-dashboard", "--local-directory", str(d / "worker")],
                                      cwd=d, env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL))
        from distributed import Client

        with Client(address, timeout=30) as c:
            c.wait_for_workers(1, timeout=60)
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


# --- study files -------------------------------------------------------------------------------


@pytest.mark.parametrize("body, expect", [
    ("[plant.frictoin]\nmin = 0\nmax = 1\npoints = 2\n", ":1: plant.frictoin: RotorTdb has no variable"),
    ("[study]\nstop_time = 1\n\n[plant.unbalance]\nmin = 2e-6\nmax = 1e-6\npoints = 3\n",
     ":6: plant.unbalance.max: max 1e-06 is below min 2e-06"),
    ("[plant.unbalance]\nmin = 1e-6\nmax = 2e-6\n", ":1: plant.unbalance: a grid parameter needs points"),
    ("[sampling]\nmethod = 'lhs'\npoints = 4\n[plant.unbalance]\nmin = 0\nmax = 1e-5\nscale = 'log'\n",
     ":5: plant.unbalance.min: a log scale needs min > 0"),
    ("[identifier.x]\nvalues = [0.0]\n", ":1: identifier.x: 'x' is an input, not a parameter"),
    ("[plant]\nunbalance = 'big'\n[plant.clearance]\nvalues = [2e-4]\n", ":2: plant.unbalance: expected a number"),
    ("[study]\nscenario = 'nope'\n[plant.clearance]\nvalues = [2e-4]\n", ":2: study.scenario: unknown scenario"),
    ("[study]\nstop_tme = 1\n", ":2: study.stop_tme: unknown key"),
    ("[plant.unbalance\nmin = 1\n", ":1: not valid TOML"),
    ("[noise]\nsnr_db = 20\nstd = 1e-6\n[plant.clearance]\nvalues = [2e-4]\n", "noise: give the noise either"),
])
def test_study_errors_name_line_and_field(tmp_path, body, expect):
    p = _study(tmp_path, body)
    with pytest.raises(spec.StudyError) as e:
        spec.load_study(p)
    msg = str(e.value)
    assert msg.startswith(str(p)), msg
    assert (f"{p}{expect}" if expect.startswith(":") else expect) in msg, msg


def test_grid_and_latin_hypercube(tmp_path):
    grid = spec.load_study(_study(tmp_path, """
        [plant.unbalance]
        min = 1e-6
        max = 1e-4
        points = 3
        scale = "log"
        [identifier.hysteresis]
        values = [1, 2]
        [noise]
        snr_db = 20
    """, "grid"))
    pts = spec.points(grid)
    assert len(pts) == 6
    assert [p["plant.unbalance"] for p in pts[::2]] == pytest.approx([1e-6, 1e-5, 1e-4])
    t = spec.tasks(grid)[0]["inputs"]
    assert t["identifier"] == {"hysteresis": 1, "clearance": 2.5e-4, "sample_rate": pytest.approx(1e4)}
    assert t["plant"]["sensor_noise_std"] == pytest.approx(noise_std_for_snr(20, 2.5e-4))

    body = """
        [sampling]
        method = "lhs"
        points = 40
        seed = 7
        [plant.friction_coefficient]
        min = 0.0
        max = 0.8
        [plant.unbalance]
        min = 1e-7
        max = 1e-4
        scale = "log"
        [plant.clearance]
        values = [2e-4, 3e-4]
    """
    lhs = spec.load_study(_study(tmp_path, body, "lhs"))
    a, b = spec.tasks(lhs), spec.tasks(lhs)
    assert [x["point_id"] for x in a] == [x["point_id"] for x in b], "seeded: the same points"
    mu = np.array([x["varied"]["plant.friction_coefficient"] for x in a])
    e = np.array([x["varied"]["plant.unbalance"] for x in a])
    # One sample in each of the 40 strata of each dimension.
    assert sorted(np.floor(mu / 0.8 * 40).astype(int)) == list(range(40))
    assert sorted(np.floor(np.log(e / 1e-7) / np.log(1e3) * 40).astype(int)) == list(range(40))
    # The identifier follows the point's plant clearance unless told otherwise.
    assert all(x["inputs"]["identifier"]["clearance"] == x["varied"]["plant.clearance"] for x in a)
    other = spec.load_study(_study(tmp_path, body.replace("seed = 7", "seed = 8"), "lhs8"))
    assert spec.tasks(other)[0]["point_id"] != a[0]["point_id"]


def test_example_study_loads():
    s = spec.load_study(ROOT / "studies" / "friction_unbalance.toml")
    assert len(spec.tasks(s)) == 320 and s.param_columns == ["plant.friction_coefficient", "plant.unbalance"]
    assert not s.warnings


# --- running -----------------------------------------------------------------------------------


def test_tiny_study_on_the_local_cluster(tiny_table):
    rows = table.read_table(tiny_table)
    assert len(rows) == 6 and len({r["point_id"] for r in rows}) == 6
    ok = [r for r in rows if r["status"] == "ok"]
    bad = [r for r in rows if r["status"] == "error"]
    # The impossible friction coefficient is reported with the FMU's own message; the rest finish.
    assert len(bad) == 2 and all(r["plant.friction_coefficient"] == "-0.1" for r in bad)
    assert all("friction_coefficient" in r["error"] and "refused" in r["error"] for r in bad)
    assert all(r["accuracy"] == "" for r in bad)
    assert len(ok) == 4
    truth = {(float(r["plant.unbalance"]), float(r["plant.friction_coefficient"])): int(r["truth_class"]) for r in ok}
    assert truth[(1e-6, 0.1)] == 2 and truth[(1e-5, 0.1)] == 1, truth
    for r in ok:
        shares = [float(r[f"truth_share_{k}"]) for k in scoring.CLASS_KEYS]
        assert sum(shares) == pytest.approx(1.0)
        assert 0 <= float(r["accuracy"]) <= 1
        assert float(r["peak_contact_force"]) > 0 and float(r["peak_tdb_temperature"]) > 293
        assert 0 < float(r["final_speed"]) < 1256.7
        assert (r["model_validity"], r["invalid_onset"]) == ("0", ""), "the reference drop stays valid"
    # Every point is the coupled co-simulation of cosim.run, sample for sample.
    r = next(r for r in ok if float(r["plant.unbalance"]) == 1e-6 and float(r["plant.friction_coefficient"]) == 0.3)
    values, _ = load_scenario("pendulum_reference")
    res = cosim.run(dict(values, unbalance=1e-6, friction_coefficient=0.3), 2.5e-4, 0.3, 1e-4)
    c = res.columns
    accuracy = scoring.accuracy(c["orbit_class"], c["orbit_truth"], scoring.after(c["time"], 0.15))
    assert float(r["accuracy"]) == pytest.approx(accuracy, abs=1e-9)
    assert float(r["peak_contact_force"]) == pytest.approx(res.columns["contact_force"].max(), rel=1e-9)
    assert float(r["final_speed"]) == pytest.approx(res.columns["speed"][-1], rel=1e-9)


def test_native_and_fmpy_masters_give_the_same_rows(tiny_table, tmp_path):
    """The default master (the Rust one, touchdown-cosim serve) and fmpy's loop give the same
    rows: every result column equal as written (classes exactly, Reals to the last digit
    written); the refused points fail under both, each saying what the FMU refused."""
    out = tmp_path / "fmpy.csv"
    assert cli.main([str(TINY), "--out", str(out), "--workers", "2", "--no-progress", "--master", "fmpy"]) == 0
    native = {r["point_id"]: r for r in table.read_table(tiny_table)}
    fmpy = {r["point_id"]: r for r in table.read_table(out)}
    assert native.keys() == fmpy.keys() and len(native) == 6
    apart = {"sim_wall_time", "worker", "finished_at", "error"}
    for pid, r in native.items():
        assert {k: v for k, v in r.items() if k not in apart} == \
            {k: v for k, v in fmpy[pid].items() if k not in apart}, pid
        if r["status"] == "error":
            assert "friction_coefficient" in r["error"] and "friction_coefficient" in fmpy[pid]["error"]


def test_the_table_records_whether_the_plant_stayed_valid(tmp_path, capsys):
    """A point whose Hertz range ends at 1 N leaves the plant's validity at its first impact:
    its row has model_validity bit 1 and invalid_onset at the first communication point whose
    penetration is beyond that range (the monitor samples inside the steps too, so at most
    one step earlier); at the default range the same drop stays valid (0, no onset). Both
    masters write the same rows, and the maps mark the invalid points."""
    p = _study(tmp_path, """
        [study]
        scenario = "pendulum_reference"
        stop_time = 0.05
        warmup = 0.02
        [plant.contact_load_limit]
        values = [1.0, 8700.0]
        [plant.unbalance]
        values = [1e-6, 2e-6]
    """)
    rows = {}
    for master in ("native", "fmpy"):
        out = tmp_path / f"{master}.csv"
        assert cli.main([str(p), "--out", str(out), "--workers", "1", "--no-progress",
                         "--master", master]) == 0
        rows[master] = {r["point_id"]: r for r in table.read_table(out)}
    apart = {"sim_wall_time", "worker", "finished_at"}
    assert rows["native"].keys() == rows["fmpy"].keys()
    for pid, r in rows["native"].items():
        assert {k: v for k, v in r.items() if k not in apart} == \
            {k: v for k, v in rows["fmpy"][pid].items() if k not in apart}, pid
    values, _ = load_scenario("pendulum_reference")
    defaults = spec.load_study(p).plant_defaults
    k, n = defaults["contact_stiffness"], defaults["contact_exponent"]
    for r in rows["native"].values():
        assert r["status"] == "ok", r["error"]
        limit = float(r["plant.contact_load_limit"])
        if limit == 8700.0:
            assert (r["model_validity"], r["invalid_onset"]) == ("0", "")
            continue
        assert int(r["model_validity"]) & 1
        with cosim.System(identifiers=()) as s:
            start = dict(values, contact_load_limit=limit, unbalance=float(r["plant.unbalance"]))
            s.start(0.05, start, [])
            tr = s.run(0.05, 1e-4, record={s.plant: ["penetration"]})
        beyond = tr.time[np.flatnonzero(tr[s.plant]["penetration"] > (limit / k) ** (1 / n))[0]]
        assert beyond - 1e-4 - 1e-12 <= float(r["invalid_onset"]) <= beyond
    capsys.readouterr()
    assert maps.main([str(p), "--table", str(tmp_path / "native.csv"), "--out-dir", str(tmp_path)]) == 0
    assert "plant validity: left at 2 points (Hertz range), hatched" in capsys.readouterr().out


def test_rerun_computes_nothing(tiny_table, capsys):
    before = tiny_table.read_bytes()
    assert cli.main([str(TINY), "--out", str(tiny_table), "--no-progress"]) == 0
    assert "nothing to compute" in capsys.readouterr().out
    assert tiny_table.read_bytes() == before


def test_failed_initialisation_then_reuse(tmp_path, scheduler):
    """A point whose initialisation fails (rotor outside the clearance) on a one-worker cluster:
    recorded with the error, and the same FMU pair, reset, computes the points after it."""
    p = _study(tmp_path, f"""
        [study]
        stop_time = 0.05
        output = "{(tmp_path / 'init.csv').as_posix()}"
        [plant.initial_x]
        values = [0.0, 1e-3, 0.0001]
    """)
    s = spec.load_study(p)
    summary = engine.run_study(s, scheduler=scheduler, progress=False, log=lambda *a: None)
    assert summary["computed"] == 3 and summary["failed"] == 1
    rows = {float(r["plant.initial_x"]): r for r in table.read_table(s.output)}
    assert rows[1e-3]["status"] == "error"
    assert "ExitInitializationMode" in rows[1e-3]["error"] and "clearance" in rows[1e-3]["error"]
    assert rows[0.0]["status"] == "ok" and rows[1e-4]["status"] == "ok"
    assert len({r["worker"] for r in rows.values()}) == 1


def test_a_point_stopped_at_the_work_bound_is_a_failed_row(tmp_path, scheduler):
    """The full-rub corner of the light race (friction 0.8, 100 um unbalance) with every step
    explicit (implicit_slip false) needs a few hundred integrator steps in its costliest 0.1 ms
    communication step: with max_steps_per_communication_step 50 RotorTdb stops it with
    fmi2Error. The point is a row
    with status error and the plant's message (where, which step size, what limits the step);
    the points after it, on the same reset FMU pair, are computed."""
    p = _study(tmp_path, f"""
        [study]
        stop_time = 0.1
        output = "{(tmp_path / 'bound.csv').as_posix()}"
        [plant.friction_coefficient]
        values = [0.8]
        [plant.unbalance]
        values = [1e-4]
        [plant.implicit_slip]
        values = [false]
        [plant.max_steps_per_communication_step]
        values = [200000, 50, 100000]
    """)
    s = spec.load_study(p)
    summary = engine.run_study(s, scheduler=scheduler, progress=False, log=lambda *a: None)
    assert summary["computed"] == 3 and summary["failed"] == 1
    rows = {int(float(r["plant.max_steps_per_communication_step"])): r for r in table.read_table(s.output)}
    stopped = rows[50]
    assert stopped["status"] == "error"
    for part in ("DoStep", "max_steps_per_communication_step = 50", "stopped at t = ",
                 "the step size is down to", "limits it", "look at"):
        assert part in stopped["error"], (part, stopped["error"])
    assert rows[200000]["status"] == "ok" and rows[100000]["status"] == "ok"
    assert len({r["worker"] for r in rows.values()}) == 1


def test_interrupt_then_resume(tmp_path, scheduler):
    """Ctrl-C part way: the finished rows stay; a cut-short last line is dropped; the re-run
    computes exactly the missing points and leaves the finished rows as they were."""
    out = tmp_path / "resume.csv"
    p = _study(tmp_path, f"""
        [study]
        stop_time = 0.5
        output = "{out.as_posix()}"
        [plant.unbalance]
        min = 1e-6
        max = 1e-5
        points = 40
        [plant.friction_coefficient]
        values = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    """)
    # Enough points that the native master is still running when the interrupt comes (a point
    # costs it about 10 ms here).
    n = 240
    # The study gets Ctrl-C's default handling even when this test runs where SIGINT is ignored
    # (a background job of a non-interactive shell), which its children would inherit.
    proc = subprocess.Popen([sys.executable, str(ROOT / "scripts" / "sweep.py"), str(p), "--workers", "1",
                             "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_text().count("\n") >= 4:  # the header and three points
            break
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "resume" in err
    first = out.read_bytes()
    done = len(table.read_table(out))
    assert 3 <= done < n, f"interrupted part way: {done} of {n} points done"
    with out.open("ab") as f:
        f.write(b"0123456789abcdef,7,5e-06,0.2,1,0.0")  # a row cut short by a crash
    s = spec.load_study(p)
    lines = []
    summary = engine.run_study(s, scheduler=scheduler, progress=False, log=lines.append)
    assert any("dropped an unfinished last line" in line for line in lines)
    assert summary["already_done"] == done and summary["computed"] == n - done
    data = out.read_bytes()
    assert data.startswith(first), "finished rows are never rewritten"
    rows = table.read_table(out)
    assert len(rows) == n and len({r["point_id"] for r in rows}) == n
    assert {r["point_id"] for r in rows} == {t["point_id"] for t in spec.tasks(s)}
    assert all(r["status"] == "ok" for r in rows)


def test_other_table_is_refused(tmp_path, tiny_table):
    p = _study(tmp_path, """
        [plant.clearance]
        values = [2e-4]
    """)
    with pytest.raises(SystemExit, match="other columns"):
        engine.run_study(spec.load_study(p, tiny_table), workers=1, progress=False)


# --- plots -------------------------------------------------------------------------------------


def test_maps_from_the_table(tiny_table, tmp_path, capsys):
    assert maps.main([str(TINY), "--table", str(tiny_table), "--out-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "6 points of 6, 4 ok, 2 failed" in out and "bouncing 2, pendulum 2" in out
    assert "plant validity: kept at every point" in out
    for kind in ("regimes", "accuracy", "latency", "confusion"):
        f = tmp_path / f"ci_tiny_{kind}.png"
        assert f.stat().st_size > 5000, f
