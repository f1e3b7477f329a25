"""The ``geosmc`` command line: ``geosmc reproduce --out DIR``, ``geosmc benchmark --out DIR``
and ``geosmc demo``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from geosmc import RigidBody, lie
from geosmc.simulation import PAPER_INERTIA


def demo(t_final: float = 10.0, dt: float = 1e-3) -> int:
    """Integrate the torque-free body of eq:M and print what the integrator conserved."""
    body = RigidBody(PAPER_INERTIA)
    u = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
    q = np.concatenate([[0.0], u])
    omega = np.array([0.3, -0.2, 0.5])
    tau = np.zeros(3)

    def invariants(q: np.ndarray, w: np.ndarray) -> tuple[float, np.ndarray]:
        h = PAPER_INERTIA @ w
        return 0.5 * float(w @ h), lie.rotation(q) @ h

    e0, h0 = invariants(q, omega)
    steps = round(t_final / dt)
    for _ in range(steps):
        q, omega = body.step(q, omega, tau, dt)
    e1, h1 = invariants(q, omega)
    de = abs(e1 - e0) / e0
    dh = float(np.linalg.norm(h1 - h0) / np.linalg.norm(h0))
    dn = abs(float(np.linalg.norm(q)) - 1.0)
    print(f"torque-free rigid body, inertia eq:M, {steps} RK4 steps of {dt:g} s ({t_final:g} s)")
    print(f"  kinetic energy          relative drift {de:.2e}  (want < 1e-10)")
    print(f"  inertial ang. momentum  relative drift {dh:.2e}  (want < 1e-10)")
    print(f"  | |q| - 1 |                            {dn:.2e}  (want < 1e-12)")
    ok = de < 1e-10 and dh < 1e-10 and dn < 1e-12
    print("all checks held" if ok else "A CHECK FAILED")
    return 0 if ok else 1


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="geosmc", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p_rep = sub.add_parser("reproduce", help="run §5 of the paper: figures and summary")
    p_rep.add_argument("--out", default="results", help="output folder (default: results)")
    p_rep.add_argument("--t-final", type=float, default=100.0)
    p_rep.add_argument("--dt", type=float, default=1e-3)
    p_rep.add_argument("--seed", type=int, default=0, help="seed of the measurement noise")
    p_rep.add_argument("--no-plots", action="store_true", help="skip the figures")
    p_bench = sub.add_parser(
        "benchmark", help="every controller on every scenario: tables, verdicts, figures"
    )
    p_bench.add_argument("--out", default="benchmark", help="output folder (default: benchmark)")
    p_bench.add_argument(
        "--runs", type=int, default=None, help="random starts (default: 200, 32 with --quick)"
    )
    p_bench.add_argument(
        "--controllers", default=None, help="comma-separated names (default: all of them)"
    )
    p_bench.add_argument("--quick", action="store_true", help="fewer random starts, short GIF")
    p_bench.add_argument("--seed", type=int, default=0, help="seed of noise and random starts")
    p_bench.add_argument("--no-plots", action="store_true", help="skip the figures")
    p_demo = sub.add_parser("demo", help="integrate the torque-free body and check invariants")
    p_demo.add_argument("--t-final", type=float, default=10.0)
    p_demo.add_argument("--dt", type=float, default=1e-3)
    args = parser.parse_args(argv)
    if args.command == "reproduce":
        from geosmc.reproduce import reproduce

        reproduce(
            args.out, t_final=args.t_final, dt=args.dt, seed=args.seed, plots=not args.no_plots
        )
        return 0
    if args.command == "benchmark":
        from geosmc.benchmark import benchmark

        names = None if args.controllers is None else args.controllers.split(",")
        try:
            summary = benchmark(
                args.out,
                runs=args.runs,
                controllers=names,
                quick=args.quick,
                seed=args.seed,
                plots=not args.no_plots,
            )
        except ValueError as e:
            parser.error(str(e))
        meta = summary["meta"]
        for scenario, lines in summary["verdicts"].items():
            print(f"{scenario}:")
            for line in lines:
                print("  " + line.replace("**", ""))
        print(
            f"geosmc benchmark: {len(meta['controllers'])} controllers × "
            f"{len(summary['tables'])} scenarios in {meta['total_seconds']:.1f} s "
            f"(simulation {meta['simulation_seconds']:.1f} s); wrote {args.out}/benchmark.md"
        )
        return 0
    if args.command == "demo":
        return demo(args.t_final, args.dt)
    return 2


if __name__ == "__main__":
    sys.exit(main())
