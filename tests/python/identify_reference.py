"""Independent recording generator for the identification tests (issue 31, docs/model.md section 18).

Written from MODEL.md alone (E1-E4, E11-E15, E26 with the extension rule, E17-E19, E21-E24 batch
recruitment, X30), in numpy, without famvr's C++ code: a closed-loop lift of a held-out "true" plant
(its own tip mass, damping, free-strain scale s_eps, Coulomb torque and an angle-sensor offset)
driven by a PID with gravity compensation that uses the NOMINAL arm and actuator. The MU pressures
follow their commands through a first-order lag (tau_v = 10 ms, a valve: continuous pressures, as a
transducer sees them). Sampled at 500 Hz with Gaussian noise (0.02 deg, 500 Pa by default).
"""
import math

import numpy as np

# Section 2-3 (Latex FAM) and Table 3.
L0, R0, ALPHA0 = 0.16, 0.00635, math.radians(28.7)
A = 3.0 / math.tan(ALPHA0) ** 2
B = 1.0 / math.sin(ALPHA0) ** 2
AREA = math.pi * R0 ** 2
EPS_IDEAL = 1.0 - 1.0 / (math.sqrt(3.0) * math.cos(ALPHA0))
F_FIT = (0.0, 6.877e-4, -1.156e-10)
EPS_FIT = (0.0, 1.0617e-6, -1.4624e-12, 6.71e-19)
R_PULLEY, M_PULLEY, M_ARM, L_ARM, G = 0.05, 0.01, 0.5, 1.0, 9.81
P_SYS, N_UNITS = 600e3, 3
KP, KI, KD = 1090.0, 648.0, 47.0
OMEGA_S = 0.01  # X30


def poly(c, p):
    return sum(ck * p ** k for k, ck in enumerate(c))


def fam_force(p, eps, s_eps=1.0, s_f=1.0):
    """E15 with E26 and the extension rule; fits scaled F_fit x s_F, eps_fit x s_eps."""
    if p <= 0.0:
        return 0.0
    free = s_eps * poly(EPS_FIT, p)
    if eps >= free:
        return 0.0
    scale = s_f * poly(F_FIT, p) / (A - B)  # kappa_F P pi r0^2 (E13)
    s = 1.0 - eps if eps < 0.0 else 1.0 - (EPS_IDEAL / free) * eps  # E14, extension rule
    return scale * (A * s * s - B)


def solve_pressure(force, eps, n):
    """Smallest P in [0, P_sys] with n F_c(P, eps) = force (bisection; P_sys if unreachable)."""
    if n * fam_force(P_SYS, eps) <= force:
        return P_SYS
    lo, hi = 0.0, P_SYS
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if n * fam_force(mid, eps) < force:
            lo = mid
        else:
            hi = mid
    return hi


def batch_command(f_des, eps):
    """E22-E24 (batch) with the nominal model: the MU pressures of one bundle."""
    if f_des <= 0.0:
        return [0.0] * N_UNITS
    f_max = fam_force(P_SYS, eps)
    n = N_UNITS if f_max <= 0.0 else min(N_UNITS, max(1, math.ceil(f_des / f_max)))
    p = solve_pressure(f_des, eps, n)
    return [p] * n + [0.0] * (N_UNITS - n)


def trajectory(waypoints_deg, move_s, hold_s):
    """Cubic moves between waypoints (zero rate at each), each followed by a hold."""
    segments = []
    t = 0.0
    for a, b in zip(waypoints_deg[:-1], waypoints_deg[1:]):
        segments.append((t, t + hold_s, a, a))
        t += hold_s
        segments.append((t, t + move_s, a, b))
        t += move_s
    segments.append((t, t + hold_s, waypoints_deg[-1], waypoints_deg[-1]))
    total = t + hold_s

    def angle(time):
        for t0, t1, a, b in segments:
            if time <= t1:
                s = 0.0 if t1 == t0 else min(max((time - t0) / (t1 - t0), 0.0), 1.0)
                return math.radians(a + (b - a) * (3 * s * s - 2 * s ** 3))
        return math.radians(waypoints_deg[-1])

    return angle, total


def simulate(m_ext=0.32, b_damping=7.5, s_eps=0.93, tau_c=0.0, waypoints=(0, 40, 10, 45, 5, 35), move_s=0.8,
             hold_s=0.3, ts=1e-3, record_every=2, tau_v=0.01, nominal_m_ext=0.25):
    """The clean samples [t, theta, P_plus_1..N, P_minus_1..N] of the closed-loop lift (500 Hz by default)."""
    inertia = M_ARM * L_ARM ** 2 / 3 + m_ext * L_ARM ** 2 + 0.5 * M_PULLEY * R_PULLEY ** 2
    damping = b_damping * R_PULLEY ** 2
    gravity = (0.5 * M_ARM + m_ext) * G * L_ARM
    gravity_nominal = (0.5 * M_ARM + nominal_m_ext) * G * L_ARM  # the controller's U_g (E18)
    angle, total = trajectory(list(waypoints), move_s, hold_s)

    def derivative(y, cmd):
        theta, omega = y[0], y[1]
        p = y[2:]
        eps = R_PULLEY * theta / L0  # E4
        f_plus = sum(fam_force(p[i], eps, s_eps) for i in range(N_UNITS))
        f_minus = sum(fam_force(p[N_UNITS + i], -eps, s_eps) for i in range(N_UNITS))
        torque = (f_plus - f_minus) * R_PULLEY  # E2
        friction = -tau_c * math.tanh(omega / OMEGA_S)  # X30
        alpha = (torque - gravity * math.cos(theta) - damping * omega + friction) / inertia  # E1, E3
        return np.concatenate(([omega, alpha], (cmd - p) / tau_v))

    steps = int(math.ceil(total / ts - 1e-9))
    y = np.zeros(2 + 2 * N_UNITS)
    y[0] = angle(0.0)
    # Start at the static hold: the pressures of the controller's first command.
    integral, previous = 0.0, None
    rows = []
    h = ts / 2
    for k in range(steps):
        t = k * ts
        error = angle(t) - y[0]
        integral += error * ts
        u_c = KP * error + KI * integral + (KD * (error - previous) / ts if previous is not None else 0.0)  # E17
        previous = error
        f_tot = u_c + gravity_nominal * math.cos(y[0]) / R_PULLEY  # E18, E19
        eps = R_PULLEY * y[0] / L0
        cmd = np.array(batch_command(f_tot, eps) + batch_command(-f_tot, -eps))  # E21
        if k == 0:
            y[2:] = cmd
        if k % record_every == 0:
            rows.append(np.concatenate(([t, y[0]], y[2:])))
        for _ in range(2):  # RK4, two steps per sample
            k1 = derivative(y, cmd)
            k2 = derivative(y + 0.5 * h * k1, cmd)
            k3 = derivative(y + 0.5 * h * k2, cmd)
            k4 = derivative(y + h * k3, cmd)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not abs(y[0]) < math.pi / 2:
            raise RuntimeError("the reference lift left the domain")
    return np.array(rows)


def with_noise(data, offset_deg=0.3, sigma_theta_deg=0.02, sigma_p_pa=500.0, seed=1):
    """The recording's columns: the clean samples of simulate() with the sensor offset and noise."""
    rng = np.random.default_rng(seed)
    columns = {"t_s": data[:, 0],
               "theta_deg": np.degrees(data[:, 1]) + offset_deg + sigma_theta_deg * rng.standard_normal(len(data))}
    for side, base in (("plus", 2), ("minus", 2 + N_UNITS)):
        for i in range(N_UNITS):
            columns[f"P_{side}_{i + 1}_Pa"] = data[:, base + i] + sigma_p_pa * rng.standard_normal(len(data))
    return columns


def generate(m_ext=0.32, b_damping=7.5, s_eps=0.93, tau_c=0.0, offset_deg=0.3, sigma_theta_deg=0.02,
             sigma_p_pa=500.0, seed=1, **lift):
    """A noisy recording of the held-out true plant and its truth."""
    data = simulate(m_ext=m_ext, b_damping=b_damping, s_eps=s_eps, tau_c=tau_c, **lift)
    truth = {"arm.M_ext_kg": m_ext, "arm.b_damping_N_s_per_m": b_damping, "s_eps": s_eps, "arm.tau_c_N_m": tau_c,
             "theta_offset_deg": offset_deg}
    return with_noise(data, offset_deg, sigma_theta_deg, sigma_p_pa, seed), truth


def write_csv(path, columns):
    names = list(columns)
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*(columns[n] for n in names)):
            f.write(",".join(repr(float(x)) for x in row) + "\n")


if __name__ == "__main__":
    import sys
    import time

    start = time.time()
    cols, truth = generate(seed=int(sys.argv[2]) if len(sys.argv) > 2 else 1)
    write_csv(sys.argv[1] if len(sys.argv) > 1 else "/tmp/rec.csv", cols)
    print(len(cols["t_s"]), "samples", time.time() - start, "s", truth)
