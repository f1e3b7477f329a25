"""The instruction mix behind the embedded cycle estimates.

    qemu-system-arm ... -singlestep -d exec,nochain -D /dev/stdout -kernel fw.elf \\
        | python3 scripts/embedded_mix.py fw.elf semihosting.txt > mix.json

The MIX build of the firmware (embedded/firmware/main.c) calls mix_mark() around each group
of controller evaluations and of closed-loop steps; its semihosting output names the groups
in order (`eval` and `step` lines). With -singlestep every translation block is one
instruction, so the exec trace lists every executed instruction's address. Each is
classified from the image's disassembly, and a branch is taken when the next address is not
the following instruction.

The cycle model is an estimate for a Cortex-M4F (Cortex-M4 Technical Reference Manual,
"Processor instruction timings", rounded): 1 cycle per instruction, loads 2, a multiple
load or store 1 + one per word, VDIV / VSQRT 14, SDIV / UDIV 7 (2-12), VMLA-class
multiply-accumulates 3, and 2 more for the pipeline refill after a taken branch. Wait
states, bus contention and the M7's dual issue are not modelled.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys

LINE = re.compile(r"^\s*([0-9a-f]+):\s+((?:[0-9a-f]{4}\s?)+)\s+(\S+)\s*(.*)$")
TRACE = re.compile(r"\[[0-9a-f]+/([0-9a-f]+)/")
REFILL = 2


def words(operands: str) -> int:
    """Words moved by a multiple load/store: its register list, ranges expanded, d = 2."""
    regs = re.search(r"\{([^}]*)\}", operands)
    if not regs:
        return 1
    n = 0
    for part in regs.group(1).split(","):
        part = part.strip()
        width = 2 if part.startswith("d") else 1
        if "-" in part:
            lo, hi = (int(re.sub(r"\D", "", x)) for x in part.split("-"))
            n += width * (hi - lo + 1)
        else:
            n += width
    return n


def classify(mnemonic: str, operands: str) -> tuple[str, int]:
    """(class, cycles before any refill) of one instruction."""
    m = mnemonic.split(".")[0].lower()
    base = re.sub(r"(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)$", "", m)
    if base in ("vdiv", "vsqrt"):
        return "fp divide/sqrt", 14
    if base in ("sdiv", "udiv"):
        return "integer divide", 7
    if base in ("vmla", "vmls", "vnmla", "vnmls", "vfma", "vfms", "vfnma", "vfnms"):
        return "fp multiply-accumulate", 3
    if base in ("pop", "vpop", "push", "vpush") or re.match(r"^v?(ldm|stm)", base):
        return "load/store multiple", 1 + words(operands)
    if base.startswith(("ldr", "vldr")):
        return "load", 3 if base.startswith("ldrd") else 2
    if base.startswith(("str", "vstr")):
        return "store", 1
    if base.startswith("v"):
        return "fp other", 1
    if base in ("b", "bl", "bx", "blx", "cbz", "cbnz", "tbb", "tbh"):
        return "branch", 1
    return "integer other", 1


def disassembly(elf: str) -> dict[int, tuple[int, str, int]]:
    """address -> (size in bytes, class, cycles)."""
    out = {}
    text = subprocess.run(
        ["arm-none-eabi-objdump", "-d", "--show-raw-insn", elf],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    for line in text.splitlines():
        m = LINE.match(line)
        if m:
            addr, raw, mnemonic, operands = m.groups()
            size = 2 * len(raw.split())
            cls, cycles = classify(mnemonic, operands)
            out[int(addr, 16)] = (size, cls, cycles)
    return out


def main(elf: str, semihosting: str) -> int:
    code = disassembly(elf)
    nm = subprocess.run(["arm-none-eabi-nm", elf], capture_output=True, text=True, check=True)
    mark = next(int(f.split()[0], 16) for f in nm.stdout.splitlines() if f.endswith(" mix_mark"))
    counts: list[dict] = []
    current = None
    prev = None
    for line in sys.stdin:
        m = TRACE.search(line)
        if not m:
            continue
        pc = int(m.group(1), 16) & ~1
        if prev is not None and current is not None:
            size, cls, cycles = code.get(prev, (2, "integer other", 1))
            taken = pc != prev + size
            current["instructions"] += 1
            current["cycles"] += cycles + (REFILL if taken else 0)
            current["mix"][cls] = current["mix"].get(cls, 0) + 1
            if taken and cls == "branch":
                current["mix"]["taken branch"] = current["mix"].get("taken branch", 0) + 1
        if pc == mark:
            if current is None:
                current = {"instructions": 0, "cycles": 0, "mix": {}}
            else:
                counts.append(current)
                current = None
        prev = pc
    # Read once the trace has ended, that is once QEMU has written all its output.
    groups = [
        line.split()[:4]
        for line in open(semihosting).read().splitlines()
        if line.startswith(("eval ", "step "))
    ]
    if len(counts) != len(groups):
        print(
            f"embedded_mix: {len(counts)} groups in the trace, {len(groups)} named", file=sys.stderr
        )
        return 1
    out = {}
    for (kind, precision, name, n), c in zip(groups, counts, strict=True):
        n = int(n)
        out[f"{kind} {precision} {name}"] = {
            "instructions": c["instructions"] / n,
            "cycles": c["cycles"] / n,
            "mix": {k: v / n for k, v in sorted(c["mix"].items())},
        }
    json.dump(out, sys.stdout, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
