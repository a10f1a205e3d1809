"""Reference NumPy implementations of the OrbitIdentifier algorithm (crate `orbit-id`).

Two forms of the same algorithm as `orbit_id::Detector`, written for the benchmarks in
`scripts/bench` (and usable as a readable reference of the method):

* `run_vectorised(x, y, settings)`: the fastest NumPy form. Window sums for every hop come
  from cumulative sums over the whole record; then a Python loop over the hops with one
  `numpy.fft.fft` of the tapered, mean-removed window of `z = x + i·y` per hop (the spectrum
  of `x` follows from it, as in the Rust code) and the decision.
* `StreamingDetector`: a controller-style per-sample port, `push(x, y)` per sample: a ring
  buffer, O(1) running sums, and the same analysis (one FFT) every `hop` samples.

Both call the same `_analyse` and follow the Rust code step by step: Hann taper
`sin²(π(i + ½)/L)`, FFT size the next power of two, DC main lobe `kmin = ceil(2N/L)` excluded,
iterated clipped-mean noise floor on every second bin, parabolic peak interpolation on the
log power, Rice-corrected mean radius, the four-cue full-rub vote, the shortfall test and the
debounce. The benchmark checks that they give the Rust detector's decisions on the same
signal (touchdown.bench.identifier), and tests/python/test_reference.py that they give the
OrbitIdentifier FMU's (with `bore_estimation` = false) on a coupled run.

Classes: 0 no touchdown, 1 combined rub and bouncing, 2 pendulum vibration, 3 full rub.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

STANDARD_GRAVITY = 9.80665
WINDOW_PENDULUM_PERIODS = 3.0
SPLIT_OVER_PENDULUM = 2.0
LINE_FALSE_ALARM = 1e-3
MAX_ABS_RATIO = 1e6

RADIUS_MARGIN_WIDTH = 0.02
SHAPE_VOTE_WIDTH = 0.1
FREQ_VOTE_GAIN = 1.5
PLANAR_VOTE = -0.9
DIRECTIONAL = 1.0 / 3.0
FRAC_1_SQRT_2PI = 0.3989422804014327

NONE, BOUNCING, PENDULUM, FULL_RUB = 0, 1, 2, 3


@dataclass
class Settings:
    clearance: float
    sample_rate: float
    pendulum_frequency: float
    window_len: int
    hop: int
    no_touchdown_ratio: float = 0.5
    contact_ratio: float = 0.96
    shortfall_ratio: float = 0.01
    split_frequency: float = 0.0
    amplitude_split: float = math.sqrt(0.75)
    centroid_split: float = 0.236
    peak_threshold: float = 0.0
    min_line_amplitude: float = 0.0
    hysteresis: int = 2

    @staticmethod
    def derived(clearance: float, sample_rate: float, window_len: int | None = None,
                pendulum_frequency: float | None = None) -> "Settings":
        """The defaults of `Settings::derived` (`derived_with_pendulum` for a known pendulum
        frequency, and `with_window_len` when a window is given)."""
        fp = pendulum_frequency or math.sqrt(STANDARD_GRAVITY / clearance) / (2 * math.pi)
        if window_len is None:
            window_len = min(max(int(math.ceil(WINDOW_PENDULUM_PERIODS * sample_rate / fp)), 32), 1 << 20)
        n = fft_len(window_len)
        return Settings(
            clearance=clearance,
            sample_rate=sample_rate,
            pendulum_frequency=fp,
            window_len=window_len,
            hop=max(window_len // 6, 1),
            split_frequency=SPLIT_OVER_PENDULUM * fp,
            peak_threshold=math.log(n / LINE_FALSE_ALARM),
            min_line_amplitude=1e-3 * clearance,
        )

    @staticmethod
    def from_parameters(p: dict) -> "Settings":
        """The settings OrbitIdentifier derives from its FMU parameters (`settings_from` in
        src/lib.rs): the derived defaults for `clearance` and `sample_rate`, each replaced where
        its parameter is not 0 ("0 derives"). The port has the Hann taper only, and measures
        against the clearance and the sensor zero (as `bore_estimation` = false)."""
        if p.get("taper", 1) != 1:
            raise ValueError(f"taper = {p['taper']}: the port implements the Hann taper (1) only")
        s = Settings.derived(float(p["clearance"]), float(p["sample_rate"]), int(p.get("window_len", 0)) or None,
                             float(p.get("pendulum_frequency", 0.0)) or None)
        if p.get("hop", 0) > 0:
            s.hop = int(p["hop"])
        for name in ("no_touchdown_ratio", "contact_ratio", "shortfall_ratio", "amplitude_split",
                     "centroid_split", "hysteresis"):
            if name in p:
                setattr(s, name, type(getattr(s, name))(p[name]))
        for name in ("split_frequency", "peak_threshold", "min_line_amplitude"):
            if float(p.get(name, 0.0)) > 0.0:
                setattr(s, name, float(p[name]))
        return s

    @property
    def window_seconds(self) -> float:
        """The analysis window [s]."""
        return self.window_len / self.sample_rate


def fft_len(window_len: int) -> int:
    return 1 << (window_len - 1).bit_length()


def hann(window_len: int) -> np.ndarray:
    return np.sin(np.pi * (np.arange(window_len) + 0.5) / window_len) ** 2


@dataclass
class Decision:
    analysis: int  # index (0-based) of the sample that completed the analysed window
    cls: int
    raw: int
    paper: int
    rho: float
    fx: float
    fz: float
    score: float


class _Engine:
    """What the settings determine: taper, its sums, bin limits."""

    def __init__(self, s: Settings):
        self.s = s
        self.l = s.window_len
        self.n = fft_len(self.l)
        self.w = hann(self.l)
        self.w_sum = float(self.w.sum())
        self.w_sq_sum = float((self.w * self.w).sum())
        self.kmin = min(max(-(-2 * self.n // self.l), 1), self.n // 2 - 1)
        half = self.n // 2
        k = np.arange(1, half + 1)
        self.k = k
        self.nk = self.n - k
        kk = np.arange(self.kmin, half + 1)
        # Candidates of the z peak in the order the Rust loop visits them: k, N − k, k + 1, …
        self.z_candidates = np.stack([kk, self.n - kk], axis=1).ravel()
        # Debounce and decision state.
        self.cls = NONE
        self.candidate = NONE
        self.streak = 0
        self.analyses = 0


def noise_floor(p: np.ndarray) -> float:
    """Iterated clipped mean of the periodogram (every second bin), as `noise_floor` in Rust."""
    t = 4.0
    kappa = (1.0 - (1.0 + t) * math.exp(-t)) / (1.0 - math.exp(-t))
    q = p[::2]
    length = len(q)
    if length == 0:
        return 0.0
    per = -(-length // 8)
    mu = math.inf
    total = 0.0
    for start in range(0, length, per):
        block = q[start:start + per]
        s = float(block.sum())
        total += s
        mu = min(mu, s / len(block))
    if math.isnan(mu) or mu <= 0.0:
        mu = total / length
    for _ in range(3):
        keep = q <= t * mu
        cnt = int(np.count_nonzero(keep))
        if cnt == 0:
            break
        nxt = float(q[keep].sum()) / cnt / kappa
        settled = abs(mu - nxt) <= 1e-3 * mu
        mu = nxt
        if settled:
            break
    return mu


def _parabolic(left: float, mid: float, right: float) -> float:
    if left <= 0.0 or mid <= 0.0 or right <= 0.0:
        return 0.0
    a, b, c = math.log(left), math.log(mid), math.log(right)
    den = a - 2.0 * b + c
    if den >= 0.0:
        return 0.0
    return min(max(0.5 * (a - c) / den, -0.5), 0.5)


def _freq_vote(f: float, split: float) -> float:
    f = max(abs(f), 1e-9 * split)
    return math.tanh(FREQ_VOTE_GAIN * math.log2(f / split))


def _margin(d: float) -> float:
    return 0.5 + 0.5 * math.tanh(max(d, 0.0) / RADIUS_MARGIN_WIDTH)


def _paper_rule(rho: float, f: float, s: Settings) -> int:
    if math.isnan(rho) or rho < s.no_touchdown_ratio:
        return NONE
    if rho < s.contact_ratio:
        return BOUNCING
    return PENDULUM if abs(f) < s.split_frequency else FULL_RUB


def _analyse(en: _Engine, xw: np.ndarray, yw: np.ndarray, sums: tuple, index: int) -> Decision:
    """One analysis of the window `xw`, `yw` (oldest first) with its sums
    (Σx, Σy, Σx², Σy², Σr, Σ max(0, c − r)); updates the debounce."""
    s = en.s
    l, n, c = en.l, en.n, s.clearance
    sx, sy, sxx, syy, sr, sshort = sums
    mx, my = sx / l, sy / l
    buf = np.fft.fft(((xw - mx) + 1j * (yw - my)) * en.w, n)
    pz = buf.real ** 2 + buf.imag ** 2
    a = buf[en.k]
    b = buf[en.nk]
    px = np.empty(n // 2 + 1)
    px[0] = buf[0].real ** 2
    d = a + np.conj(b)
    px[1:] = 0.25 * (d.real ** 2 + d.imag ** 2)
    half = n // 2
    kmin = en.kmin
    kx = kmin + int(np.argmax(px[kmin:half]))
    kz = int(en.z_candidates[int(np.argmax(pz[en.z_candidates]))])
    floor_z = noise_floor(pz[kmin:n - kmin + 1])
    floor_x = 0.5 * floor_z
    sigma2 = floor_z / (2.0 * en.w_sq_sum)
    df = s.sample_rate / n
    thr = s.peak_threshold
    min_amp = s.min_line_amplitude

    px_peak = float(px[kx])
    fx = (kx + _parabolic(float(px[kx - 1]), px_peak, float(px[kx + 1]))) * df
    x_line = px_peak > thr * floor_x and 2.0 * math.sqrt(px_peak) / en.w_sum >= min_amp

    pz_peak = float(pz[kz])
    z_line = pz_peak > thr * floor_z and math.sqrt(pz_peak) / en.w_sum >= min_amp

    def around(k: int) -> float:
        return float(pz[k - 1] + pz[k] + pz[(k + 1) % n])

    p_here = around(kz)
    p_mirror = around(n - kz)
    direction = (p_here - p_mirror) / (p_here + p_mirror) if p_here + p_mirror > 0.0 else 0.0
    kz_signed = kz if kz <= n // 2 else kz - n
    fz = (kz_signed + _parabolic(float(pz[kz - 1]), pz_peak, float(pz[(kz + 1) % n]))) * df
    whirl = z_line and abs(direction) > DIRECTIONAL

    var_x = max(sxx / l - mx * mx, 0.0)
    mean_r = sr / l
    radius = 0.5 * (mean_r + math.sqrt(max(mean_r * mean_r - 2.0 * sigma2, 0.0)))
    rho = radius / c
    amp = math.sqrt(2.0 * max(var_x - sigma2, 0.0)) / c
    centroid = math.sqrt(mx * mx + my * my) / c
    shortfall = max(sshort / l - math.sqrt(sigma2) * FRAC_1_SQRT_2PI, 0.0) / c
    paper = _paper_rule(mean_r / c, fx, s)

    votes, count = 0.0, 0.0
    if x_line:
        votes += _freq_vote(fx, s.split_frequency)
        count += 1.0
    if z_line:
        votes += _freq_vote(fz, s.split_frequency) if whirl else PLANAR_VOTE
        count += 1.0
    votes += math.tanh((amp - s.amplitude_split) / SHAPE_VOTE_WIDTH)
    votes += math.tanh((s.centroid_split - centroid) / SHAPE_VOTE_WIDTH)
    score = votes / (count + 2.0)
    short_d = (shortfall - s.shortfall_ratio) * (RADIUS_MARGIN_WIDTH / (0.5 * s.shortfall_ratio))
    if rho < s.no_touchdown_ratio:
        raw, score = NONE, 0.0
    elif rho < s.contact_ratio:
        raw, score = BOUNCING, 0.0
    elif score > 0.0:
        raw = FULL_RUB
    elif short_d > 0.0:
        raw = BOUNCING
    else:
        raw = PENDULUM

    # Debounce (the first analysis sets the class).
    if en.analyses == 0:
        en.cls = raw
    elif raw == en.cls:
        en.candidate, en.streak = raw, 0
    else:
        if raw == en.candidate:
            en.streak += 1
        else:
            en.candidate, en.streak = raw, 1
        if en.streak >= s.hysteresis:
            en.streak = 0
            en.cls = raw
    en.analyses += 1
    return Decision(index, en.cls, raw, paper, rho, fx if x_line else 0.0, fz if whirl else 0.0, score)


def run_vectorised(x: np.ndarray, y: np.ndarray, s: Settings) -> list[Decision]:
    """All analyses of a record: cumulative sums for the window sums, one FFT per hop."""
    en = _Engine(s)
    l, c = s.window_len, s.clearance
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    r = np.hypot(x, y)
    cums = [np.concatenate(([0.0], np.cumsum(v))) for v in (x, y, x * x, y * y, r, np.maximum(c - r, 0.0))]
    out = []
    for end in range(l - 1, len(x), s.hop):
        lo, hi = end + 1 - l, end + 1
        sums = tuple(float(cs[hi] - cs[lo]) for cs in cums)
        out.append(_analyse(en, x[lo:hi], y[lo:hi], sums, end))
    return out


class StreamingDetector:
    """Per-sample port: ring buffer, running sums, one FFT per hop (as a controller would)."""

    def __init__(self, s: Settings):
        self.s = s
        self.en = _Engine(s)
        l = s.window_len
        self.xs = np.zeros(l)
        self.ys = np.zeros(l)
        self.head = 0
        self.filled = 0
        self.since = 0
        self.count = 0
        self.sx = self.sy = self.sxx = self.syy = self.sr = self.ss = 0.0
        # Sums since the last re-anchoring (exact window sums every window_len samples).
        self.fx = self.fy = self.fxx = self.fyy = self.fr = self.fs = 0.0
        self.fresh = 0
        self.lim = MAX_ABS_RATIO * s.clearance
        self.c = s.clearance
        self.decision: Decision | None = None

    def push(self, x: float, y: float) -> bool:
        """One sample; returns True when an analysis ran."""
        if not (abs(x) <= self.lim and abs(y) <= self.lim):
            return False
        l = self.s.window_len
        h = self.head
        c = self.c
        if self.filled == l:
            ox = float(self.xs[h])
            oy = float(self.ys[h])
            orr = math.sqrt(ox * ox + oy * oy)
            self.sx -= ox
            self.sy -= oy
            self.sxx -= ox * ox
            self.syy -= oy * oy
            self.sr -= orr
            self.ss -= max(c - orr, 0.0)
        else:
            self.filled += 1
        self.xs[h] = x
        self.ys[h] = y
        x2, y2 = x * x, y * y
        r = math.sqrt(x2 + y2)
        short = max(c - r, 0.0)
        self.sx += x
        self.sy += y
        self.sxx += x2
        self.syy += y2
        self.sr += r
        self.ss += short
        self.fx += x
        self.fy += y
        self.fxx += x2
        self.fyy += y2
        self.fr += r
        self.fs += short
        self.fresh += 1
        if self.fresh == l:
            self.sx, self.sy, self.sxx, self.syy, self.sr, self.ss = (
                self.fx, self.fy, self.fxx, self.fyy, self.fr, self.fs)
            self.fx = self.fy = self.fxx = self.fyy = self.fr = self.fs = 0.0
            self.fresh = 0
        self.head = 0 if h + 1 == l else h + 1
        self.since += 1
        index = self.count
        self.count += 1
        if self.filled == l and (self.since >= self.s.hop or self.en.analyses == 0):
            self.since = 0
            hd = self.head
            xw = np.concatenate((self.xs[hd:], self.xs[:hd]))
            yw = np.concatenate((self.ys[hd:], self.ys[:hd]))
            sums = (self.sx, self.sy, self.sxx, self.syy, self.sr, self.ss)
            self.decision = _analyse(self.en, xw, yw, sums, index)
            return True
        return False


def run_streaming(x: np.ndarray, y: np.ndarray, s: Settings) -> list[Decision]:
    det = StreamingDetector(s)
    out = []
    push = det.push
    for xi, yi in zip(x.tolist(), y.tolist()):
        if push(xi, yi):
            out.append(det.decision)
    return out
