"""Run the RotorTdb reference scenarios and plot them.

For every scenario in scenarios/index.json this runs the plant through the example binary
(`cargo run --release -p rotor-dynamics --example scenario -- <name> <out.csv> <dt>`),
then writes docs/scenarios/<name>.png (orbit with the clearance circle, x(t), the amplitude
spectrum of x over each expected span, orbit_truth(t)) and docs/scenarios.md (description,
parameters, expected timeline, what the plant produced, its extremes and, for a scenario that
leaves the plant's validity, which range, when, by how much and why).

Usage (from anywhere):
    scripts/plot_scenarios.py [--dt 1e-4] [--keep-csv DIR]
"""

import argparse
import json
import pathlib
import subprocess
import tempfile

import matplotlib.pyplot as plt
import numpy as np

from ..fmu import parameters
from ..paths import ROOT
from ..scoring import CLASS_NAMES as NAMES
from . import save


def run_scenario(name, out_csv, dt):
    cmd = ["cargo", "run", "--release", "-q", "-p", "rotor-dynamics", "--example",
           "scenario", "--", name, str(out_csv), repr(dt)]
    subprocess.run(cmd, cwd=ROOT, check=True)
    data = np.genfromtxt(out_csv, delimiter=",", names=True)
    return data


def run_summary(name):
    """The extremes of the scenario from the example's `--summary`: housing travel, measured
    radius and penetration over the worn clearance and the largest contact force [kN], each
    with its time, and the model_validity bits seen with the first time one was."""
    cmd = ["cargo", "run", "--release", "-q", "-p", "rotor-dynamics", "--example",
           "scenario", "--", "--summary", name]
    line = subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True,
                          text=True).stdout.strip().splitlines()[-1]
    f = line.split()
    pair = lambda i: (float(f[i]), float(f[i + 2]))  # noqa: E731 (value @ time)
    validity = (int(f[14]), float(f[16])) if len(f) > 15 else (0, None)
    return {"travel": pair(1), "radius": pair(4), "penetration": pair(7), "force": pair(10),
            "validity": validity}


def validity_note(sc, d, ex):
    """What leaves the plant's validity in a scenario, when and by how much, from its run `d`
    and extremes `ex`; None for a scenario valid throughout. Only the thermal range (bit 4)
    has an explanation here: a scenario beyond the Hertz range or on the housing's stop is
    refused, as the reference scenarios must keep their mechanics inside the model."""
    code, first = ex["validity"]
    if not code:
        return None
    if code & 3:
        raise SystemExit(f"plot_scenarios: {sc['name']} leaves the mechanics' ranges "
                         f"(model_validity {code} from {first} s): re-parameterise it")
    p = dict(parameters(ROOT / "rotor-tdb" / "modelDescription.xml"))
    p.update(json.loads((ROOT / "scenarios" / sc["file"]).read_text()))
    c = p["clearance"] + p["clearance_wear"]
    limit = p["temperature_limit"]
    t, race, sleeve, w = d["t"], d["tdb_temperature"], d["rotor_temperature"], d["speed"]
    node = "race" if race.max() > limit else "rotor sleeve"
    temp = race if node == "race" else sleeve
    k_peak = int(np.argmax(temp))
    k_first = int(np.searchsorted(t, first - 1e-9))
    energy = lambda k: 0.5 * p["rotor_polar_inertia"] * w[k] ** 2  # noqa: E731 spin [J]
    if p["race_seized"]:
        seized, k_seize = "The race is seized from the drop", 0
    else:
        seized = f"The race seizes at {p['race_seize_time']} s"
        k_seize = int(np.searchsorted(t, p["race_seize_time"]))
    braked = energy(k_seize) - energy(-1)
    thermal = ("the friction's temperature factor and the thermal growth of the clearance that "
               "follow" if p["friction_temperature_coefficient"] else
               "the thermal growth of the clearance that follows")
    share = p["heat_partition"] if node == "race" else 1.0 - p["heat_partition"]
    capacity = p["race_heat_capacity"] if node == "race" else p["rotor_heat_capacity"]
    delta_v = (p["contact_load_limit"] / p["contact_stiffness"]) ** (1.0 / p["contact_exponent"])
    return " ".join([
        f"**Validity.** `model_validity` {code} (temperature) from {first} s: the {node} passes",
        f"`temperature_limit` ({limit:.2f} K, {limit - 273.15:.0f} °C) at {t[k_first]:.3f} s and",
        f"peaks at {temp[k_peak]:.0f} K ({temp[k_peak] - 273.15:.0f} °C, {temp[k_peak] - limit:.0f} K",
        f"above the limit) at {t[k_peak]:.3f} s; at the end it is at {temp[-1]:.0f} K.",
        f"{seized}, so from then on the dry friction of the whip brakes the rotor's spin from",
        f"{w[k_seize]:.0f} to {w[-1]:.0f} rad/s: {braked / 1e3:.1f} kJ of spin energy",
        f"(rotor_polar_inertia {p['rotor_polar_inertia']} kg·m²), a share {share} of whose heat goes",
        f"into a {node} node of {capacity} J/K, enough to heat it by {share * braked / capacity:.0f} K",
        f"without losses ({energy(k_first) / 1e3:.1f} kJ of spin are left when the limit is passed).",
        "That is physical: a touchdown bearing whose race seizes under a full rub is heated",
        "past its tempering temperature within a fraction of a second and is destroyed, which",
        "is what the plant reports. The mechanics stay inside their ranges throughout",
        f"(housing travel at most {ex['travel'][0]:.3f} c of the {p['support_travel'] / c:.3f} c",
        f"to its stop, penetration at most {ex['penetration'][0]:.3f} c of the Hertz range's",
        f"{delta_v / c:.3f} c). After {first} s the results are beyond the thermal model:",
        f"the temperatures above all, and {thermal} from them, are the linear model's",
        "extrapolation, not a prediction.",
    ])


def span_stats(d, t0, t1, clearance):
    m = (d["t"] >= t0) & (d["t"] <= t1)
    x, y = d["x"][m], d["y"][m]
    r = np.hypot(x, y)
    t = d["t"][m]
    dt = t[1] - t[0]
    xs = (x - x.mean()) * np.hanning(len(x))
    spec = np.abs(np.fft.rfft(xs)) * 2 / np.hanning(len(x)).sum()
    f = np.fft.rfftfreq(len(x), dt)
    k = 1 + np.argmax(spec[1:])
    # Full spectrum of x + i y: sign of the dominant whirl frequency.
    z = (x - x.mean()) + 1j * (y - y.mean())
    zs = np.fft.fftshift(np.fft.fft(z * np.hanning(len(z))))
    fz = np.fft.fftshift(np.fft.fftfreq(len(z), dt))
    kz = np.argmax(np.abs(zs))
    return {
        "mean_r_over_c": float(r.mean() / clearance),
        "x_amplitude_over_c": float(0.5 * (x.max() - x.min()) / clearance),
        "dominant_x_hz": float(f[k]),
        "dominant_whirl_hz": float(fz[kz]),
        "duty": float(d["in_contact"][m].mean()),
        "truth": {c: float(np.mean(d["orbit_truth"][m] == c)) for c in range(4)},
        "spectrum": (f, spec),
    }


def plot(sc, d, stats, png):
    c = sc["identifier_clearance"]
    um = 1e6
    fig, ax = plt.subplots(2, 2, figsize=(11, 8.5))
    a = ax[0, 0]
    th = np.linspace(0, 2 * np.pi, 400)
    a.plot(c * um * np.cos(th), c * um * np.sin(th), "k--", lw=1, label="clearance c")
    a.plot(d["x"] * um, d["y"] * um, lw=0.4, color="tab:blue", label="rotor centre")
    a.set_aspect("equal")
    extent = max(np.abs(d["x"]).max(), np.abs(d["y"]).max())
    clipped = extent > 2.0 * c
    lim = 1.05 * min(max(c, extent), 2.0 * c) * um
    a.set_xlim(-lim, lim)
    a.set_ylim(-lim, lim)
    a.set_xlabel("x [µm]")
    a.set_ylabel("y [µm] (up)")
    a.set_title("orbit" + (f" (axes clipped at 2 c; peak {extent / c:.1f} c)" if clipped else ""))
    a.legend(loc="upper right", fontsize=8)

    a = ax[0, 1]
    a.plot(d["t"], d["x"] * um, lw=0.5)
    a.axhline(c * um, color="k", ls="--", lw=0.8)
    a.axhline(-c * um, color="k", ls="--", lw=0.8)
    if clipped:
        a.set_ylim(-2.1 * c * um, 2.1 * c * um)
    a.set_xlabel("t [s]")
    a.set_ylabel("x [µm]")
    a.set_title("horizontal displacement x(t)" + (" (clipped at 2 c)" if clipped else ""))

    a = ax[1, 0]
    for (span, st) in stats:
        f, s = st["spectrum"]
        a.semilogy(f, s * um + 1e-6, lw=0.7,
                   label=f"{span['from']}–{span['to']} s: peak {st['dominant_x_hz']:.0f} Hz")
    a.set_xlim(0, 1000)
    a.set_xlabel("frequency [Hz]")
    a.set_ylabel("|X| [µm]")
    a.set_title("amplitude spectrum of x over each expected span")
    a.legend(fontsize=8)

    a = ax[1, 1]
    a.step(d["t"], d["orbit_truth"], where="post", lw=1.2)
    a.plot(d["t"], d["contact_duty"] * 3, lw=0.6, color="tab:gray", alpha=0.7,
           label="contact duty × 3")
    for span in sc["expected"]:
        a.axvspan(span["from"], span["to"], color="tab:green", alpha=0.12)
        a.text(0.5 * (span["from"] + span["to"]), span["code"] + 0.15, "expected",
               ha="center", fontsize=8, color="tab:green")
    a.set_yticks([0, 1, 2, 3])
    a.set_yticklabels([NAMES[k] for k in range(4)])
    a.set_ylim(-0.3, 3.5)
    a.set_xlabel("t [s]")
    a.set_title("orbit_truth(t) (trailing 0.1 s window)")
    a.legend(loc="lower right", fontsize=8)
    fig.suptitle(f"{sc['name']}: {', '.join(s['response'] for s in sc['expected'])}")
    save(fig, png, 90)


def markdown(index, results):
    out = ["# RotorTdb reference scenarios", "",
           "Generated by `scripts/plot_scenarios.py` (do not edit by hand): it runs each scenario",
           "with `cargo run --release -p rotor-dynamics --example scenario -- <name> <out.csv> <dt>`",
           "and plots the sensor displacements. The parameter files are in `scenarios/`",
           "(flat JSON objects of plant parameters, SI units, usable directly as fmpy",
           "`start_values`; keys not given take the reference machine's defaults, see",
           "`PlantParams` in `crates/rotor-dynamics/src/params.rs`).", "",
           index["about"], "",
           "Orbit truth rule (from the plant's contact physics, never from spectra): over a",
           "trailing 0.1 s window, no contact → none; contact duty < 0.9 → bouncing; otherwise",
           "full rub if the contact angle spans at least one full turn, else pendulum.", "",
           "Measured columns: mean radius of the sensor position over the clearance, half the",
           "peak-to-peak x over c, dominant frequency of x (Hann-windowed FFT), dominant",
           "frequency of the full spectrum of x + i y (negative: backward whirl), contact duty",
           "(share of samples in contact) and the share of samples whose orbit_truth equals",
           "the expected response.", "",
           "Extremes (sampled at every 0.1 ms point by the example's `--summary`): the housing's",
           "travel on its support, the measured rotor radius and the contact penetration, each",
           "over the worn clearance c, and the largest contact force, with their times;",
           "`model_validity` is the set of reasons the plant's laws did not hold at some point",
           "(1 Hertz range, 2 housing at its stop, 4 temperature above `temperature_limit`;",
           "docs/model.md, section Validity), with the first time one did.", "",
           "Where a scenario leaves the ranges, its section says which, when, by how much and",
           "why (a paragraph **Validity**): both dry-whip scenarios brake the rotor's spin with",
           "a seized race and heat it beyond `temperature_limit`, as a real touchdown bearing",
           "would be; the mechanics of every scenario stay inside their ranges.", ""]
    for sc, params, stats, ex, note in results:
        out += [f"## {sc['name']} ({sc['purpose']})", "", sc["description"], "",
                f"![{sc['name']}](scenarios/{sc['name']}.png)", "",
                f"Stop time {sc['stop_time']} s; identifier clearance {sc['identifier_clearance']} m.",
                "", "Parameters (`scenarios/" + sc["file"] + "`):", "", "| parameter | value |",
                "| --- | --- |"]
        out += [f"| `{k}` | {v} |" for k, v in params.items()]
        out += ["", "| span [s] | expected | mean r/c | x amplitude/c | dominant x [Hz] | "
                "whirl [Hz] | duty | truth = expected |",
                "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for span, st in stats:
            out.append(
                f"| {span['from']}–{span['to']} | {span['response']} | {st['mean_r_over_c']:.3f} | "
                f"{st['x_amplitude_over_c']:.2f} | {st['dominant_x_hz']:.1f} | "
                f"{st['dominant_whirl_hz']:.1f} | {st['duty']:.2f} | "
                f"{100 * st['truth'][span['code']]:.0f} % |")
        code, first = ex["validity"]
        seen = f"{code} from {first} s" if code else "0 throughout"
        out += ["", "| housing travel/c | radius/c | penetration/c | force [kN] | "
                "model_validity |", "| --- | --- | --- | --- | --- |",
                f"| {ex['travel'][0]:.3f} at {ex['travel'][1]} s | {ex['radius'][0]:.3f} at "
                f"{ex['radius'][1]} s | {ex['penetration'][0]:.3f} at {ex['penetration'][1]} s | "
                f"{ex['force'][0]:.2f} at {ex['force'][1]} s | {seen} |"]
        if note:
            out += ["", note]
        out.append("")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dt", type=float, default=1e-4, help="sample interval [s]")
    ap.add_argument("--keep-csv", type=pathlib.Path, help="also keep the CSV files here")
    args = ap.parse_args(argv)
    index = json.loads((ROOT / "scenarios" / "index.json").read_text())
    outdir = ROOT / "docs" / "scenarios"
    outdir.mkdir(parents=True, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for sc in index["scenarios"]:
            csv = (args.keep_csv or pathlib.Path(tmp)) / f"{sc['name']}.csv"
            csv.parent.mkdir(parents=True, exist_ok=True)
            d = run_scenario(sc["name"], csv, args.dt)
            params = json.loads((ROOT / "scenarios" / sc["file"]).read_text())
            stats = [(span, span_stats(d, span["from"], span["to"], sc["identifier_clearance"]))
                     for span in sc["expected"]]
            plot(sc, d, stats, outdir / f"{sc['name']}.png")
            ex = run_summary(sc["name"])
            results.append((sc, params, stats, ex, validity_note(sc, d, ex)))
            for span, st in stats:
                print(f"{sc['name']:30s} {span['from']:.2f}-{span['to']:.2f} s "
                      f"expected {span['response']:9s} r/c {st['mean_r_over_c']:.3f} "
                      f"xamp/c {st['x_amplitude_over_c']:.2f} fx {st['dominant_x_hz']:7.1f} Hz "
                      f"whirl {st['dominant_whirl_hz']:8.1f} Hz duty {st['duty']:.2f} "
                      f"truth {100 * st['truth'][span['code']]:.0f} %")
    (ROOT / "docs" / "scenarios.md").write_text(markdown(index, results) + "\n")
    return 0
