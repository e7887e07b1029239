#!/usr/bin/env bash
# modrc against ReservoirPy, reservoir-infer/-train and the machine's limits, in one run:
# sets up bench/.venv with pinned ReservoirPy/numpy/scipy, runs the criterion benches of
# modrc-bench, the case 4 training harness and bench/reservoirpy_bench.py (1 and 2 BLAS threads),
# then rewrites the "Host performance vs ReservoirPy" section of BENCHMARKS.md.
#
#   bench/compare.sh              # the full run (about 30 minutes on 2 cores)
#   bench/compare.sh --no-native  # without the second build with -C target-cpu=native
#   bench/compare.sh --quick      # a short smoke run (few samples, no native build; not for publishing)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

RESERVOIRPY_VERSION=0.4.2
NUMPY_VERSION=2.4.6
SCIPY_VERSION=1.17.1

QUICK=0
NATIVE=1
for arg in "$@"; do
  case $arg in
    --quick) QUICK=1; NATIVE=0 ;;
    --no-native) NATIVE=0 ;;
    *) echo "usage: bench/compare.sh [--quick] [--no-native]" >&2; exit 2 ;;
  esac
done

export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
OUT=$CARGO_TARGET_DIR/modrc-bench
mkdir -p "$OUT"

step() { printf '\n==> %s\n' "$*" >&2; }

step "Python environment (bench/.venv)"
VENV=$ROOT/bench/.venv
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
want="reservoirpy==$RESERVOIRPY_VERSION numpy==$NUMPY_VERSION scipy==$SCIPY_VERSION"
if ! "$VENV/bin/python" -c "import reservoirpy, numpy, scipy, sys; sys.exit(not (reservoirpy.__version__ == '$RESERVOIRPY_VERSION' and numpy.__version__ == '$NUMPY_VERSION' and scipy.__version__ == '$SCIPY_VERSION'))" 2>/dev/null; then
  # shellcheck disable=SC2086
  "$VENV/bin/pip" install -q $want
fi

step "building the benches"
cargo bench -p modrc-bench --no-run 2>&1 | tail -n 3 >&2

machine_json() {
  local model cores l2 l3 bogo lanes
  model=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -n1)
  cores=$(nproc)
  l2=$(lscpu | sed -n 's/^L2 cache:[[:space:]]*//p' | head -n1)
  l3=$(lscpu | sed -n 's/^L3 cache:[[:space:]]*//p' | head -n1)
  bogo=$(lscpu | sed -n 's/^BogoMIPS:[[:space:]]*//p' | head -n1)
  if grep -qw avx512f /proc/cpuinfo; then lanes=16; elif grep -qw avx2 /proc/cpuinfo; then lanes=8; else lanes=4; fi
  # Nominal peak of one core: clock (BogoMIPS / 2, the TSC rate) x 2 FMA units x f32 lanes.
  local nominal
  nominal=$(python3 -c "print(f'{${bogo:-0} / 2 * 1e6 * 2 * $lanes / 1e9:.0f} G multiply-adds/s ({${bogo:-0} / 2 / 1000:.2f} GHz x 2 FMA units x $lanes f32 lanes)')")
  python3 - "$model" "$cores" "$l2" "$l3" "$nominal" <<'EOF'
import json, os, platform, subprocess, sys, time
model, cores, l2, l3, nominal = sys.argv[1:6]
print(json.dumps({
    "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
    "cpu": model, "cores": cores, "l2": l2, "l3": l3, "nominal_fma": nominal,
    "kernel": platform.system() + " " + platform.release(),
    "rustc": subprocess.run(["rustc", "-V"], capture_output=True, text=True).stdout.strip(),
    "rustflags": os.environ.get("RUSTFLAGS", ""),
    "load_before": os.environ.get("LOAD_BEFORE", ""),
}))
EOF
}
LOAD_BEFORE=$(cut -d' ' -f1-3 /proc/loadavg) machine_json > "$OUT/machine.json"

step "Rust: criterion benches (cases 1, 2, 3, 5, lockstep)"
# Fresh samples for the groups this script owns (other crates' criterion results are left alone).
for g in case1 case2 case3 case3-lockstep-f32 profile machine lockstep-scm-f32 lockstep-scm-q15 lockstep-hierarchy-f32 lockstep-hierarchy-q15; do
  rm -rf "$CARGO_TARGET_DIR/criterion/$g"
done
crit_args=()
if [ "$QUICK" = 1 ]; then crit_args=(--sample-size 10 --warm-up-time 0.3 --measurement-time 0.5); fi
for b in machine case1_step case2_hierarchy lockstep case3_closed_loop; do
  cargo bench -p modrc-bench --bench "$b" -- "${crit_args[@]}" 2>&1 | grep -E "^[a-z0-9/-]+ +time:|time:" >&2 || true
done

NATIVE_DIR=$CARGO_TARGET_DIR/native
native_args=()
if [ "$NATIVE" = 1 ]; then
  step "Rust, -C target-cpu=native: cases 1, 5 and lockstep (same sources, bits unchanged)"
  for g in case1 profile machine lockstep-scm-f32 lockstep-scm-q15 lockstep-hierarchy-f32 lockstep-hierarchy-q15; do
    rm -rf "$NATIVE_DIR/criterion/$g"
  done
  for b in machine case1_step lockstep; do
    CARGO_TARGET_DIR=$NATIVE_DIR RUSTFLAGS="-C target-cpu=native" \
      cargo bench -p modrc-bench --bench "$b" -- "${crit_args[@]}" 2>&1 | grep -E "time:" >&2 || true
  done
  native_args=(--criterion-native "$NATIVE_DIR/criterion")
fi

step "Rust: case 4 (training, seconds per run)"
if [ "$QUICK" = 1 ]; then export MODRC_BENCH_REPEATS=1 MODRC_BENCH_PEER_REPEATS=1; fi
MODRC_BENCH_OUT=$OUT/case4.json cargo bench -p modrc-bench --bench case4_train >&2

step "ReservoirPy (1 and 2 BLAS threads)"
py_args=()
if [ "$QUICK" = 1 ]; then py_args=(--steps 300 --repeats 3 --train-samples 2000 --train-repeats 1); fi
for t in 1 2; do
  OMP_NUM_THREADS=$t OPENBLAS_NUM_THREADS=$t MKL_NUM_THREADS=$t \
    "$VENV/bin/python" bench/reservoirpy_bench.py --out "$OUT/reservoirpy-$t.json" "${py_args[@]}"
done

step "BENCHMARKS.md"
python3 - "$OUT/machine.json" <<'EOF'
import json, sys
p = sys.argv[1]
m = json.load(open(p))
m["load_after"] = " ".join(open("/proc/loadavg").read().split()[:3])
json.dump(m, open(p, "w"))
EOF
python3 bench/report.py --criterion "$CARGO_TARGET_DIR/criterion" --case4 "$OUT/case4.json" \
  --python "$OUT/reservoirpy-1.json" "$OUT/reservoirpy-2.json" --machine "$OUT/machine.json" \
  "${native_args[@]}" --notes bench/NOTES.md --out BENCHMARKS.md
echo "wrote BENCHMARKS.md" >&2
