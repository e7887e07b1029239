#!/usr/bin/env python3
"""Merges one run's measurements into the "Host performance vs ReservoirPy" section of
BENCHMARKS.md (called by bench/compare.sh; standard library only).

Inputs: criterion's per-sample files (<criterion dir>/**/new/{benchmark,sample}.json), the case 4
JSON of the `case4_train` bench, the ReservoirPy JSON files (one per BLAS thread count) and a
machine/versions JSON written by compare.sh. Every figure is the median over samples (criterion:
each sample's mean time per iteration; timing harnesses: each repeat) with its interquartile range.
"""

import argparse
import glob
import json
import os
import statistics

SECTION = "## Host performance vs ReservoirPy"
SIZES = [(300, 8, "OA"), (800, 8, "GS"), (1200, 20, "S&CM")]


def quartiles(xs):
    xs = sorted(xs)
    if len(xs) == 1:
        return xs[0], xs[0], xs[0]
    q = statistics.quantiles(xs, n=4, method="inclusive")
    return q[0], statistics.median(xs), q[2]


class Fig:
    """A time in seconds with its spread."""

    def __init__(self, samples, per=1.0):
        self.samples = [s / per for s in samples]
        self.q1, self.med, self.q3 = quartiles(self.samples)
        self.n = len(samples)

    def us(self):
        return (
            f"{self.med * 1e6:,.1f} µs (IQR {self.q1 * 1e6:,.1f}–{self.q3 * 1e6:,.1f}, "
            f"min {min(self.samples) * 1e6:,.1f}, n={self.n})"
        )

    def s(self):
        return f"{self.med:,.3f} s (IQR {self.q1:,.3f}–{self.q3:,.3f}, min {min(self.samples):,.3f}, n={self.n})"


def load_criterion(root):
    out = {}
    for bench in glob.glob(os.path.join(root, "**", "new", "benchmark.json"), recursive=True):
        d = os.path.dirname(bench)
        with open(bench) as f:
            b = json.load(f)
        with open(os.path.join(d, "sample.json")) as f:
            s = json.load(f)
        per_iter = [t / i * 1e-9 for t, i in zip(s["times"], s["iters"])]
        out[b["full_id"]] = Fig(per_iter)
    return out


def load_results(path):
    if not path or not os.path.exists(path):
        return {}, {}
    with open(path) as f:
        doc = json.load(f)
    return doc.get("meta", {}), {r["name"]: Fig(r["samples"]) for r in doc["results"]}


def ratio(a, b):
    return a.med / b.med if a and b else None


def fmt_ratio(r):
    return "—" if r is None else f"{r:,.2f}×"


def verdict(value, goal, higher_is_better=True):
    if value is None:
        return "not measured"
    ok = value >= goal if higher_is_better else value <= goal
    return "**met**" if ok else "missed"


def build(args):
    crit = load_criterion(args.criterion)
    native = load_criterion(args.criterion_native) if args.criterion_native else {}
    _, case4 = load_results(args.case4)
    py = {}
    py_meta = {}
    for path in args.python:
        meta, res = load_results(path)
        t = meta.get("blas_threads", "?")
        py_meta[t] = meta
        for k, v in res.items():
            py[(t, k)] = v
    with open(args.machine) as f:
        machine = json.load(f)
    one = "1"
    two = "2"

    def rpy(name, threads=one):
        return py.get((threads, name))

    lines = [SECTION, ""]
    lines += [
        f"Measured {machine['date']} by `bench/compare.sh` (one command; rerun it to refresh this section).",
        "",
        f"* Machine: {machine['cpu']}, {machine['cores']} cores, L2 {machine.get('l2', '?')}, "
        f"L3 {machine.get('l3', '?')}; {machine['kernel']}; load average before/after the run: "
        f"{machine.get('load_before', '?')} / {machine.get('load_after', '?')}.",
        f"* Rust: {machine['rustc']}, `--release` bench profile, default target (x86-64 baseline, SSE2; "
        f"RUSTFLAGS={machine.get('rustflags') or 'unset'}). criterion 0.5; reservoir-infer / reservoir-train 0.1.0.",
        f"* Python {next(iter(py_meta.values()), {}).get('python', '?')}, ReservoirPy "
        f"{next(iter(py_meta.values()), {}).get('reservoirpy', '?')}, numpy "
        f"{next(iter(py_meta.values()), {}).get('numpy', '?')}, scipy "
        f"{next(iter(py_meta.values()), {}).get('scipy', '?')} (pinned in `bench/compare.sh`); BLAS threads "
        "set with OMP_NUM_THREADS/OPENBLAS_NUM_THREADS.",
        "* Figures are medians with the interquartile range (and minimum) over samples (criterion samples, "
        "or repeats of the seconds-long cases). Ratios compare medians measured in this same run.",
        "* **Clocks**: every one-thread figure, Rust and Python alike, is *thread CPU time* (the time the "
        "thread actually ran: `CLOCK_THREAD_CPUTIME_ID` through criterion's custom measurement, "
        "`time.thread_time()` in Python), so time-slicing by other jobs drops out; contention for caches and "
        "memory bandwidth does not. Two-thread figures (ReservoirPy with 2 BLAS threads, modrc's two-core "
        "split) are wall clock and suffer from the shared machine most.",
        "* **Caveat**: the machine has 2 cores and was shared with other builds and benchmarks while this "
        "ran (see the load averages); absolute numbers are noisy, two-thread figures most of all.",
        "* Networks: the paper's definitions (seeded; spectral-radius scale from the circular law), dense "
        "stored weights. ReservoirPy gets the same sizes, leak rates and connection fractions, with W "
        "passed as a dense array (its fastest setup) and, for reference, its default CSR W. Its float32 "
        "runs re-cast the node states to float32 after initialisation (0.4.2 starts them as float64, "
        "which would silently promote every product). modrc runs include the normalisation of raw inputs "
        "(eq. 5) and the full readout on `[u; x; y_prev; 1]`; ReservoirPy's Ridge reads `x` only.",
        "",
    ]

    # Case 1.
    lines += ["### Case 1 — one state update + readout, one module, per step", ""]
    lines += ["| neurons/inputs | implementation | time per step | modrc f32 faster by |", "|---|---|---|---|"]
    goals = []
    for n, m, label in SIZES:
        base = crit.get(f"case1/modrc-dense-f32/{n}")
        rows = [
            ("modrc dense f32, 1 core", base),
            ("modrc dense Q15 (UniformQ15 scheme), 1 core", crit.get(f"case1/modrc-dense-q15/{n}")),
            ("modrc dense Q15, 2 cores (rows split)", crit.get(f"case1/modrc-2core-q15/{n}")),
            ("modrc dense f32, 1 core, `-C target-cpu=native`", native.get(f"case1/modrc-dense-f32/{n}")),
            ("modrc dense Q15, 1 core, `-C target-cpu=native`", native.get(f"case1/modrc-dense-q15/{n}")),
            ("modrc dense Q15, 2 cores, `-C target-cpu=native`", native.get(f"case1/modrc-2core-q15/{n}")),
            ("reservoir-infer 0.1.0 f32 (nalgebra)", crit.get(f"case1/reservoir-infer-f32/{n}")),
            ("reservoir-infer 0.1.0 f64", crit.get(f"case1/reservoir-infer-f64/{n}")),
            ("ReservoirPy dense W f64, 1 BLAS thread", rpy(f"reservoirpy/dense/f64/{n}x{m}")),
            ("ReservoirPy dense W f32, 1 BLAS thread", rpy(f"reservoirpy/dense/f32/{n}x{m}")),
            ("ReservoirPy default CSR W f64, 1 BLAS thread", rpy(f"reservoirpy/csr/f64/{n}x{m}")),
            ("ReservoirPy dense W f64, 2 BLAS threads", rpy(f"reservoirpy/dense/f64/{n}x{m}", two)),
            ("ReservoirPy dense W f32, 2 BLAS threads", rpy(f"reservoirpy/dense/f32/{n}x{m}", two)),
        ]
        for name, fig in rows:
            if fig is None:
                continue
            lines.append(f"| {n}/{m} ({label}) | {name} | {fig.us()} | {fmt_ratio(ratio(fig, base))} |")
        candidates = [f for name, f in rows if f and name.startswith("ReservoirPy dense")]
        best_py = min(candidates, key=lambda f: f.med) if candidates else None
        best_modrc = min([f for name, f in rows if f and name.startswith("modrc")], key=lambda f: f.med, default=None)
        goals.append((n, ratio(best_py, base), ratio(best_py, best_modrc)))
    lines.append("")

    # Case 5.
    lines += ["### Case 5 — the machine's limits for case 1", ""]
    axpy = next((v for k, v in crit.items() if k.startswith("machine/axpy-l1/")), None)
    axpy_n = int(next((k for k in crit if k.startswith("machine/axpy-l1/")), "x/x/1024").split("/")[-1])
    madd_rate = (axpy_n * 64) / axpy.med if axpy else None
    axpy_native = native.get(f"machine/axpy-l1/{axpy_n}")
    native_madd = (axpy_n * 64) / axpy_native.med if axpy_native else None
    if madd_rate:
        lines.append(
            f"The dense kernel's inner loop on L1-resident data runs {madd_rate / 1e9:,.2f} G multiply-adds/s "
            f"(`machine/axpy-l1`, {axpy.us()} per 64×{axpy_n}); that is the compute bound below. For scale, the "
            f"nominal peak of one core is {machine.get('nominal_fma', '?')} (AVX-512 FMA, which the summation "
            "contract — separate multiply and add — and the default target do not use)."
        )
        if native_madd:
            lines.append(
                f"Built with `-C target-cpu=native` the same loop runs {native_madd / 1e9:,.2f} G multiply-adds/s "
                "(wider SIMD, still separate multiply and add: Rust never contracts to FMA, so the bits are unchanged)."
            )
        lines.append("")
    lines += [
        "| neurons | weights | bytes streamed | read bandwidth at that size | bandwidth bound | compute bound | modrc | × bandwidth bound | × compute bound |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    bound_1200 = None
    for n, _, _ in SIZES:
        for form, width, key, stream, src in (
            ("f32", 4, f"case1/modrc-dense-f32/{n}", f"machine/stream/{n * n * 4}", crit),
            ("Q15", 2, f"case1/modrc-dense-q15/{n}", f"machine/stream/{n * n * 2}", crit),
            ("Q15, 2 cores (½ each)", 2, f"case1/modrc-2core-q15/{n}", f"machine/stream/{n * n}", crit),
            ("f32, native", 4, f"case1/modrc-dense-f32/{n}", f"machine/stream/{n * n * 4}", native),
            ("Q15, native", 2, f"case1/modrc-dense-q15/{n}", f"machine/stream/{n * n * 2}", native),
            ("Q15, 2 cores, native", 2, f"case1/modrc-2core-q15/{n}", f"machine/stream/{n * n}", native),
        ):
            t, bw = src.get(key), src.get(stream)
            if not t or not bw:
                continue
            streamed = n * n * width if "2 cores" not in form else n * n
            gbps = streamed / bw.med / 1e9
            bound = bw.med
            comp = n * n / madd_rate if madd_rate and form == "f32" else None
            if form == "f32, native" and native_madd:
                comp = n * n / native_madd
            comp_s = f"{comp * 1e6:,.1f} µs" if comp else "—"
            multiple = t.med / bound
            if n == 1200:
                bound_1200 = (form, multiple) if bound_1200 is None or multiple < bound_1200[1] else bound_1200
            lines.append(
                f"| {n} | {form} | {streamed / 1e6:,.2f} MB | {gbps:,.1f} GB/s | {bound * 1e6:,.1f} µs | {comp_s} | "
                f"{t.med * 1e6:,.1f} µs | {multiple:,.2f}× | {fmt_ratio(t.med / comp if comp else None)} |"
            )
    lines += [
        "",
        "The bandwidth bound is the time of one streaming read of a buffer as large as the weights a step "
        "reads (`machine/stream/<bytes>`, same run); for the two-core row split it is one core's half, read while "
        "the other core reads the other half.",
        "",
    ]

    # Case 2.
    lines += ["### Case 2 — one step of the whole hierarchy (OA 300 + GS 800 → S&CM 1200)", ""]
    lines += ["| implementation | time per step | modrc f32 faster by |", "|---|---|---|"]
    h = crit.get("case2/modrc-dense-f32")
    rows2 = [
        ("modrc dense f32, 1 core", h),
        ("modrc dense Q15, 1 core", crit.get("case2/modrc-dense-q15")),
        ("modrc dense Q15, 2 cores (S&CM rows split, `bench/src/two_core.rs`; wall clock)", crit.get("case2/modrc-2core-q15")),
        ("ReservoirPy 3 × (Reservoir + Ridge), step by step, f64, 1 thread", rpy("reservoirpy/step/f64")),
        ("ReservoirPy step by step, f32, 1 thread", rpy("reservoirpy/step/f32")),
        ("ReservoirPy node by node over the whole input (offline `run`), f64, 1 thread", rpy("reservoirpy/run/f64")),
        ("ReservoirPy offline `run`, f32, 1 thread", rpy("reservoirpy/run/f32")),
        ("ReservoirPy offline `run`, f64, 2 threads", rpy("reservoirpy/run/f64", two)),
        ("ReservoirPy offline `run`, f32, 2 threads", rpy("reservoirpy/run/f32", two)),
    ]
    for name, fig in rows2:
        if fig:
            lines.append(f"| {name} | {fig.us()} | {fmt_ratio(ratio(fig, h))} |")
    py2 = [f for name, f in rows2 if f and name.startswith("ReservoirPy")]
    best2 = min(py2, key=lambda f: f.med) if py2 else None
    best_modrc2 = min([f for name, f in rows2 if f and name.startswith("modrc")], key=lambda f: f.med, default=None)
    lines.append("")

    # Lockstep.
    lines += ["### Lockstep groups — R robots sharing one network, one pass over the weights per step", ""]
    lines += [
        "| network | form | R | time per group step | per robot-step | robot-steps/s | vs one robot's own step | best ReservoirPy per step ÷ modrc per robot-step |",
        "|---|---|---|---|---|---|---|---|",
    ]
    py_scm = [f for f in (rpy("reservoirpy/dense/f64/1200x20"), rpy("reservoirpy/dense/f32/1200x20"),
                          rpy("reservoirpy/dense/f64/1200x20", two), rpy("reservoirpy/dense/f32/1200x20", two)) if f]
    best_py_scm = min(py_scm, key=lambda f: f.med) if py_scm else None
    lock_best = {}
    for net, ref in (("scm", best_py_scm), ("hierarchy", best2)):
        for form, src in (("f32", crit), ("q15", crit), ("f32, native", native), ("q15, native", native)):
            key_form = form.split(",")[0]
            # The one-robot figure: the plain single-robot step (case 1 at 1200 / case 2).
            one_key = f"case1/modrc-dense-{key_form}/1200" if net == "scm" else f"case2/modrc-dense-{key_form}"
            one_fig = src.get(one_key)
            for r in (1, 2, 4, 8, 16):
                fig = src.get(f"lockstep-{net}-{key_form}/{r}")
                if not fig:
                    continue
                per = fig.med / r
                speed = one_fig.med / per if one_fig else None
                vs_py = ref.med / per if ref else None
                lock_best[net] = max(lock_best.get(net, 0), vs_py or 0)
                label = "S&CM 1200/20" if net == "scm" else "hierarchy"
                lines.append(
                    f"| {label} | {form} | {r} | {fig.us()} | {per * 1e6:,.1f} µs | {1 / per:,.0f} | "
                    f"{fmt_ratio(speed)} | {fmt_ratio(vs_py)} |"
                )
    lines += [
        "",
        "\"vs one robot's own step\" is the plain single-robot step of the same form and build (case 1 at "
        "1200/20, or case 2; no native case 2 was run) divided by the lockstep time per robot-step. "
        "R = 1 runs the lockstep kernel itself, which re-reads each 32-row panel from L2 four times.",
        "",
    ]

    # Profile.
    prof = [
        ("recurrent product, dense f32", "profile/product-f32/1200"),
        ("recurrent product, dense Q15 (incl. quantising the state)", "profile/product-q15/1200"),
        ("input term and bias (`add_input_and_bias`)", "profile/input-and-bias/1200x20"),
        ("leaky update with tanh", "profile/leaky-tanh/1200"),
        ("readout (2 outputs)", "profile/readout/1200x20x2"),
        ("normalisation (20 inputs)", "profile/normalise/20"),
    ]
    if any(crit.get(k) for _, k in prof):
        lines += ["### Where a 1200/20 step goes (each part of `Esn::step` alone)", ""]
        lines += ["| part | time |", "|---|---|"]
        for name, key in prof:
            if crit.get(key):
                lines.append(f"| {name} | {crit[key].us()} |")
        lines.append("")

    # Case 3.
    c3 = [(name, crit.get(key), r) for name, key, r in (
        ("simulator alone (fixed speeds)", "case3/sim-only", 1),
        ("simulator + hierarchy, dense f32", "case3/sim+hierarchy-f32", 1),
        ("simulator + hierarchy, dense Q15", "case3/sim+hierarchy-q15", 1),
        ("simulator + hierarchy, dense Q15, 2 cores (S&CM rows split; wall clock)", "case3/sim+2core-hierarchy-q15", 1),
        ("4 simulations + lockstep hierarchy (f32), per group step", "case3-lockstep-f32/4", 4),
        ("8 simulations + lockstep hierarchy (f32), per group step", "case3-lockstep-f32/8", 8),
    )]
    best3 = None
    if any(f for _, f, _ in c3):
        lines += ["### Case 3 — closed loop: `modrc-sim` + hierarchy, one 64 ms control step per iteration", ""]
        lines += ["| loop | time per step | robot-steps/s | × real time (per robot) |", "|---|---|---|---|"]
        for name, fig, r in c3:
            if fig:
                rate = r / fig.med
                lines.append(f"| {name} | {fig.us()} | {rate:,.0f} | {0.064 / fig.med:,.0f}× |")
                if "hierarchy" in name and r == 1 and rate > (best3 or (0, ""))[0]:
                    best3 = (rate, name)
        lines += ["", "Readouts are seeded, not trained; the arena is the built-in `hierarchy` (Fig. 8).", ""]

    # Case 4.
    lines += ["### Case 4 — training the S&CM readout on 20,000 samples (states + ridge fit)", ""]
    lines += ["| implementation | part | time |", "|---|---|---|"]
    rows4 = [
        ("modrc (f32 states, f64 Gram by blocks, Cholesky)", "harvest", case4.get("modrc/harvest/f32-states-f64-gram")),
        ("modrc", "fit", case4.get("modrc/fit/f64-cholesky")),
        ("modrc", "end to end", case4.get("modrc/end-to-end")),
        ("modrc, dense Q15 weights (UniformQ15 scheme; f32 states, f64 Gram)", "harvest",
         case4.get("modrc-q15/harvest/q15-weights-f32-states-f64-gram")),
        ("modrc, dense Q15", "fit", case4.get("modrc-q15/fit/f64-cholesky")),
        ("modrc, dense Q15", "end to end", case4.get("modrc-q15/end-to-end")),
        ("reservoir-train 0.1.0 (f64, rank-1 updates, LU)", "end to end", case4.get("reservoir-train/end-to-end/f64")),
    ]
    for t in (one, two):
        rows4 += [
            (f"ReservoirPy Reservoir.run + Ridge.fit, f64, {t} thread(s)", "harvest", rpy("reservoirpy/harvest/f64", t)),
            (f"ReservoirPy, {t} thread(s)", "fit", rpy("reservoirpy/fit/f64", t)),
            (f"ReservoirPy, {t} thread(s)", "end to end", rpy("reservoirpy/end-to-end/f64", t)),
        ]
    for name, part, fig in rows4:
        if fig:
            lines.append(f"| {name} | {part} | {fig.s()} |")
    lines += [
        "",
        "modrc's trainer here is the benchmark's own (`bench/src/train.rs`: eq. (4) features "
        "`[u; x; y_prev; 1]`, 1223 columns; the Gram update computes only the blocks on and above the "
        "diagonal); ReservoirPy fits `[x; 1]` (1201 columns). The Q15 rows train the same-size S&CM defined "
        "in the UniformQ15 scheme (a different reservoir definition; the robot's own scheme).",
        "",
    ]
    e2e = [f for f in (rpy("reservoirpy/end-to-end/f64", one), rpy("reservoirpy/end-to-end/f64", two)) if f]
    fits = [f for f in (rpy("reservoirpy/fit/f64", one), rpy("reservoirpy/fit/f64", two)) if f]
    best_e2e = min(e2e, key=lambda f: f.med) if e2e else None
    best_fit = min(fits, key=lambda f: f.med) if fits else None

    # Case 3 and peers without an equivalent.
    lines += [
        "### Not compared",
        "",
        "* Seeded forms (weights regenerated, nothing stored) and the firmware have no equivalent in "
        "ReservoirPy or reservoir-infer; reservoir-infer has no hierarchy (case 2) and no batch/lockstep API.",
        "",
    ]

    # Goals.
    lines += ["### Goals", "", "| goal | measured | verdict |", "|---|---|---|"]
    g = {n: (r_base, r_best) for n, r_base, r_best in goals}
    if 300 in g:
        lines.append(f"| case 1 at 300/8: ≥ 10× faster than ReservoirPy (best of its setups) | modrc f32 {fmt_ratio(g[300][0])}, best modrc form {fmt_ratio(g[300][1])} | {verdict(g[300][1], 10)} |")
    if 1200 in g:
        lines.append(f"| case 1 at 1200/20: ≥ 3× faster | modrc f32 {fmt_ratio(g[1200][0])}, best modrc form {fmt_ratio(g[1200][1])} | {verdict(g[1200][1], 3)} |")
    if bound_1200:
        lines.append(f"| case 1 at 1200: within 1.5× of the bandwidth bound | best: {bound_1200[0]} at {bound_1200[1]:,.2f}× | {verdict(bound_1200[1], 1.5, False)} |")
    r2 = ratio(best2, h)
    r2b = ratio(best2, best_modrc2)
    lines.append(f"| case 2: hierarchy ≥ 2× faster than ReservoirPy's three nodes (vs its fastest mode) | modrc f32 {fmt_ratio(r2)}, best modrc form {fmt_ratio(r2b)} | {verdict(r2b, 2)} |")
    rate3, name3 = best3 or (None, "")
    lines.append(f"| case 3: ≥ 4,000 closed-loop steps/s (one robot, paper-size hierarchy) | {rate3 or 0:,.0f} steps/s ({name3.replace('simulator + hierarchy, ', '') or '—'}) | {verdict(rate3, 4000)} |")
    r4 = ratio(best_e2e, case4.get("modrc/end-to-end"))
    r4q = ratio(best_e2e, case4.get("modrc-q15/end-to-end"))
    best4 = max([r for r in (r4, r4q) if r is not None], default=None)
    lines.append(f"| case 4: end to end ≥ 2× faster | modrc f32 {fmt_ratio(r4)}, dense Q15 {fmt_ratio(r4q)} | {verdict(best4, 2)} |")
    r4f = ratio(best_fit, case4.get("modrc/fit/f64-cholesky"))
    lines.append(f"| case 4: fit alone no slower | {fmt_ratio(r4f)} | {verdict(r4f, 1)} |")
    if "scm" in lock_best:
        lines.append(f"| lockstep: ≥ 10× ReservoirPy's per-step cost per robot-step (S&CM) | {lock_best['scm']:,.1f}× | {verdict(lock_best['scm'], 10)} |")
    if "hierarchy" in lock_best:
        lines.append(f"| lockstep: the same for the whole hierarchy | {lock_best['hierarchy']:,.1f}× | {verdict(lock_best['hierarchy'], 10)} |")
    lines.append("")
    if args.notes and os.path.exists(args.notes):
        lines += [open(args.notes).read().rstrip("\n"), ""]
    return "\n".join(lines)


def splice(path, section):
    text = open(path).read() if os.path.exists(path) else "# modrc benchmarks\n\n"
    start = text.find(SECTION)
    if start < 0:
        text = text.rstrip("\n") + "\n\n" + section
    else:
        end = text.find("\n## ", start + len(SECTION))
        text = text[:start] + section + ("" if end < 0 else text[end:])
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text.rstrip("\n") + "\n")
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description="write the host benchmark section of BENCHMARKS.md")
    ap.add_argument("--criterion", required=True)
    ap.add_argument("--criterion-native", help="criterion dir of a `-C target-cpu=native` build")
    ap.add_argument("--case4")
    ap.add_argument("--python", nargs="*", default=[])
    ap.add_argument("--machine", required=True)
    ap.add_argument("--notes", help="hand-written analysis appended to the section")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    splice(args.out, build(args))


if __name__ == "__main__":
    main()
