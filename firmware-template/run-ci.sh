#!/usr/bin/env bash
# Builds the firmware, runs it in QEMU (netduinoplus2, -icount shift=0), and fails if the boot
# validation, the bit-exactness check or a budget (flash, RAM, instructions per step) fails.
# Prints the footprint and the instruction counts. `--forms` also measures every reservoir form
# (about a minute more). Needs: rustup target thumbv7em-none-eabihf, qemu-system-arm, python3.
set -euo pipefail
cd "$(dirname "$0")"
target_dir="${CARGO_TARGET_DIR:-target}"
elf_dir="$target_dir/thumbv7em-none-eabihf/release"
out_dir="$(mktemp -d)"
trap 'rm -rf "$out_dir"' EXIT

if ! cargo build --release --locked --bins; then
  echo "firmware build failed. If modrc-core's dependencies changed, refresh this crate's own lock file:"
  echo "  (cd firmware-template && cargo update --workspace) and commit firmware-template/Cargo.lock"
  exit 1
fi

qemu() {
  # Same command as the cargo runner in .cargo/config.toml.
  timeout "$1" qemu-system-arm -machine netduinoplus2 -nographic \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$2"
}

echo "== hierarchy (the shipped firmware)"
status=0
qemu 300 "$elf_dir/hierarchy" | tee "$out_dir/hierarchy.txt" || status=$?
outputs=("$out_dir/hierarchy.txt")
if [ "${1:-}" = "--forms" ]; then
  echo "== forms (every reservoir form)"
  qemu 600 "$elf_dir/forms" | tee "$out_dir/forms.txt" || status=$?
  outputs+=("$out_dir/forms.txt")
fi
echo
python3 report.py "$elf_dir/hierarchy" "${outputs[@]}" || status=$?
if [ "$status" -ne 0 ]; then
  echo "firmware check FAILED (status $status)"
fi
exit "$status"
