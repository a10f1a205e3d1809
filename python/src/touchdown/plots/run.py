"""The four figures of one coupled run (touchdown.demo): orbit, displacements, spectra and the
identified class against the truth."""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..cosim import Result
from ..scoring import CLASS_NAMES
from . import save


def plot(res: Result, out: Path, title: str):
    c = res.columns
    t = c["time"]
    cl = res.clearance
    um = 1e6

    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    a = np.linspace(0, 2 * np.pi, 361)
    ax.plot(cl * um * np.cos(a), cl * um * np.sin(a), "k--", lw=0.8, label="clearance")
    ax.plot(c["x"] * um, c["y"] * um, lw=0.4, label="rotor centre (sensor)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [µm]")
    ax.set_ylabel("y [µm]")
    ax.set_title(f"{title}: orbit")
    ax.legend(loc="upper right", fontsize=8)
    save(fig, out / "orbit.png", 120)

    fig, ax = plt.subplots(figsize=(8, 3.2))
    ax.plot(t, c["x"] * um, lw=0.5, label="x")
    ax.plot(t, c["y"] * um, lw=0.5, label="y")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("displacement [µm]")
    ax.set_title(f"{title}: displacements")
    ax.legend(fontsize=8)
    save(fig, out / "x_t.png", 120)

    # Spectrum of x over the second half of the run (Hann taper), and the full spectrum of x + iy.
    half = t >= t[-1] / 2
    x = c["x"][half] - c["x"][half].mean()
    z = (c["x"][half] + 1j * c["y"][half])
    z = z - z.mean()
    w = np.hanning(len(x))
    fs = 1.0 / res.step
    fx = np.fft.rfftfreq(len(x), 1 / fs)
    X = np.abs(np.fft.rfft(x * w)) * 2 / w.sum()
    fz = np.fft.fftshift(np.fft.fftfreq(len(z), 1 / fs))
    Z = np.abs(np.fft.fftshift(np.fft.fft(z * w))) / w.sum()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5))
    a1.semilogy(fx, X * um + 1e-12, lw=0.7)
    a1.set_xlim(0, min(fs / 2, 1500))
    a1.set_xlabel("f [Hz]")
    a1.set_ylabel("|X| [µm]")
    a1.set_title(f"{title}: spectrum of x (second half of the run)")
    a2.semilogy(fz, Z * um + 1e-12, lw=0.7, color="C1")
    a2.set_xlim(-1500, 1500)
    a2.set_xlabel("f [Hz] (negative: backward whirl)")
    a2.set_ylabel("|Z| [µm]")
    a2.set_title("full spectrum of x + i·y")
    save(fig, out / "spectrum.png", 120)

    fig, ax = plt.subplots(figsize=(8, 3))
    ax.step(t, c["orbit_truth"], where="post", lw=2.5, alpha=0.5, label="orbit_truth (plant)")
    ax.step(t, c["orbit_class"], where="post", lw=1.2, label="orbit_class (identifier)")
    ax.set_yticks([0, 1, 2, 3], [CLASS_NAMES[k] for k in range(4)])
    ax.set_xlabel("t [s]")
    ax.set_title(f"{title}: identified orbit response")
    ax.legend(fontsize=8, loc="lower right")
    save(fig, out / "classes.png", 120)
