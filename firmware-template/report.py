#!/usr/bin/env python3
"""Footprint and instruction-count report of a firmware run; exits non-zero if a budget fails.

usage: report.py ELF QEMU_OUTPUT [QEMU_OUTPUT ...]

Reads the ELF's section headers (no binutils needed) for .text/.rodata/.data/.bss, the QEMU
outputs for the RESULT / FOOTPRINT / PASS lines, and prints a markdown table: form x module ->
instructions per control step, per recurrent weight, control rate at 168 MHz (one instruction per
cycle). Budgets (issue 6): flash <= 1 MiB, RAM (static + peak stack) <= 192 KiB, whole hierarchy
<= 10.7 M instructions per step, and the firmware printed PASS.
"""
import re
import struct
import sys

FLASH_BUDGET = 1024 * 1024
RAM_BUDGET = 192 * 1024
STEP_BUDGET = 10_700_000
CLOCK_HZ = 168_000_000
FLASH_START, FLASH_END = 0x0800_0000, 0x0810_0000


def sections(path):
    """(name, addr, size, flags, type) of every section of a 32-bit little-endian ELF."""
    data = open(path, "rb").read()
    if data[:4] != b"\x7fELF" or data[4] != 1 or data[5] != 1:
        sys.exit(f"{path}: not a 32-bit little-endian ELF")
    shoff, = struct.unpack_from("<I", data, 0x20)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x2E)
    headers = [struct.unpack_from("<IIIIIIIIII", data, shoff + i * shentsize) for i in range(shnum)]
    strtab = headers[shstrndx]
    names = data[strtab[4]:strtab[4] + strtab[5]]
    out = []
    for h in headers:
        name = names[h[0]:names.index(b"\0", h[0])].decode()
        out.append((name, h[3], h[5], h[2], h[1]))
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    elf, outputs = sys.argv[1], sys.argv[2:]
    alloc = [s for s in sections(elf) if s[3] & 0x2 and s[2] > 0]  # SHF_ALLOC
    size = {name: sz for name, _, sz, _, _ in alloc}
    nobits = {name for name, _, _, _, typ in alloc if typ == 8}
    flash = sum(sz for name, addr, sz, _, _ in alloc if FLASH_START <= addr < FLASH_END) + size.get(".data", 0)
    static_ram = sum(sz for name, addr, sz, _, _ in alloc if not FLASH_START <= addr < FLASH_END)
    text = open(outputs[0]).read()
    all_text = "".join(open(o).read() for o in outputs)
    m = re.search(r"FOOTPRINT static_ram=(\d+) peak_stack=(\d+)", text)
    peak_stack = int(m.group(2)) if m else None
    split = re.search(r"boot_peak_stack=(\d+) control_loop_peak_stack=(\d+)", text)
    ram = static_ram + (peak_stack or 0)
    failures = []

    print("| section | bytes |")
    print("|---|---:|")
    for name in (".vector_table", ".text", ".rodata", ".data", ".bss", ".uninit"):
        print(f"| `{name}` | {size.get(name, 0)} |")
    print(f"| **flash** (vector table + text + rodata + data) | **{flash}** ({flash / 1024:.1f} KiB of 1024) |")
    print(f"| static RAM (data + bss + uninit) | {static_ram} |")
    print(f"| peak stack (painted) | {peak_stack if peak_stack is not None else 'not reported'} |")
    print(f"| **RAM** (static + peak stack) | **{ram}** ({ram / 1024:.1f} KiB of 192) |")
    if split:
        boot, loop = int(split.group(1)), int(split.group(2))
        print(f"| of which: peak stack while decoding the blobs at boot | {boot} |")
        print(f"| of which: peak stack in the control loop (the hierarchy lives in `main`'s frame) | {loop} |")
    print()
    print("| form | module | neurons | recurrent weights | instructions/step (min / mean / max) | per weight | rate at 168 MHz |")
    print("|---|---|---:|---:|---:|---:|---:|")
    hierarchy_max = None
    by_form = {}
    for line in all_text.splitlines():
        r = re.match(r"RESULT form=(\S+) module=(\S+) neurons=(\d+) weights=(\d+) steps=\d+ min=(\d+) mean=(\d+) max=(\d+)", line)
        if not r:
            continue
        form, module, neurons, weights, lo, mean, hi = r.groups()
        weights, hi = int(weights), int(hi)
        per_weight = f"{hi / weights:.2f}" if weights else "–"
        rate = CLOCK_HZ / hi
        rate_text = f"{rate:.1f} Hz" if rate >= 1 else f"{hi / CLOCK_HZ:.1f} s/step"
        print(f"| {form} | {module} | {neurons} | {weights} | {int(lo):,} / {int(mean):,} / {hi:,} | {per_weight} | {rate_text} |")
        if module == "hierarchy" and form == "seeded-q15":
            hierarchy_max = hi
        if weights:
            by_form.setdefault((form, module), {})[int(neurons)] = int(mean)
    pairs = {k: v for k, v in by_form.items() if len(v) >= 2}
    if pairs:
        print()
        print("Marginal cost, from the smallest and largest size N1 < N2 of the same form and module: "
              "per weight = (t2 - t1) / (N2^2 - N1^2) (mean steps).")
        print()
        print("| form | module | sizes | instructions per weight (marginal) |")
        print("|---|---|---|---:|")
        for (form, module), sizes in sorted(pairs.items()):
            n1, n2 = min(sizes), max(sizes)
            marginal = (sizes[n2] - sizes[n1]) / (n2 * n2 - n1 * n1)
            print(f"| {form} | {module} | {n1}, {n2} | {marginal:.2f} |")
    print()
    if flash > FLASH_BUDGET:
        failures.append(f"flash {flash} B > {FLASH_BUDGET} B")
    if peak_stack is None:
        failures.append("no FOOTPRINT line (peak stack unknown)")
    elif ram > RAM_BUDGET:
        failures.append(f"RAM {ram} B > {RAM_BUDGET} B")
    if hierarchy_max is None:
        failures.append("no hierarchy instruction count")
    elif hierarchy_max > STEP_BUDGET:
        failures.append(f"hierarchy {hierarchy_max} instructions/step > {STEP_BUDGET}")
    for o in outputs:
        lines = open(o).read().split()
        if "PASS" not in lines or "FAIL" in lines or "FAIL:" in lines:
            failures.append(f"{o}: the firmware did not PASS")
    if failures:
        for f in failures:
            print(f"BUDGET FAILED: {f}")
        sys.exit(1)
    print(f"budgets met: flash {flash} B <= 1 MiB, RAM {ram} B <= 192 KiB, "
          f"hierarchy {hierarchy_max:,} <= {STEP_BUDGET:,} instructions/step")


if __name__ == "__main__":
    main()
