"""Reference SciPy implementation of the RotorTdb plant equations (crate `rotor-dynamics`).

The same 13 states and the same right-hand side as `crates/rotor-dynamics/src/model.rs`,
integrated with `scipy.integrate.solve_ivp`, for the benchmarks in `scripts/bench` and as an
independent cross-check of the Rust plant (tests/python/test_reference.py runs it against the
RotorTdb FMU):

* rotor: journal centre `(x, y)`, angle `θ`, their rates; the exact coupled 3×3 mass matrix
  `[[m, 0, −m e sin θ], [0, m, m e cos θ], [−m e sin θ, m e cos θ, m e² + J_c]]` solved in
  closed form at every evaluation (no term dropped);
* contact between the journal and the inner race (race centre = housing position): Hertz
  `K δ^n` with Hunt–Crossley damping `(1 + ζ δ̇/v_ref)`, `ζ` calibrated so that an impact
  rebounds with the restitution `c_r` (the same non-dimensional RK4 calibration as the Rust
  `calibrate_damping`), `v_ref = max(δ̇₀, v_eq(δ))`, force clamped at 0; Stribeck friction
  `μ(v) tanh(v_slip/v₀)` with the temperature factor; slip `(v − v_h)·t + θ̇ r − ω_i (r + c_eff)`;
* inner race `J_i ω̇_i = F_t R_i − c_d ω_i − μ_b F_n d_m/2 tanh(ω_i R_i/v₀)`, locked while seized;
* housing on its support `m_h p̈_h = F_n n + F_t t − k_s p_h − c_s ṗ_h`;
* two thermal nodes and the thermal shrink of the clearance (never below 5 % of it).

The one discrete memory of the Rust plant, the impact velocity `δ̇₀` of the damping law, is
taken here at the exact contact onset: a terminal event stops `solve_ivp` where the
penetration crosses zero upwards, `δ̇₀ = max(δ̇, min_impact_velocity)` is recorded and the
integration restarts; in contact, a second terminal event finds the loss of contact. The
race seizure at `race_seize_time` ends a segment as well. The Rust integrator instead takes
`δ̇₀` at the start of the step on which the contact begins and limits that step (its own
Dormand–Prince 5(4) with a max-norm error test; SciPy's RK45 is the same pair with an RMS
norm), so the two agree closely over the first impacts and diverge later, as any two
integrations of this chaotic system do.

Parameters: the start values of `rotor-tdb/modelDescription.xml` (the FMU's defaults)
updated with a scenario's JSON file; tolerances `rel_tol`, and per component the absolute
tolerances the Rust plant derives from `abs_tol` (`abs_tolerances` in `integrator.rs`).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from ..fmu import parameters
from ..paths import ROOT
from ..scenarios import load_scenario

MODEL_DESCRIPTION = ROOT / "rotor-tdb" / "modelDescription.xml"
MIN_CLEARANCE_FRACTION = 0.05
(IX, IY, ITH, IVX, IVY, IW, IXH, IYH, IVXH, IVYH, IWI, ITI, ITR) = range(13)


def default_params(source: Path = MODEL_DESCRIPTION) -> dict:
    """Start values of the RotorTdb parameters, from its modelDescription.xml (or an FMU)."""
    return dict(parameters(source))


def scenario_params(name: str, source: Path = MODEL_DESCRIPTION) -> dict:
    """The parameters of a reference scenario: the defaults updated with its start values."""
    p = default_params(source)
    p.update(load_scenario(name)[0])
    return p


def _hc_restitution(zeta: float, n: float) -> float:
    def f(u, v):
        return -(max(u, 0.0) ** n) * max(1.0 + zeta * v, 0.0)

    h = 5e-3
    u, v = 0.0, 1.0
    for _ in range(40_000):
        k1u, k1v = v, f(u, v)
        k2u, k2v = v + 0.5 * h * k1v, f(u + 0.5 * h * k1u, v + 0.5 * h * k1v)
        k3u, k3v = v + 0.5 * h * k2v, f(u + 0.5 * h * k2u, v + 0.5 * h * k2v)
        k4u, k4v = v + h * k3v, f(u + h * k3u, v + h * k3v)
        un = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u)
        vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if un <= 0.0 and vn < 0.0:
            s = u / (u - un)
            return -(v + s * (vn - v))
        u, v = un, vn
    return 0.0


def calibrate_damping(c_r: float, n: float) -> float:
    """Hunt–Crossley factor ζ giving restitution c_r (bisection, as the Rust code)."""
    if c_r >= 1.0:
        return 0.0
    lo, hi = 0.0, 1.0
    while _hc_restitution(hi, n) > c_r and hi < 1e3:
        hi *= 2.0
    for _ in range(34):
        mid = 0.5 * (lo + hi)
        if _hc_restitution(mid, n) > c_r:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


class Model:
    def __init__(self, p: dict):
        self.p = p
        self.m = p["rotor_mass"]
        self.jc = p["rotor_polar_inertia"]
        self.r = p["journal_radius"]
        self.c = p["clearance"]
        self.e = p["unbalance"]
        self.g = p["gravity"]
        self.constant_speed = bool(p["constant_speed"])
        self.rotor_drag = p["rotor_drag_coefficient"]
        self.k = p["contact_stiffness"]
        self.n = p["contact_exponent"]
        self.zeta = calibrate_damping(p["restitution"], self.n)
        self.evf = 2.0 / ((self.n + 1.0) * self.m)
        self.mu = p["friction_coefficient"]
        self.stribeck_extra = p["stribeck_ratio"] - 1.0
        self.vs = p["stribeck_velocity"]
        self.v0 = p["friction_regularization_velocity"]
        self.mu_t = p["friction_temperature_coefficient"]
        self.ji = p["race_inertia"]
        self.cd = p["race_viscous_drag"]
        self.mub_half_dm = p["race_load_drag_coefficient"] * 0.5 * p["race_pitch_diameter"]
        self.rigid = bool(p["rigid_support"])
        self.mh = p["tdb_mass"]
        self.ks = p["support_stiffness"]
        self.cs = p["support_damping"]
        self.t_amb = p["ambient_temperature"]
        self.ci = p["race_heat_capacity"]
        self.cr = p["rotor_heat_capacity"]
        self.beta = p["heat_partition"]
        self.gi = p["race_housing_conductance"] + p["race_convection_conductance"]
        self.gr = p["rotor_convection_conductance"]
        self.growth = bool(p["thermal_growth"])
        self.growth_r = p["rotor_expansion_coefficient"] * self.r
        self.growth_i = p["race_expansion_coefficient"] * p["race_wall_thickness"]
        self.v_min = p["min_impact_velocity"]
        # Discrete memory.
        self.impact_velocity = self.v_min
        self.race_locked = bool(p["race_seized"]) or p["race_seize_time"] == 0.0
        self.nfev = 0

    # -- as model.rs -------------------------------------------------------------------
    def series_stiffness(self) -> float:
        load = max(self.m * self.g, 1e-2 * self.k * self.c ** self.n)
        delta = (load / self.k) ** (1.0 / self.n)
        kc = self.n * self.k * delta ** (self.n - 1.0)
        return kc if self.rigid else 1.0 / (1.0 / kc + 1.0 / self.ks)

    def abs_tolerances(self) -> np.ndarray:
        wc = math.sqrt(self.series_stiffness() / self.m)
        a = self.p["abs_tol"]
        atol = np.zeros(13)
        atol[[IX, IY, IXH, IYH]] = a
        atol[[IVX, IVY, IVXH, IVYH]] = a * wc
        atol[ITH] = a / self.r
        atol[IW] = a * wc / self.r
        atol[IWI] = a * wc / self.r
        atol[ITI] = atol[ITR] = a * 1e6
        return atol

    def effective_clearance(self, ti: float, tr: float) -> float:
        if not self.growth:
            return self.c
        c = self.c - self.growth_r * (tr - self.t_amb) - self.growth_i * (ti - self.t_amb)
        return min(max(c, MIN_CLEARANCE_FRACTION * self.c), 2.0 * self.c)

    def penetration(self, t, y) -> float:
        rx, ry = y[IX] - y[IXH], y[IY] - y[IYH]
        return math.sqrt(rx * rx + ry * ry) - self.effective_clearance(y[ITI], y[ITR])

    def normal_velocity(self, y) -> float:
        rx, ry = y[IX] - y[IXH], y[IY] - y[IYH]
        d = math.sqrt(rx * rx + ry * ry)
        if d == 0.0:
            return 0.0
        return ((y[IVX] - y[IVXH]) * rx + (y[IVY] - y[IVYH]) * ry) / d

    def rhs(self, t, yv):
        self.nfev += 1
        (x, y, th, vx, vy, w, xh, yh, vxh, vyh, wi, ti, tr) = yv.tolist()
        rx, ry = x - xh, y - yh
        rvx, rvy = vx - vxh, vy - vyh
        c_eff = self.effective_clearance(ti, tr)
        dist = math.sqrt(rx * rx + ry * ry)
        nx, ny = 1.0, 0.0
        fn = ft = slip = race_drag = power = 0.0
        in_contact = False
        ri = self.r + c_eff
        if dist > 0.0:
            nx, ny = rx / dist, ry / dist
            vn = rvx * nx + rvy * ny
            slip = (-ny * rvx + nx * rvy) + w * self.r - wi * ri
            pen = dist - c_eff
            if pen > 0.0:
                in_contact = True
                elastic = self.k * pen ** self.n
                v_eq = math.sqrt(self.evf * elastic * pen)
                v_ref = max(self.impact_velocity, v_eq)
                fn = max(elastic * (1.0 + self.zeta * vn / v_ref), 0.0)
                mu = self.mu
                if self.stribeck_extra != 0.0:
                    q = slip / self.vs
                    mu *= 1.0 + self.stribeck_extra * math.exp(-q * q)
                if self.mu_t != 0.0:
                    mu *= max(1.0 + self.mu_t * (ti - self.t_amb), 0.0)
                ft = mu * fn * math.tanh(slip / self.v0)
                power = abs(ft * slip)
            if not self.race_locked:
                race_drag = self.cd * wi + self.mub_half_dm * fn * math.tanh(wi * ri / self.v0)
        if in_contact:
            fcx = -fn * nx + ft * ny
            fcy = -fn * ny - ft * nx
        else:
            fcx = fcy = 0.0
        st, ct = math.sin(th), math.cos(th)
        m, me = self.m, self.m * self.e
        q1 = fcx + me * ct * w * w
        q2 = fcy + me * st * w * w - m * self.g
        if self.constant_speed:
            ax, ay, aw = q1 / m, q2 / m, 0.0
        else:
            q3 = -ft * self.r - self.rotor_drag * w - me * self.g * ct
            # M = [[m, 0, -a], [0, m, b], [-a, b, J]], a = me sin θ, b = me cos θ:
            # exact solution by elimination (det = m (m J − a² − b²) = m² J_c).
            a, b, jj = me * st, me * ct, me * self.e + self.jc
            aw = (q3 + (a * q1 - b * q2) / m) / (jj - (a * a + b * b) / m)
            ax = (q1 + a * aw) / m
            ay = (q2 - b * aw) / m
        if self.rigid:
            dxh = dyh = dvxh = dvyh = 0.0
        else:
            dxh, dyh = vxh, vyh
            dvxh = (-fcx - self.ks * xh - self.cs * vxh) / self.mh
            dvyh = (-fcy - self.ks * yh - self.cs * vyh) / self.mh
        dwi = 0.0 if self.race_locked else (ft * ri - race_drag) / self.ji
        drag_loss = max(race_drag * wi, 0.0)
        dti = (self.beta * power + drag_loss - self.gi * (ti - self.t_amb)) / self.ci
        dtr = ((1.0 - self.beta) * power - self.gr * (tr - self.t_amb)) / self.cr
        return [vx, vy, w, ax, ay, aw, dxh, dyh, dvxh, dvyh, dwi, dti, dtr]

    def initial_state(self) -> np.ndarray:
        p = self.p
        y = np.zeros(13)
        y[IX], y[IY], y[ITH] = p["initial_x"], p["initial_y"], p["initial_rotor_angle"]
        y[IVX], y[IVY], y[IW] = p["initial_vx"], p["initial_vy"], p["initial_speed"]
        y[IWI] = 0.0 if self.race_locked else p["initial_race_speed"]
        y[ITI], y[ITR] = p["initial_race_temperature"], p["initial_rotor_temperature"]
        return y


def simulate(params: dict, t_end: float, t_eval: np.ndarray, method: str = "RK45") -> dict:
    """Integrates to `t_end`; returns the states on `t_eval` (which must start at 0) and the
    solver statistics (right-hand-side evaluations, segments = restarts at contact events)."""
    model = Model(params)
    rtol = params["rel_tol"]
    atol = model.abs_tolerances()
    max_step = params["max_step"]
    y = model.initial_state()
    t = 0.0
    seize = params["race_seize_time"]
    in_contact = model.penetration(0.0, y) > 0.0
    ts = [0.0]
    ys = [y.copy()]
    segments = 0
    impacts = 0

    def onset(t, yv):
        return model.penetration(t, yv)

    onset.terminal = True
    onset.direction = 1.0

    def loss(t, yv):
        return model.penetration(t, yv)

    loss.terminal = True
    loss.direction = -1.0

    while t < t_end:
        t_stop = t_end
        if not model.race_locked and t < seize < t_end:
            t_stop = seize
        if not in_contact:
            model.impact_velocity = max(model.normal_velocity(y), model.v_min)
        grid = t_eval[(t_eval > t) & (t_eval <= t_stop)]
        extra = not (len(grid) and grid[-1] == t_stop)
        if extra:
            grid = np.append(grid, t_stop)
        sol = solve_ivp(model.rhs, (t, t_stop), y, method=method, t_eval=grid, rtol=rtol,
                        atol=atol, max_step=max_step, events=[loss if in_contact else onset])
        segments += 1
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp ({method}) failed at t = {t}: {sol.message}")
        st = np.asarray(sol.t, dtype=float)
        keep = len(st) - (1 if extra and sol.status == 0 else 0)
        if keep > 0:  # a segment ended by an event may hold no grid point
            ts.extend(st[:keep].tolist())
            ys.extend(np.asarray(sol.y, dtype=float).T[:keep])
        if sol.status == 1:
            t = float(sol.t_events[0][0])
            y = np.array(sol.y_events[0][0])
            if in_contact:
                in_contact = False
            else:
                in_contact = True
                impacts += 1
                model.impact_velocity = max(model.normal_velocity(y), model.v_min)
        else:
            t = t_stop
            y = sol.y[:, -1].copy()
            if t == seize and not model.race_locked:
                model.race_locked = True
                y[IWI] = 0.0
    return {"t": np.array(ts), "y": np.array(ys), "nfev": model.nfev, "segments": segments,
            "impacts": impacts}

