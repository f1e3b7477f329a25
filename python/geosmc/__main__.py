"""The ``geosmc`` command line: ``geosmc reproduce --out DIR``, ``geosmc benchmark --out DIR``
and ``geosmc demo``."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np

from geosmc import RigidBody, __version__, _core, lie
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

    # The time grid of every run (the core's rule, as `reproduce` and `simulate` apply it):
    # a `t_final` that is not a whole number of steps `dt`, or too many steps, is refused.
    steps = _core.steps(t_final, dt)
    e0, h0 = invariants(q, omega)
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


def _positive(text: str) -> float:
    """An argparse type: a finite number > 0."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return x


def _count(low: int) -> Any:
    """An argparse type: an integer >= ``low``."""

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
        if n < low:
            raise argparse.ArgumentTypeError(f"must be an integer >= {low}, got {text!r}")
        return n

    return parse


#: The exit codes of every command.
EXIT_CODES = """exit codes: 0 done; 1 a check failed (demo); 2 a usage error (a bad option or value,
an output folder that cannot be written); 130 interrupted (Ctrl-C)."""


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors on one line, as every other usage error of the command
    line (the usage itself is one ``--help`` away)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="geosmc",
        description=__doc__,
        epilog=EXIT_CODES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"geosmc {__version__}")
    # The metavar names the commands in the one-line error of a bare `geosmc`.
    sub = parser.add_subparsers(dest="command", required=True, metavar="{reproduce,benchmark,demo}")
    p_rep = sub.add_parser(
        "reproduce",
        help="run §5 of the paper: figures and summary",
        description="Runs the four scenarios of Table 1 (ideal, M̂ = 1.3 M, M̂ = 0.7 M, noisy) "
        "for the GSMC and the Euclidean baseline and writes Fig. 1-4, summary.md and "
        "summary.json, each claim of §5 marked held or not held.",
        epilog=EXIT_CODES,
    )
    p_rep.add_argument("--out", default="results", help="output folder (default: results)")
    p_rep.add_argument(
        "--t-final", type=_positive, default=100.0, help="length of each run, s (default: 100)"
    )
    p_rep.add_argument("--dt", type=_positive, default=1e-3, help="sample time, s (default: 1e-3)")
    p_rep.add_argument(
        "--seed", type=_count(0), default=0, help="seed of the measurement noise (default: 0)"
    )
    p_rep.add_argument("--no-plots", action="store_true", help="skip the figures")
    p_bench = sub.add_parser(
        "benchmark",
        help="every controller on every scenario: tables, verdicts, figures",
        description="Runs every controller on every scenario of the benchmark (and random "
        "starts) and writes benchmark.md, benchmark.json and the figures.",
        epilog=EXIT_CODES,
    )
    p_bench.add_argument("--out", default="benchmark", help="output folder (default: benchmark)")
    p_bench.add_argument(
        "--runs", type=_count(1), default=None, help="random starts (default: 200, 32 with --quick)"
    )
    p_bench.add_argument(
        "--controllers", default=None, help="comma-separated names (default: all of them)"
    )
    p_bench.add_argument("--quick", action="store_true", help="fewer random starts, short GIF")
    p_bench.add_argument(
        "--seed", type=_count(0), default=0, help="seed of noise and random starts (default: 0)"
    )
    p_bench.add_argument("--no-plots", action="store_true", help="skip the figures")
    p_demo = sub.add_parser(
        "demo",
        help="integrate the torque-free body and check invariants",
        description="Integrates the torque-free body of eq:M with RK4 and checks that energy, "
        "inertial angular momentum and |q| are conserved.",
        epilog=EXIT_CODES,
    )
    p_demo.add_argument(
        "--t-final", type=_positive, default=10.0, help="length of the run, s (default: 10)"
    )
    p_demo.add_argument("--dt", type=_positive, default=1e-3, help="step, s (default: 1e-3)")
    return parser


def _run(args: argparse.Namespace) -> int:
    if args.command == "reproduce":
        from geosmc.reproduce import reproduce

        reproduce(
            args.out, t_final=args.t_final, dt=args.dt, seed=args.seed, plots=not args.no_plots
        )
        return 0
    if args.command == "benchmark":
        from geosmc.benchmark import benchmark

        # "gsmc, quaternion_pd" is the list a user means: names are stripped.
        names = (
            None if args.controllers is None else [n.strip() for n in args.controllers.split(",")]
        )
        summary = benchmark(
            args.out,
            runs=args.runs,
            controllers=names,
            quick=args.quick,
            seed=args.seed,
            plots=not args.no_plots,
        )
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
    return demo(args.t_final, args.dt)


def main(argv: Sequence[str] | None = None) -> int:
    """The command line; returns the exit code (see :data:`EXIT_CODES`)."""
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        return _run(args)
    except (ValueError, OSError) as e:
        # A value the core refused (the message names it) or an output that cannot be
        # written: a usage error, one line, exit 2.
        parser.exit(2, f"geosmc {args.command}: error: {e}\n")
    except KeyboardInterrupt:
        print(f"geosmc {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
