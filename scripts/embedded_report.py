"""The embedded table: reads what scripts/embedded.sh collected and prints it.

    python3 scripts/embedded_report.py <report dir>

For each board (`<board>.txt`, the firmware's semihosting output, and `<board>.size`) it
prints, per controller and precision, the instructions per controller evaluation and per
closed-loop step, the peak stack of the run's init and of its loop, and the largest
difference from the host's samples (`host.txt`, the same C loop on the host). Rows named
`<controller>+rw` are the same loop on four reaction wheels (the wheels' momentum, the law's
torque with it, the allocation, the step of body and wheels). It exits 1 if the SysTick
calibration does not hold, a run exhausts the stack, or a result is farther from the host
than the tolerance: 1e-5 in f32 (the issue's target), 1e-12 in f64. The last two lines are
the headline numbers: the GSMC's f32 step on the Cortex-M4F with ideal torque, and on four
wheels; then the MEKF's f32 propagation on the Cortex-M4F. Rows named `<controller>+mekf` fly
the law on a MEKF's estimate; the MEKF's calls alone (`mekf` lines: a propagation, a
star-tracker update) are a table of their own.
"""

from __future__ import annotations

import json
import struct
import sys
from pathlib import Path

BOARDS = {
    "mps2-an386": "Cortex-M4F",
    "mps2-an500": "Cortex-M7 (FPv5-D16)",
    "mps2-an505": "Cortex-M33",
}
# The clocks of the cycle estimates (typical parts: STM32F4 at 168 MHz, STM32H7 at 480 MHz).
CLOCK_MHZ = {"Cortex-M4F": 168, "Cortex-M7 (FPv5-D16)": 480}
TOLERANCE = {"f32": 1e-5, "f64": 1e-12}
TARGETS = {"step": 2000, "eval": 1200, "text": 64 * 1024, "ram": 1024, "stack": 4096}
# The firmware's stack (embedded/firmware/sections.ld, STACK_SIZE): a peak that reaches it
# means the run overflowed, and its stack figure is a floor, not a measurement.
STACK_SIZE = 32 * 1024


def value(word: str) -> float:
    """The float whose IEEE bits `word` spells in hex (8 digits f32, 16 f64)."""
    if len(word) == 8:
        return struct.unpack(">f", bytes.fromhex(word))[0]
    return struct.unpack(">d", bytes.fromhex(word))[0]


def states(lines: list[str]) -> dict[tuple[str, str, int], list[str]]:
    out = {}
    for line in lines:
        f = line.split()
        if f and f[0] == "state":
            out[(f[1], f[2], int(f[3]))] = f[4:]
    return out


def parse(path: Path) -> dict:
    lines = path.read_text().splitlines()
    if not lines or lines[-1] != "done":
        raise SystemExit(f"embedded: {path.name} did not finish: {lines[-1:]}")
    rows: dict[tuple[str, str], dict] = {}
    calib = []
    mekf: dict[tuple[str, str], tuple[int, int]] = {}
    for line in lines:
        f = line.split()
        if f[0] == "calib":
            calib.append((int(f[1]), int(f[2])))
        elif f[0] == "mekf":
            mekf[(f[1], f[2])] = (int(f[3]), int(f[4]))
        elif f[0] in ("eval", "step", "stack", "initstack"):
            rows.setdefault((f[1], f[2]), {})[f[0]] = (int(f[3]), int(f[4]))
    return {"calib": calib, "rows": rows, "states": states(lines), "mekf": mekf}


def size(path: Path) -> tuple[int, int, int]:
    """text, data and bss of an image, from `arm-none-eabi-size`."""
    text, data, bss = path.read_text().split()[:3]
    return int(text), int(data), int(bss)


def per_tick(calib: list[tuple[int, int]], board: str) -> int:
    """Instructions per SysTick tick, checked on every loop of known length: each must
    give the same whole number (the counts include a call and two register reads, a few
    instructions, well below one tick)."""
    ratios = {round(n / t) for n, t in calib}
    worst = max(abs(n - t * round(n / t)) for n, t in calib)
    if len(ratios) != 1 or worst > 40:
        raise SystemExit(f"embedded: {board}: the SysTick calibration does not hold: {calib}")
    return ratios.pop()


def main(folder: Path) -> int:
    host = states((folder / "host.txt").read_text().splitlines())
    failed = []
    headline = None
    on_wheels = None
    print(
        "| board | controller | precision | instructions / evaluation | "
        "instructions / closed-loop step | peak stack, init (B) | peak stack, loop (B) | "
        "max abs diff from host | bit-identical samples |"
    )
    print("|---|---|---|---:|---:|---:|---:|---:|---:|")
    sizes = {}
    estimates = []
    filters = []
    for board, cpu in BOARDS.items():
        path = folder / f"{board}.txt"
        if not path.exists():
            continue
        run = parse(path)
        k = per_tick(run["calib"], board)
        text, data, bss = size(folder / f"{board}.measure.size")
        flight = size(folder / f"{board}.flight.size")[0]
        peak = max(max(r["stack"][1], r["initstack"][1]) for r in run["rows"].values())
        sizes[board] = (cpu, k, flight, text, data, bss, peak)
        for (precision, call), (calls, t) in sorted(run["mekf"].items()):
            filters.append((cpu, precision, call, t * k / calls))
        for (precision, name), r in run["rows"].items():
            ev = r["eval"][1] * k / r["eval"][0]
            st = r["step"][1] * k / r["step"][0]
            keys = [key for key in run["states"] if key[:2] == (precision, name)]
            diff, same = 0.0, 0
            for key in keys:
                a, b = run["states"][key], host.get(key)
                if b is None:
                    failed.append(f"{board} {precision} {name}: sample {key[2]} not on the host")
                    continue
                same += a == b
                diff = max(diff, max(abs(value(x) - value(y)) for x, y in zip(a, b, strict=True)))
            if diff > TOLERANCE[precision] or not keys:
                failed.append(f"{board} {precision} {name}: {diff:.3g} from the host")
            if max(r["stack"][1], r["initstack"][1]) >= STACK_SIZE:
                failed.append(
                    f"{board} {precision} {name}: the stack overflowed its {STACK_SIZE} B"
                )
            print(
                f"| {cpu} | {name} | {precision} | {ev:,.0f} | {st:,.0f} | "
                f"{r['initstack'][1]:,} | {r['stack'][1]:,} | {diff:.2g} | {same}/{len(keys)} |"
            )
            mix_path = folder / f"{board}.mix.json"
            if cpu in CLOCK_MHZ and mix_path.exists():
                mix = json.loads(mix_path.read_text())
                row = [cpu, name, precision]
                for kind, measured in (("eval", ev), ("step", st)):
                    m = mix[f"{kind} {precision} {name}"]
                    cpi = m["cycles"] / m["instructions"]
                    cycles = cpi * measured
                    us = cycles / CLOCK_MHZ[cpu]
                    row += [cpi, cycles, us]
                estimates.append(row)
            if (cpu, name, precision) == ("Cortex-M4F", "gsmc", "f32"):
                headline = st
            if (cpu, name, precision) == ("Cortex-M4F", "gsmc+rw", "f32"):
                on_wheels = st
    if filters:
        print()
        print("The MEKF's calls alone (embedded/firmware/main.c, mekf_calls):")
        print()
        print("| board | precision | call | instructions / call |")
        print("|---|---|---|---:|")
        for cpu, precision, call, per in filters:
            print(f"| {cpu} | {precision} | {call} | {per:,.0f} |")
    print()
    print(
        "| board | instructions per SysTick tick (calibrated) | text, f32 flight image (B) | "
        "text, f32 + f64 image (B) | data (B) | bss (B) | peak stack (B) |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|")
    for cpu, k, flight, text, data, bss, stack in sizes.values():
        print(f"| {cpu} | {k} | {flight:,} | {text:,} | {data:,} | {bss:,} | {stack:,} |")
    if estimates:
        print()
        print(
            "Estimates, not measurements: cycles = measured instructions x the cycles per "
            "instruction of the traced mix (scripts/embedded_mix.py: loads 2, VDIV/VSQRT 14, "
            "taken branches +2, ...); the M7 row uses the M4 model (the M7 dual-issues: "
            "likely fewer)."
        )
        print()
        print(
            "| board | controller | precision | CPI, evaluation | cycles / evaluation | "
            "µs / evaluation | CPI, step | cycles / step | µs / step | share of a 1 kHz period |"
        )
        print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|")
        for cpu, name, precision, c1, y1, u1, c2, y2, u2 in estimates:
            print(
                f"| {cpu} @ {CLOCK_MHZ[cpu]} MHz | {name} | {precision} | {c1:.2f} | {y1:,.0f} | "
                f"{u1:.1f} | {c2:.2f} | {y2:,.0f} | {u2:.1f} | {u2 / 10:.2f} % |"
            )
    for line in failed:
        print(f"embedded: FAILED {line}", file=sys.stderr)
    if headline is None:
        print("embedded: no Cortex-M4F GSMC f32 measurement", file=sys.stderr)
        return 1
    print(f"embedded: {headline:,.0f} instructions per closed-loop step (GSMC, f32, Cortex-M4F)")
    if on_wheels is None:
        print("embedded: no Cortex-M4F GSMC f32 measurement on wheels", file=sys.stderr)
        return 1
    print(
        f"embedded: {on_wheels:,.0f} instructions per closed-loop step on four reaction wheels "
        "(GSMC, f32, Cortex-M4F)"
    )
    mekf = {(cpu, p, c): per for cpu, p, c, per in filters}
    if ("Cortex-M4F", "f32", "propagate") in mekf:
        print(
            f"embedded: {mekf[('Cortex-M4F', 'f32', 'propagate')]:,.0f} instructions per MEKF "
            "propagation (f32, Cortex-M4F)"
        )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
