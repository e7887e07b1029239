#!/usr/bin/env python3
"""ReservoirPy side of modrc's host benchmarks (see bench/compare.sh and BENCHMARKS.md).

Times, at the paper's sizes (300/8, 800/8, 1200/20 neurons/inputs, 2 outputs):
  case 1  one state update + readout: a Reservoir >> Ridge model `run` over a long input,
          reported per step; dense W (the fastest ReservoirPy setup) and, at float64, the
          library's default sparse CSR W for the paper's connection fractions;
  case 2  the hierarchy OA + GS -> S&CM: three Reservoir+Ridge pairs, (a) step by step as a
          controller runs it and (b) node by node over a whole input (what Model.run does
          offline when there is no feedback);
  case 4  training the S&CM readout on 20,000 samples: harvesting the states (`run`) and the
          Ridge fit, separately and end to end.
Writes one JSON document: {"meta": ..., "results": [{"case", "name", "unit", "samples": [...]}]}.
Each sample is one repeat; the report takes median and IQR over them.

BLAS threads are set by the caller through OMP_NUM_THREADS / OPENBLAS_NUM_THREADS before numpy
is imported, so run this script once per thread count.
"""

import argparse
import json
import os
import platform
import sys
import time

import numpy as np
import reservoirpy
from reservoirpy.nodes import Reservoir, Ridge


SIZES = [("oa", 300, 8, 0.9, 0.5), ("gs", 800, 8, 0.8, 0.9), ("scm", 1200, 20, 0.8, 0.9)]


def dense_w(rng, n, cf, dtype):
    """N(0,1) on each kept connection, scaled to spectral radius ~0.9 (circular law)."""
    w = rng.standard_normal((n, n)) * (rng.random((n, n)) < cf)
    return (w * (0.9 / np.sqrt(n * cf))).astype(dtype)


def make_pair(rng, n, m, cf, lr, dtype, dense=True):
    win = (rng.choice([-0.1, 0.0, 0.1], size=(n, m))).astype(dtype)
    if dense:
        res = Reservoir(units=n, lr=lr, W=dense_w(rng, n, cf, dtype), Win=win, bias=0.0, dtype=dtype)
    else:
        # The library's own initialiser: scipy CSR at connectivity < 1.
        res = Reservoir(units=n, lr=lr, sr=0.9, rc_connectivity=cf, Win=win, bias=0.0, dtype=dtype, seed=1)
    wout = (rng.standard_normal((n, 2)) * 0.01).astype(dtype)
    ridge = Ridge(Wout=wout, bias=np.zeros(2, dtype=dtype))
    return res, ridge


def prime(node, x, dtype):
    """Initialise a node; keep its state in `dtype` (ReservoirPy 0.4 starts states as float64,
    which would silently promote every float32 product to float64)."""
    node.initialize(x[:1]) if not node.initialized else None
    if "out" in node.state:
        node.state = {"out": node.state["out"].astype(dtype)}


# With one BLAS thread everything runs on this thread: time it in thread CPU time, immune to
# time-slicing by other jobs on a shared machine (as the Rust side does). With more threads the
# BLAS workers' time would be missed, so those runs use the wall clock.
THREADS = os.environ.get("OPENBLAS_NUM_THREADS") or os.environ.get("OMP_NUM_THREADS") or "default"
CLOCK = time.thread_time if THREADS == "1" else time.perf_counter
CLOCK_NAME = "thread CPU time" if THREADS == "1" else "wall clock"


def timed(fn, repeats):
    out = []
    for _ in range(repeats):
        t0 = CLOCK()
        fn()
        out.append(CLOCK() - t0)
    return out


def case1(rng, steps, repeats, results):
    for dtype_name, dtype in (("f64", np.float64), ("f32", np.float32)):
        for layout in ("dense", "csr"):
            if layout == "csr" and dtype_name == "f32":
                continue
            for name, n, m, cf, lr in SIZES:
                res, ridge = make_pair(rng, n, m, cf, lr, dtype, dense=(layout == "dense"))
                model = res >> ridge
                # The CSR setup is several times slower: a shorter input keeps the run short.
                run_steps = steps if layout == "dense" else max(steps // 4, 50)
                u = rng.standard_normal((run_steps, m)).astype(dtype)
                model.run(u[:10])
                prime(res, u, dtype)
                prime(ridge, res.state["out"][None, :], dtype)
                model.run(u[:10])
                samples = [t / run_steps for t in timed(lambda: model.run(u), repeats)]
                results.append(
                    {
                        "case": 1,
                        "name": f"reservoirpy/{layout}/{dtype_name}/{n}x{m}",
                        "neurons": n,
                        "unit": "s/step",
                        "samples": samples,
                    }
                )
                print(f"case1 {layout} {dtype_name} {n}: {np.median(samples)*1e6:.1f} us/step", file=sys.stderr)


def hierarchy(rng, dtype):
    return [make_pair(rng, n, m, cf, lr, dtype) for (_, n, m, cf, lr) in SIZES]


def case2(rng, steps, repeats, results):
    for dtype_name, dtype in (("f64", np.float64), ("f32", np.float32)):
        (oa, oa_r), (gs, gs_r), (scm, scm_r) = hierarchy(rng, dtype)
        dist = rng.uniform(0, 255, (steps, 8)).astype(dtype) / 255.0
        cam = (rng.random((steps, 8)) < 0.2).astype(dtype)
        for node, x in ((oa, dist), (gs, cam)):
            node.run(x[:2])
            prime(node, x, dtype)
        scm.run(np.zeros((2, 20), dtype=dtype))
        prime(scm, None, dtype)
        for r, n in ((oa_r, 300), (gs_r, 800), (scm_r, 1200)):
            r.run(np.zeros((2, n), dtype=dtype))

        def stepwise():
            for k in range(steps):
                a = oa_r.step(oa.step(dist[k]))
                g = gs_r.step(gs.step(cam[k]))
                scm_r.step(scm.step(np.concatenate((cam[k], dist[k], a, g)).astype(dtype, copy=False)))

        def offline():
            a = oa_r.run(oa.run(dist))
            g = gs_r.run(gs.run(cam))
            scm_r.run(scm.run(np.concatenate((cam, dist, a, g), axis=1).astype(dtype, copy=False)))

        for mode, fn in (("step", stepwise), ("run", offline)):
            fn()
            samples = [t / steps for t in timed(fn, repeats)]
            results.append(
                {"case": 2, "name": f"reservoirpy/{mode}/{dtype_name}", "unit": "s/step", "samples": samples}
            )
            print(f"case2 {mode} {dtype_name}: {np.median(samples)*1e6:.1f} us/step", file=sys.stderr)


def case4(rng, samples_n, repeats, results):
    n, m, cf, lr = 1200, 20, 0.8, 0.9
    dtype = np.float64
    u = rng.standard_normal((samples_n, m)).astype(dtype)
    y = rng.standard_normal((samples_n, 2)).astype(dtype)
    harvest, fit, total = [], [], []
    for _ in range(repeats):
        res = Reservoir(units=n, lr=lr, W=dense_w(rng, n, cf, dtype), Win=rng.choice([-0.1, 0.1], size=(n, m)), bias=0.05)
        ridge = Ridge(ridge=1e-6)
        t0 = CLOCK()
        states = res.run(u)
        t1 = CLOCK()
        ridge.fit(states, y)
        t2 = CLOCK()
        harvest.append(t1 - t0)
        fit.append(t2 - t1)
        total.append(t2 - t0)
        print(f"case4 harvest {t1-t0:.2f} s, fit {t2-t1:.3f} s", file=sys.stderr)
    for part, s in (("harvest", harvest), ("fit", fit), ("end-to-end", total)):
        results.append({"case": 4, "name": f"reservoirpy/{part}/f64", "unit": "s", "samples": s})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="JSON file to write")
    ap.add_argument("--steps", type=int, default=2000, help="steps per timed run (cases 1, 2)")
    ap.add_argument("--repeats", type=int, default=7, help="repeats per figure (cases 1, 2)")
    ap.add_argument("--train-samples", type=int, default=20000)
    ap.add_argument("--train-repeats", type=int, default=3)
    ap.add_argument("--cases", default="1,2,4")
    args = ap.parse_args()
    rng = np.random.default_rng(2024)
    cases = {int(c) for c in args.cases.split(",") if c}
    results = []
    if 1 in cases:
        case1(rng, args.steps, args.repeats, results)
    if 2 in cases:
        case2(rng, args.steps, args.repeats, results)
    if 4 in cases:
        case4(rng, args.train_samples, args.train_repeats, results)
    threads = THREADS
    meta = {
        "clock": CLOCK_NAME,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "reservoirpy": reservoirpy.__version__,
        "blas_threads": threads,
        "steps": args.steps,
        "repeats": args.repeats,
    }
    try:
        import scipy

        meta["scipy"] = scipy.__version__
    except ImportError:
        pass
    for r in results:
        r["threads"] = threads
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump({"meta": meta, "results": results}, f, indent=1)
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
