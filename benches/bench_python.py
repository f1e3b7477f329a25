"""Times geosmc from Python against the same closed loop in numpy and in scipy.

Run with the package installed (``pip install '.[test]'`` or ``'.[bench]'``)::

    python benches/bench_python.py            # everything, Monte Carlo with 1000 runs
    python benches/bench_python.py --runs 100 # a shorter Monte Carlo comparison

What is timed (medians over repeats, ``time.perf_counter``):

(a) ``geosmc.simulate("gsmc", "ideal")``: Table 1, 100 s at dt = 1 ms, every step recorded;
    (a') the same run recording nothing (``record_every=100_000``: its first and last
    samples), timed in turn with (a): the ratio is what recording every sample costs;
(b) the same sampled-data loop in plain numpy (GSMC law eq:CtrlS1 + eq:Tff, RK4 with a
    zero-order hold, q renormalized), run for 10 s and scaled ×10;
(c) ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8, atol 1e-10; (c') with the default atol
    1e-6) on the continuous closed loop (the law evaluated at every instant), 10 s, scaled ×10;
    (c'') the same over the whole 100 s (its steps grow as the transient decays, so ×10
    overstates it);
(d) one ``GSMC.torque`` call from Python (and the numpy law for one call);
(e) ``geosmc.monte_carlo(runs, progress=False, threads=2)`` against ``threads=1``;
(f) ``geosmc.simulate`` of a controller written in Python (called back every sample), 10 s
    ×10: (f) a trivial one (τ = −2ω: the harness's own cost per step) and (f') the GSMC
    compiled but called through Python (a subclass whose ``torque`` calls the compiled one:
    the cost of a Python law that does the same arithmetic as the core).

Before timing, (a) and (b) are checked to agree (q_err and q at 10 s to 1e-8), so the
comparison is of one computation.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable

import numpy as np

import geosmc

# ---------------------------------------------------------------------------------------
# Table 1 (the same numbers as geosmc.TABLE1)

M = np.array([[3.6046, -0.0706, 0.1491], [-0.0706, 8.6868, 0.0449], [0.1491, 0.0449, 9.3484]])
M_INV = np.linalg.inv(M)
M0 = 6.0
LAM = 0.1
K_R = 3.0 * np.eye(4)
_U = np.array([1.0, 2.0, 3.0]) / np.linalg.norm([1.0, 2.0, 3.0])
Q0 = np.concatenate([[0.0], _U])
OMEGA0 = np.zeros(3)
Q_D0 = np.array([1.0, 0.0, 0.0, 0.0])
OMEGA_D = np.array([0.0, 0.0, 0.1])
OMEGA_D_DOT = np.zeros(3)
DT = 1e-3
IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])
#: The absolute tolerance of solve_ivp in (c): its default 1e-6 would bind before rtol 1e-8
#: on the small rates (the default is timed too, as (c')).
ATOL = 1e-10

# ---------------------------------------------------------------------------------------
# The GSMC closed loop in plain numpy (Hamilton quaternions, scalar first)


def hat(u: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])


def jmat(x: np.ndarray) -> np.ndarray:
    """eq:J: J(x) = [-x⃗ᵀ; x0 I3 + x⃗^], so J(q) ω = q ⊗ [0, ω]."""
    return np.vstack([-x[1:], x[0] * np.eye(3) + hat(x[1:])])


def qmat(x: np.ndarray) -> np.ndarray:
    """eq:Q: Q(x) = [x J(x)], Q(x) y = x ⊗ y."""
    return np.column_stack([x, jmat(x)])


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return qmat(a) @ b


def conj(x: np.ndarray) -> np.ndarray:
    return np.array([x[0], -x[1], -x[2], -x[3]])


def rotation(q: np.ndarray) -> np.ndarray:
    """R(q) = I3 + 2 q0 q⃗^ + 2 (q⃗^)², body to inertial."""
    h = hat(q[1:])
    return np.eye(3) + 2.0 * q[0] * h + 2.0 * h @ h


def qexp(theta: np.ndarray) -> np.ndarray:
    angle = np.linalg.norm(theta)
    if angle < 1e-4:
        k = 0.5 * (1.0 - angle * angle / 24.0)
    else:
        k = np.sin(angle / 2.0) / angle
    return np.concatenate([[np.cos(angle / 2.0)], theta * k])


def q_desired(t: float) -> np.ndarray:
    """q_d(t) = q_d(0) ⊗ exp(t ω_d) for the constant ω_d."""
    return qmul(Q_D0, qexp(OMEGA_D * t))


def d_matrix(q: np.ndarray) -> np.ndarray:
    """eq:Dq: D(q) = J M Jᵀ + m0 q qᵀ."""
    j = jmat(q)
    return j @ M @ j.T + M0 * np.outer(q, q)


def c_matrix(q: np.ndarray, qdot: np.ndarray, h: np.ndarray) -> np.ndarray:
    """eq:Cqqp: C(q, q̇; h) = −J h^ Jᵀ − D(q) Q(q̇) Qᵀ(q)."""
    j = jmat(q)
    return -j @ hat(h) @ j.T - d_matrix(q) @ qmat(qdot) @ qmat(q).T


def gsmc_torque(q: np.ndarray, omega: np.ndarray, q_d: np.ndarray) -> np.ndarray:
    """eq:s1, eq:CtrlS1 and eq:Tff (h = +1, M̂ = M)."""
    q_e = qmul(conj(q_d), q)
    rt = rotation(q_e).T
    v = rt @ OMEGA_D
    omega_e = omega - v
    qd_e = 0.5 * jmat(q_e) @ omega_e
    offset = q_e[0] * q_e - IDENTITY
    s = qd_e + LAM * offset
    w_r = M @ omega_e - (np.trace(M) * np.eye(3) - 2.0 * M) @ v
    sliding_rate = q_e[0] * qd_e + qd_e[0] * q_e
    tau_bar_c = -LAM * (d_matrix(q_e) @ sliding_rate + c_matrix(q_e, qd_e, w_r) @ offset) - K_R @ s
    tau_c = 2.0 * jmat(q_e).T @ tau_bar_c
    return tau_c - np.cross(M @ v, v) + M @ (rt @ OMEGA_D_DOT)


def plant_rhs(x: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """eq:KinQ and eq:DynB with x = [q, ω]."""
    q, w = x[:4], x[4:]
    return np.concatenate([0.5 * jmat(q) @ w, M_INV @ (np.cross(M @ w, w) + tau)])


def numpy_closed_loop(steps: int) -> tuple[np.ndarray, np.ndarray]:
    """The sampled-data loop: τ once per step, held over RK4, q renormalized. Returns q_err
    at every step and the final q."""
    x = np.concatenate([Q0, OMEGA0])
    q_err = np.empty(steps + 1)
    for k in range(steps + 1):
        q_d = q_desired(k * DT)
        q_err[k] = np.linalg.norm(qmul(conj(q_d), x[:4]) - IDENTITY)
        if k == steps:
            break
        tau = gsmc_torque(x[:4], x[4:], q_d)
        k1 = plant_rhs(x, tau)
        k2 = plant_rhs(x + 0.5 * DT * k1, tau)
        k3 = plant_rhs(x + 0.5 * DT * k2, tau)
        k4 = plant_rhs(x + DT * k3, tau)
        x = x + DT / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        x[:4] /= np.linalg.norm(x[:4])
    return q_err, x[:4]


def continuous_rhs(t: float, x: np.ndarray) -> np.ndarray:
    """The continuous closed loop: the GSMC evaluated at every instant (no hold)."""
    return plant_rhs(x, gsmc_torque(x[:4], x[4:], q_desired(t)))


# ---------------------------------------------------------------------------------------
# Timing


def median_time(fn: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def per_call(fn: Callable[[], object], calls: int, repeats: int) -> float:
    """The median over ``repeats`` batches of the time per call of ``calls`` calls."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        times.append((time.perf_counter() - t0) / calls)
    return statistics.median(times)


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def simd_flags() -> str:
    """The CPU's SIMD features the batch engine can use (from /proc/cpuinfo)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    have = set(line.split(":", 1)[1].split())
                    return " ".join(x for x in ("sse2", "avx2", "fma", "avx512f") if x in have)
    except OSError:
        pass
    return "unknown"


def fmt_time(seconds: float) -> str:
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3f} {unit}"
    return f"{seconds / 1e-9:.3f} ns"


def interleaved(fns: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """The median time of each of ``fns``, run in turn ``repeats`` times (side by side, so
    that the machine's load changes all of them alike)."""
    times: dict[str, list[float]] = {k: [] for k in fns}
    for _ in range(repeats):
        for k, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - t0)
    return {k: float(np.median(v)) for k, v in times.items()}


def batch_rows(runs: int, repeats: int) -> list[tuple[str, float, str, str]]:
    """(g) the Monte Carlo at lanes=1 and lanes='auto', in f64 and f32, against lanes=1 in
    f64 (GSMC, metrics only, 2 threads);
    (h) simulate_batch of ``runs`` Table 1 runs from uniform starts; (i) every controller's
    batched Monte Carlo against the GSMC's."""
    per_step = 1e9 / (runs * 100_000)
    rows = []

    def mc(controller: str, lanes: int | str, precision: str = "f64") -> Callable[[], object]:
        return lambda: geosmc.monte_carlo(
            runs,
            controller=controller,
            lanes=lanes,
            precision=precision,
            threads=2,
            progress=False,
        )

    g = interleaved(
        {
            "1": mc("gsmc", 1),
            "auto": mc("gsmc", "auto"),
            "1, f32": mc("gsmc", 1, "f32"),
            "auto, f32": mc("gsmc", "auto", "f32"),
        },
        repeats,
    )
    for lanes, t in g.items():
        rows.append(
            (
                f"(g) monte_carlo {runs} × 100 s, threads=2, lanes={lanes}",
                t,
                f"{g['1'] / t:.2f}",
                f"{t * per_step:.1f}",
            )
        )
    rng = np.random.default_rng(0)
    q0 = rng.normal(size=(runs, 4))
    q0 /= np.linalg.norm(q0, axis=1, keepdims=True)
    t_h = interleaved(
        {"h": lambda: geosmc.simulate_batch("gsmc", q0=q0, threads=2, record_every=100)},
        repeats,
    )["h"]
    rows.append(
        (
            f"(h) simulate_batch {runs} Table 1 runs, record_every=100",
            t_h,
            "-",
            f"{t_h * per_step:.1f}",
        )
    )
    i = interleaved({c: mc(c, "auto") for c in geosmc.controllers.REGISTRY}, repeats)
    for c, t in i.items():
        rows.append(
            (
                f"(i) monte_carlo {runs} × 100 s, lanes='auto', {c}",
                t,
                f"{t / i['gsmc']:.2f}",
                f"{t * per_step:.1f}",
            )
        )
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000, help="Monte Carlo runs (default 1000)")
    parser.add_argument("--repeats", type=int, default=7, help="repeats of (a) (default 7)")
    parser.add_argument(
        "--slow-repeats", type=int, default=3, help="repeats of (b) and (c) (default 3)"
    )
    parser.add_argument(
        "--mc-repeats", type=int, default=3, help="repeats of each Monte Carlo (default 3)"
    )
    parser.add_argument("--skip-mc", action="store_true", help="skip the Monte Carlo (e)")
    parser.add_argument(
        "--skip-batch", action="store_true", help="skip the batch engine (g), (h), (i)"
    )
    args = parser.parse_args(argv)

    import scipy
    from scipy.integrate import solve_ivp

    print("geosmc Python benchmark")
    print(f"  CPU      : {cpu_model()} ({os.cpu_count()} logical CPUs)")
    print(f"  SIMD     : {simd_flags()} (lanes='auto': AVX2 + FMA when present, else SSE2)")
    print(f"  platform : {platform.platform()}")
    print(f"  python   : {sys.version.split()[0]}")
    print(f"  geosmc {geosmc.__version__}, numpy {np.__version__}, scipy {scipy.__version__}")
    print()

    # --- the two implementations agree at 10 s
    check_steps = 10_000
    ref = geosmc.simulate("gsmc", "ideal")
    mine_err, mine_q = numpy_closed_loop(check_steps)
    d_err = abs(ref.q_err[check_steps] - mine_err[-1])
    d_q = np.max(np.abs(ref.q[check_steps] - mine_q))
    d_traj = np.max(np.abs(ref.q_err[: check_steps + 1] - mine_err))
    print(
        f"check: at t = {ref.t[check_steps]:.1f} s q_err geosmc {ref.q_err[check_steps]:.12e}, "
        f"numpy {mine_err[-1]:.12e}"
    )
    print(
        f"       |Δq_err(10 s)| = {d_err:.2e}, max|Δq(10 s)| = {d_q:.2e}, "
        f"max over 0..10 s |Δq_err| = {d_traj:.2e}"
    )
    if not (d_err < 1e-8 and d_q < 1e-8):
        print("ERROR: the numpy loop does not reproduce geosmc.simulate", file=sys.stderr)
        return 1
    x0 = np.concatenate([Q0, OMEGA0])
    tight = solve_ivp(continuous_rhs, (0.0, 10.0), x0, method="DOP853", rtol=1e-13, atol=1e-15)
    for atol in (ATOL, 1e-6):
        sol = solve_ivp(continuous_rhs, (0.0, 10.0), x0, method="RK45", rtol=1e-8, atol=atol)
        q_c = sol.y[:4, -1] / np.linalg.norm(sol.y[:4, -1])
        cont_err = np.linalg.norm(qmul(conj(q_desired(10.0)), q_c) - IDENTITY)
        dx = np.max(np.abs(sol.y[:, -1] - tight.y[:, -1]))
        print(
            f"       continuous loop, solve_ivp RK45 rtol 1e-8 atol {atol:.0e}: "
            f"q_err(10 s) = {cont_err:.12e}, {sol.nfev} rhs evaluations, "
            f"max|Δx(10 s)| vs DOP853 rtol 1e-13 = {dx:.1e}"
        )
    print(
        f"       (the continuous loop differs from the sampled one by "
        f"{abs(cont_err - mine_err[-1]):.1e} in q_err(10 s): no zero-order hold)"
    )
    print()

    rows: list[tuple[str, float, str, str]] = []

    # (a)
    t_a = median_time(lambda: geosmc.simulate("gsmc", "ideal"), args.repeats)
    rows.append(("(a) geosmc.simulate gsmc/ideal, 100 s", t_a, "1", f"{t_a / 1e5 * 1e9:.0f}"))
    pair = interleaved(
        {
            "every": lambda: geosmc.simulate("gsmc", "ideal"),
            "none": lambda: geosmc.simulate("gsmc", "ideal", record_every=100_000),
        },
        args.repeats,
    )
    rows.append(
        (
            "(a') the same recording nothing (ratio: (a) / (a'), in turn)",
            pair["none"],
            f"{pair['every'] / pair['none']:.2f}",
            f"{pair['none'] / 1e5 * 1e9:.0f}",
        )
    )

    # (b)
    t_b10 = median_time(lambda: numpy_closed_loop(check_steps), args.slow_repeats)
    t_b = 10 * t_b10
    rows.append(
        (
            "(b) numpy sampled loop, 10 s ×10",
            t_b,
            f"{t_b / t_a:.0f}",
            f"{t_b10 / check_steps * 1e9:.0f}",
        )
    )

    # (c)
    for atol, label in ((ATOL, "(c)"), (1e-6, "(c')")):
        t_c10 = median_time(
            lambda a=atol: solve_ivp(
                continuous_rhs, (0.0, 10.0), x0, method="RK45", rtol=1e-8, atol=a
            ),
            args.slow_repeats,
        )
        t_c = 10 * t_c10
        rows.append(
            (
                f"{label} solve_ivp RK45 rtol 1e-8 atol {atol:.0e}, 10 s ×10",
                t_c,
                f"{t_c / t_a:.0f}",
                f"{t_c10 / check_steps * 1e9:.0f}",
            )
        )
    # An adaptive integrator takes longer steps once the transient has decayed, so ×10
    # overstates its 100 s cost: the 100 s run itself, for comparison.
    t_c100 = median_time(
        lambda: solve_ivp(continuous_rhs, (0.0, 100.0), x0, method="RK45", rtol=1e-8, atol=ATOL),
        args.slow_repeats,
    )
    rows.append(
        (
            f"(c'') solve_ivp RK45 rtol 1e-8 atol {ATOL:.0e}, 100 s",
            t_c100,
            f"{t_c100 / t_a:.0f}",
            f"{t_c100 / 1e5 * 1e9:.0f}",
        )
    )

    # (d)
    ctrl = geosmc.GSMC(geosmc.PAPER_INERTIA, m0=6.0, lam=0.1, k_r=3.0 * np.eye(4))
    q = np.array([0.3, 0.5, 0.6, 0.55])
    q /= np.linalg.norm(q)
    w = np.array([0.02, -0.03, 0.05])
    q_d = q_desired(1.0)
    t_d = per_call(lambda: ctrl.torque(q, w, q_d, OMEGA_D, OMEGA_D_DOT), 2000, 15)
    t_dn = per_call(lambda: gsmc_torque(q, w, q_d), 200, 15)
    diff = np.max(np.abs(ctrl.torque(q, w, q_d, OMEGA_D, OMEGA_D_DOT) - gsmc_torque(q, w, q_d)))
    rows.append(("(d) GSMC.torque, one call", t_d, "1", "-"))
    rows.append(("(d') numpy gsmc_torque, one call", t_dn, f"{t_dn / t_d:.0f}", "-"))

    # (f)
    class Damper:
        def torque(self, q, omega, q_d, omega_d, omega_d_dot):
            return -2.0 * omega

    class ThroughPython(geosmc.Controller):
        def __init__(self):
            self.law = geosmc.GSMC(geosmc.PAPER_INERTIA)

        def torque(self, q, omega, q_d, omega_d, omega_d_dot):
            return self.law.torque(q, omega, q_d, omega_d, omega_d_dot)

        def reset(self):
            self.law.reset()

    for label, make in (
        ("(f) Python controller τ = −2ω", Damper),
        ("(f') GSMC through a Python subclass", ThroughPython),
    ):
        t_f10 = median_time(lambda m=make: geosmc.simulate(m(), t_final=10.0), args.slow_repeats)
        rows.append(
            (
                f"{label}, 10 s ×10",
                10 * t_f10,
                f"{10 * t_f10 / t_a:.0f}",
                f"{t_f10 / check_steps * 1e9:.0f}",
            )
        )

    # (e)
    mc: dict[int, float] = {}
    if not args.skip_mc:
        for threads in (1, 2):
            mc[threads] = median_time(
                lambda n=threads: geosmc.monte_carlo(args.runs, progress=False, threads=n),
                args.mc_repeats,
            )
        per_step = 1e9 / (args.runs * 100_000)
        rows.append(
            (
                f"(e) monte_carlo {args.runs} × 100 s, threads=1",
                mc[1],
                f"{mc[1] / mc[2]:.2f}",
                f"{mc[1] * per_step:.0f}",
            )
        )
        rows.append(
            (
                f"(e) monte_carlo {args.runs} × 100 s, threads=2",
                mc[2],
                "1",
                f"{mc[2] * per_step:.0f}",
            )
        )

    # (g) (h) (i): the batch engine, each timing interleaved with the one it is compared to.
    if not args.skip_batch:
        rows.extend(batch_rows(args.runs, args.mc_repeats))

    print(
        f"medians: (a) of {args.repeats}, (b) (c) of {args.slow_repeats}, (d) of 15 batches, "
        f"(e) (g) (h) (i) of {args.mc_repeats}"
    )
    print("(b) and (c) are run for 10 s (10 000 steps) and multiplied by 10 to compare with 100 s")
    print("ns/step for (c): wall time / 10 000 (the 1 ms steps it replaces), not per RK45 step")
    print(
        "ratio: against geosmc ((a) for (b), (c), (f); GSMC.torque for (d'); threads=2 for (e)); "
        "(g) lanes=1 over lanes='auto'; (i) the controller over the GSMC"
    )
    print("ns/step: wall time per 1 ms step; for (e) wall time / (runs × 100 000 steps)")
    print()
    width = max(len(r[0]) for r in rows)
    print(f"{'benchmark':<{width}}  {'median':>12}  {'ratio':>7}  {'ns/step':>8}")
    print(f"{'-' * width}  {'-' * 12}  {'-' * 7}  {'-' * 8}")
    for name, t, ratio, ns in rows:
        print(f"{name:<{width}}  {fmt_time(t):>12}  {ratio:>7}  {ns:>8}")
    print()
    print(f"GSMC.torque and the numpy law differ by {diff:.1e} (max |Δτ|) at the timed point")
    if mc:
        print(f"Monte Carlo speed-up threads=2 over threads=1: {mc[1] / mc[2]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
