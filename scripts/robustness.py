"""Robustness studies of issue 5, run in full here and in reduced form in the tests.

    python scripts/robustness.py [--runs 1000] [--out results/robustness.json]

1. Almost-global convergence: ``runs`` starts with q(0) uniform on S³, ω(0) uniform in the
   1 rad/s ball, q_d(0) uniform on S³, M̂ = M (thm1's setting), for the paper's constant
   ω_d and for a sinusoidal ω_d; both controllers. Reports the fraction that reaches
   ‖q_e − 1̄‖ < 1e-3 by T = 200 s (slow starts near −1̄ need more than the paper's 100 s),
   the distribution of settle time and energy, and every run that does not converge with
   its initial q0,e (thm1 predicts only starts near q_e = −1̄).
2. Unwinding from q0,e = −0.9: the angle travelled ∫‖ω_e‖ dt for each sign mode.
3. Chattering under the paper's noise from the Table 1 start (q0,e = 0): switches of h and
   total variation of τ for "memoryless" and "hysteresis" with δ ∈ {0.05, 0.1, 0.2, 0.4}.
4. Actuator limits and a constant disturbance.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import geosmc
from geosmc import lie

SINUSOID = {"omega_d_amplitude": [0.05, -0.05, 0.0], "omega_d_frequency": 0.2}


def initial_q0e(res: geosmc.MonteCarloResult) -> np.ndarray:
    """q0,e(0) of each run: the scalar part of q_d(0)⁻¹ ⊗ q(0)."""
    pairs = zip(res["q0"], res["q_d0"], strict=True)
    return np.array([lie.qmul(lie.qinv(qd), q)[0] for q, qd in pairs])


#: The horizon of the almost-global study (s).
HORIZON = 200.0


def almost_global(runs: int, seed: int = 0) -> dict:
    out = {}
    for reference, extra in (("constant", {}), ("sinusoid", SINUSOID)):
        for controller in ("gsmc", "euclidean_smc"):
            t0 = time.perf_counter()
            res = geosmc.monte_carlo(
                runs,
                controller=controller,
                inertia_spread=0.0,
                q0="random",
                q_d0="random",
                omega0_max=1.0,
                seed=seed,
                progress=False,
                t_final=HORIZON,
                **extra,
            )
            seconds = time.perf_counter() - t0
            q0e = initial_q0e(res)
            bad = ~res.converged
            settle = res["t_last_q_err_above_0.01"][~bad]
            energy = res["energy_final"][~bad]
            out[f"{controller}/{reference}"] = {
                "runs": runs,
                "seconds": seconds,
                "converged_fraction": float(res.converged.mean()),
                "not_converged": [
                    {
                        "index": int(i),
                        "q0e_initial": float(q0e[i]),
                        "omega0_norm": float(np.linalg.norm(res["omega0"][i])),
                        "q_err_final": float(res["q_err_final"][i]),
                    }
                    for i in np.flatnonzero(bad)
                ],
                "settle_0.01_percentiles_s": dict(
                    zip(
                        ("p50", "p90", "p99", "max"),
                        np.percentile(settle, [50, 90, 99, 100]).tolist(),
                        strict=True,
                    )
                ),
                "energy_percentiles": dict(
                    zip(
                        ("p50", "p90", "p99", "max"),
                        np.percentile(energy, [50, 90, 99, 100]).tolist(),
                        strict=True,
                    )
                ),
            }
    return out


def unwinding_start() -> np.ndarray:
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    return np.concatenate([[-0.9], np.sqrt(1 - 0.81) * axis])


def unwinding() -> dict:
    out = {"geodesic_deg": float(np.degrees(2 * np.arccos(0.9)))}
    for mode in ("none", "memoryless", "hysteresis"):
        res = geosmc.monte_carlo(
            1, q0=unwinding_start(), inertia_spread=0.0, sign_mode=mode, progress=False
        )
        out[mode] = {
            "travel_deg": float(np.degrees(res["travel"][0])),
            "attitude_err_final": float(res["attitude_err_final"][0]),
        }
    return out


def chattering(runs: int = 16) -> dict:
    out = {}
    cases = [("memoryless", 0.1)] + [("hysteresis", d) for d in (0.05, 0.1, 0.2, 0.4)]
    for mode, delta in cases:
        res = geosmc.monte_carlo(
            runs,
            scenario="noisy",
            q0=geosmc.TABLE1["q0"],
            inertia_spread=0.0,
            sign_mode=mode,
            hysteresis=delta,
            progress=False,
        )
        key = mode if mode == "memoryless" else f"hysteresis/{delta}"
        out[key] = {
            "switches_median": float(np.median(res["switches"])),
            "switches_max": float(res["switches"].max()),
            "tau_variation_median": float(np.median(res["tau_variation"])),
            "attitude_err_final_max": float(res["attitude_err_final"].max()),
        }
    return out


def limits() -> dict:
    out = {}
    for controller in ("gsmc", "euclidean_smc"):
        for tau_max in (None, 0.05, 0.2):
            for dist in (None, [0.0, 0.0, 0.01], [0.02, -0.01, 0.01]):
                r = geosmc.simulate(
                    controller,
                    "ideal",
                    tau_max=tau_max,
                    disturbance=dist,
                    t_final=200.0,
                    record_every=100,
                )
                out[f"{controller}/tau_max={tau_max}/d={dist}"] = {
                    "q_err_final": float(r.q_err[-1]),
                    "q_err_at_100s": float(r.q_err[np.searchsorted(r.t, 100.0)]),
                    "max_abs_tau": float(np.abs(r.tau).max()),
                    "max_norm_omega": float(np.linalg.norm(r.omega, axis=1).max()),
                }
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=1000)
    p.add_argument("--out", default="results/robustness.json")
    args = p.parse_args()
    report = {
        "almost_global": almost_global(args.runs),
        "unwinding": unwinding(),
        "chattering": chattering(),
        "limits": limits(),
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(report, indent=2))
    print(json.dumps(report, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
