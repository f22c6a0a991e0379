#!/usr/bin/env python3
"""A NumPy reference implementation of tipoff's model: the speed baseline the README's Speed section quotes.

How much faster is tipoff than what a user could have scripted? This is that
script: plain Python and NumPy, written the way a user would write it, with the moving-load
matrices M, C, K and the load Q of Chou, Cheng & Huang (2013) assembled densely (N x N) at
every step and solved with numpy.linalg.solve. `benches/numpy-compare` times it against
`tipoff sweep`.

"The same model" means the same numbers at the same N and dt, not merely the same physics:

- modes sin(k_i x), k_i = i pi / L, omega_i = k_i^2 sqrt(EI / rho_A), modal damping xi;
- eqs. (11)-(24): M = I + U B U^T, C = diag(2 xi omega) + U B (2 zeta' U')^T,
  K = diag(omega^2) + U B (zeta'^2 U'' + kappa zeta'' U')^T, Q = U loads, with U the shapes
  under the shoes (both, then the rear one alone after t_F);
- generalized-alpha (Chung & Hulbert 1993, rho_inf = 0.8), the operators at the scheme's
  intermediate time t + (1 - alpha_f) h, from the static state of eq. (16) with the initial
  acceleration from the equation of motion, restarted at t_F (Y and Y' carried over, Y''
  solved again with the tip-off matrices);
- each phase in equal steps of at most dt that land exactly on t_F and on t_R;
- the vehicle's response at every step's start and at each phase's end, and the metrics
  reduced over those samples (max_pitch_rate is the largest |pitch rate| among them);
- both conventions as docs/model.md defines them. `paper`: no hold-down, both shoes leave at
  x = L - zeta_R, partial-derivative rates, eqs. (36)-(37) with the instantaneous pitch
  acceleration. `consistent`: hold-down until the thrust exceeds the weight component, the
  shoes leave at x = L, the zeta'' u' terms (kappa = 1), total-derivative rates, the tip-off
  pitch rate and pitch integrated from the pitch acceleration (trapezoid), and the truncated
  modes' quasi-static share of the shoe accelerations (mode acceleration) in the contact
  forces and the tip-off pitch acceleration.

Only what Table 1 with the paper's thrust ramp needs is here: an elastic guideway, no
imperfections, no motors, one bending plane, a vehicle of constant mass. The parameters not
given as flags are Table 1's (tipoff's defaults).
"""

import argparse
import json
import math
import time

import numpy as np

# Table 1 (tipoff's `Params::default()`), SI units.
TABLE_1 = {
    "EI": 1.2e7, "rho_A": 150.0, "xi": 0.03, "L": 8.0, "theta_E": 0.5, "m": 1600.0,
    "J": 4700.0, "d": 3.7, "d1": 2.5, "zeta_R": 0.1, "t_b": 0.1, "P_max": 7.0e4, "g": 9.81,
    "dt": 1e-4, "N": 24,
}

RHO_INF = 0.8
ALPHA_M = (2.0 * RHO_INF - 1.0) / (RHO_INF + 1.0)
ALPHA_F = RHO_INF / (RHO_INF + 1.0)
GAMMA = 0.5 - ALPHA_M + ALPHA_F
BETA = 0.25 * (1.0 - ALPHA_M + ALPHA_F) ** 2


class Motion:
    """The rear shoe's prescribed motion zeta(t) along the rail under the thrust ramp.

    zeta'' = (P(t) - m g sin theta_E) / m, P rising linearly to P_max over t_b. With
    `hold_down` (the consistent convention) the vehicle rests until P exceeds the weight
    component; without it (the paper's) it moves from t = 0 and first creeps back.
    """

    def __init__(self, p, hold_down):
        self.zeta0 = p["zeta_R"]
        self.w = p["g"] * math.sin(p["theta_E"])
        self.t0 = p["t_b"] * p["m"] * self.w / p["P_max"] if hold_down else 0.0
        self.t_b = p["t_b"]
        self.c = p["P_max"] / (p["m"] * p["t_b"])
        self.a1 = p["P_max"] / p["m"] - self.w
        self.z_b, self.v_b, _ = self._ramp(self.t_b)

    def _ramp(self, t):
        tau = t - self.t0
        zdd0 = self.c * self.t0 - self.w
        return (self.zeta0 + tau * tau * (0.5 * zdd0 + self.c * tau / 6.0),
                tau * (zdd0 + 0.5 * self.c * tau),
                self.c * t - self.w)

    def at(self, t):
        """(zeta, zeta', zeta'') at time t."""
        if t <= self.t0:
            return self.zeta0, 0.0, 0.0
        if t < self.t_b:
            return self._ramp(t)
        tau = t - self.t_b
        return self.z_b + self.v_b * tau + 0.5 * self.a1 * tau * tau, self.v_b + self.a1 * tau, self.a1

    def time_to_reach(self, target):
        """The time the rear shoe reaches `target` moving forward."""
        if self.z_b < target:
            gap = target - self.z_b
            root = math.sqrt(self.v_b ** 2 + 2.0 * self.a1 * gap)
            return self.t_b + (2.0 * gap / (self.v_b + root) if self.v_b > 0.0 else (root - self.v_b) / self.a1)
        # On the ramp: bisect from the lowest point (the paper's vehicle creeps back first).
        lo, hi = min(max(2.0 * self.w / self.c - self.t0, self.t0), self.t_b), self.t_b
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self._ramp(mid)[0] < target else (lo, mid)
        return hi


def steps_for(length, dt):
    """Equal steps of at most dt covering `length` (tipoff's rule, tolerant of round-off)."""
    return max(1, math.ceil(length / dt * (1.0 - 1e-12)))


def simulate(p, conventions):
    """One launch; returns tipoff's summary metrics for it."""
    consistent = conventions == "consistent"
    kappa = 1.0 if consistent else 0.0
    L, d, m = p["L"], p["d"], p["m"]
    n = int(p["N"])

    # Constants of eq. (8) and the phases' shoe couplings B and load weights.
    r1 = p["d1"] / d
    r2 = 1.0 - r1
    gbar = p["g"] * math.cos(p["theta_E"])
    j = p["J"] / (m * d * d)
    J1, J2, J3 = j - r1 * r2, j + r1 * r1, j + r2 * r2
    A = np.array([[J3, -J1], [-J1, J2]])
    rho_m = 2.0 * m / (p["rho_A"] * L)
    rho_m_star = rho_m * j / J2
    two_shoe = {"B": rho_m * A, "loads": rho_m * gbar * np.array([r2, r1]), "shoes": 2}
    tip_off = {"B": np.array([[rho_m_star]]), "loads": np.array([rho_m_star * gbar]), "shoes": 1}

    k = np.arange(1, n + 1) * math.pi / L
    k2 = k * k
    omega = k2 * math.sqrt(p["EI"] / p["rho_A"])
    damping = np.diag(2.0 * p["xi"] * omega)
    stiffness = np.diag(omega * omega)
    eye = np.eye(n)

    motion = Motion(p, hold_down=consistent)
    if consistent:
        front_exit, rear_exit = L - d, L
    else:
        front_exit = L - p["zeta_R"] - d
        rear_exit = front_exit + d
    t_f, t_r = motion.time_to_reach(front_exit), motion.time_to_reach(rear_exit)

    def shapes(phase, z):
        """Mode shapes and slopes under the phase's shoes, N x shoes."""
        x = np.array([z, z + d][: phase["shoes"]])
        kx = np.outer(k, x)
        return np.sin(kx), k[:, None] * np.cos(kx), x

    def operators(phase, t):
        """Dense M, C, K and Q of eqs. (11)-(15) or (20)-(24) at time t."""
        z, zd, zdd = motion.at(t)
        s, c, _ = shapes(phase, z)
        ub = s @ phase["B"]
        mass = eye + ub @ s.T
        damp = damping + ub @ (2.0 * zd * c).T
        stiff = stiffness + ub @ (-zd * zd * k2[:, None] * s + kappa * zdd * c).T
        return mass, damp, stiff, s @ phase["loads"]

    def acceleration(phase, t, y, v):
        """Y'' from the equation of motion M Y'' = Q - C Y' - K Y."""
        mass, damp, stiff, q = operators(phase, t)
        return np.linalg.solve(mass, q - damp @ v - stiff @ y)

    def rail(phase, t, y, v, a):
        """Deflection, its rate and the transverse acceleration under each shoe, and what the
        truncated modes add to the accelerations per newton of shoe load (consistent only)."""
        z, zd, zdd = motion.at(t)
        s, c, x = shapes(phase, z)
        u = y @ s
        du = v @ s + (zd * (y @ c) if consistent else 0.0)
        acc = a @ s - zd * zd * ((k2 * y) @ s) + (2.0 * zd * v + kappa * zdd * y) @ c
        if not consistent:
            return u, du, acc, np.zeros((len(x), len(x)))
        # Modes above N follow the loads statically; a shoe riding over them at zeta' feels
        # 4 zeta'^2 / (EI L) sum_{i > N} cos(k_i sigma) / k_i^2 per newton, sigma = x_a + x_b,
        # the full series being L^2/6 - L sigma/2 + sigma^2/4 (docs/model.md).
        sigma = x[:, None] + x[None, :]
        kept = np.cos(np.multiply.outer(sigma, k)) @ (1.0 / k2)
        full = L * L / 6.0 - 0.5 * L * sigma + 0.25 * sigma * sigma
        return u, du, acc, 4.0 * zd * zd / (p["EI"] * L) * (full - kept)

    # Y(0): the static deflection of eq. (16); Y'(0) = 0; Y''(0) from the equation of motion.
    y = (shapes(two_shoe, motion.at(0.0)[0])[0] @ two_shoe["loads"]) / omega ** 2
    v = np.zeros(n)
    a = acceleration(two_shoe, 0.0, y, v)

    max_rate, min_rear = 0.0, math.inf
    start = (0.0, 0.0)  # pitch and pitch rate at t_F
    last = (0.0, 0.0, 0.0, 0.0)  # the last tip-off sample: t, pitch, pitch rate, pitch acceleration

    def sample(phase, t):
        """The vehicle's response at t: eqs. (6)-(7), (29)-(39)."""
        nonlocal max_rate, min_rear, start, last
        u, du, acc, flex = rail(phase, t, y, v, a)
        if phase is two_shoe:
            pitch, rate = (u[1] - u[0]) / d, (du[1] - du[0]) / d
            # [R; F] = m (gbar [r2; r1] - A (acc + flex [R; F])), solved for [R; F].
            rear = np.linalg.solve(np.eye(2) + m * A @ flex, m * (gbar * np.array([r2, r1]) - A @ acc))[0]
            start = (pitch, rate)
        else:
            # The vehicle pivots on its rear shoe: R* = m j/J2 (gbar - a_R), with a_R carrying
            # flex R*, and theta''* = r1/(J2 d) (gbar - a_R), eq. (35).
            rear_star = m * j / J2
            rear = rear_star * (gbar - acc[0]) / (1.0 + rear_star * flex[0, 0])
            pitch_acc = r1 / (J2 * d) * (gbar - acc[0] - flex[0, 0] * rear)
            tau = t - t_f
            if not consistent:  # eqs. (36)-(37), the instantaneous pitch acceleration
                pitch = start[0] + tau * start[1] + 0.5 * pitch_acc * tau * tau
                rate = start[1] + pitch_acc * tau
            elif tau <= 0.0:
                pitch, rate = start
            else:  # integrals of the pitch acceleration, linear over each step
                t0, p0, w0, a0 = last
                h = t - t0
                pitch = p0 + h * w0 + h * h * (2.0 * a0 + pitch_acc) / 6.0
                rate = w0 + 0.5 * h * (a0 + pitch_acc)
            last = (t, pitch, rate, pitch_acc)
        max_rate = max(max_rate, abs(rate))
        min_rear = min(min_rear, rear)

    steps = 0
    for phase, t0, t1 in ((two_shoe, 0.0, t_f), (tip_off, t_f, t_r)):
        if phase is tip_off:
            a = acceleration(tip_off, t_f, y, v)
        count = steps_for(t1 - t0, p["dt"])
        h = (t1 - t0) / count
        lead = (1.0 - ALPHA_F) * h
        for i in range(count):
            t = t0 + i * h
            sample(phase, t)
            # Generalized-alpha: (1 - a_m) M Y''_new + a_m M Y'' + C Y'_alpha + K Y_alpha = Q at
            # the intermediate time, Y_alpha and Y'_alpha the Newmark updates weighted by a_f.
            mass, damp, stiff, q = operators(phase, t + lead)
            y_pred = y + lead * v + lead * h * (0.5 - BETA) * a
            v_pred = v + lead * (1.0 - GAMMA) * a
            lhs = (1.0 - ALPHA_M) * mass + lead * GAMMA * damp + lead * h * BETA * stiff
            new_a = np.linalg.solve(lhs, q - ALPHA_M * (mass @ a) - damp @ v_pred - stiff @ y_pred)
            y = y + h * v + h * h * ((0.5 - BETA) * a + BETA * new_a)
            v = v + h * ((1.0 - GAMMA) * a + GAMMA * new_a)
            a = new_a
        sample(phase, t1)
        steps += count

    return {"max_pitch_rate": max_rate, "t_front_off": t_f, "t_rear_off": t_r, "steps": steps,
            "min_rear_force": min_rear}


def main():
    parser = argparse.ArgumentParser(
        description="NumPy reference implementation of tipoff's model (dense generalized-alpha), "
        "the speed baseline the README's Speed section quotes. Prints one JSON object per design.")
    parser.add_argument("--conventions", choices=["paper", "consistent"], default="consistent")
    parser.add_argument("--N", type=int, default=TABLE_1["N"], help="guideway modes")
    parser.add_argument("--dt", type=float, default=TABLE_1["dt"], help="largest time step, s")
    design = parser.add_argument_group(
        "designs", "each takes one value or one per design; designs are formed value by value, "
        "a single value applying to every design")
    design.add_argument("--L", type=float, nargs="+", default=[TABLE_1["L"]], help="guideway length, m")
    design.add_argument("--d", type=float, nargs="+", default=[TABLE_1["d"]], help="shoe spacing, m")
    design.add_argument("--xi", type=float, nargs="+", default=[TABLE_1["xi"]], help="modal damping ratio")
    design.add_argument("--theta-E", type=float, nargs="+", default=[TABLE_1["theta_E"]],
                        help="inclination, rad")
    design.add_argument("--d1", type=float, nargs="+", default=None,
                        help="rear shoe to CG, m (default: 2.5, or d where d < 2.5, as tipoff's "
                        "tests take it; `tipoff simulate` refuses d1 > d, so give it d1 there)")
    args = parser.parse_args()

    columns = {"L": args.L, "d": args.d, "xi": args.xi, "theta_E": args.theta_E}
    if args.d1 is not None:
        columns["d1"] = args.d1
    count = max(len(values) for values in columns.values())
    for name, values in columns.items():
        if len(values) not in (1, count):
            parser.error(f"--{name} has {len(values)} values; give 1 or {count}")
    for i in range(count):
        p = dict(TABLE_1, N=args.N, dt=args.dt)
        p.update({name: values[i % len(values)] for name, values in columns.items()})
        if args.d1 is None:
            p["d1"] = min(TABLE_1["d1"], p["d"])
        began = time.perf_counter()
        result = simulate(p, args.conventions)
        wall = time.perf_counter() - began
        design_of = {name: p[name] for name in ("L", "d", "xi", "theta_E", "d1", "N", "dt")}
        print(json.dumps({**design_of, "conventions": args.conventions, **result,
                          "wall_ms": 1e3 * wall}), flush=True)


if __name__ == "__main__":
    main()
