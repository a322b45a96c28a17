#!/usr/bin/env bash
# The firmware example's checks, called by .ci/run (and runnable alone from anywhere):
# installs what is missing (QEMU, defmt-print, llvm-tools, the thumbv7em target), then
#   1. fmt and clippy of the firmware workspace (thumbv7em, and the host tests);
#   2. the HAL-agnostic node's tests on the host (embedded-hal-mock);
#   3. the coefficients exported at build time (`ringtire export --rust`);
#   4. the panic-free link check: links with an undefined panic handler, and fails to link
#      when a panic is made reachable on purpose;
#   5. the QEMU replay (mps2-an386, Cortex-M4F) of the 30 km/h cleat scenario, twice, with the
#      instruction-count plugin: the defmt log must decode, the firmware must exit with
#      success, the per-step counts must be identical run to run, and `ringtire replay check`
#      must find the output bits identical to the host's f32 run at every step;
#   6. the replay again with a bad-CRC frame and a sequence gap inserted: both counted and
#      ignored, the node runs on, the remaining steps still bit-identical;
#   7. flash and RAM sizes, and the coefficient table's share;
#   8. the same firmware with models that fit a 168 MHz Cortex-M4F (N = 12, M = 24 at 2.5 kHz
#      and N = 8, M = 16 at 2 kHz): each one's replay, instruction counts, bit identity with the
#      host and sizes.
# Results land in target/firmware/ (summary.txt, counts.txt, defmt.log, sizes.txt). With
# PROFILE=1 the first replay also records where the steps' instructions go (profile.txt: by
# function and by source line, from qemu-plugin/profile.py).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
fw="$root/firmware-example"
out="$root/target/firmware"
mkdir -p "$out"
cd "$root"
export CARGO_TERM_COLOR=never

step() { printf '\n== firmware: %s\n' "$*"; }
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

step "tools (QEMU, defmt-print, llvm-tools, thumbv7em target, gcc)"
if ! command -v qemu-system-arm >/dev/null; then
  as_root apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq qemu-system-arm
fi
if ! command -v gcc >/dev/null; then
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gcc libc6-dev
fi
command -v defmt-print >/dev/null || cargo install defmt-print --locked
rustup component add llvm-tools
rustup target add thumbv7em-none-eabihf
llvm="$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin"
qemu-system-arm --version | head -1

step "coefficients exported at build time: ringtire export --rust firmware-example/src/exported.rs"
cargo run -q --release -p ringtire-host-sim -- export --rate-hz 10000 --rust "$fw/src/exported.rs" --blob "$out/coefficients.bin"

step "fmt and clippy (thumbv7em-none-eabihf; host tests)"
(cd "$fw" && cargo fmt -- --check)
(cd "$fw" && cargo clippy --release --lib --bins -- -D warnings)
(cd "$fw" && cargo clippy --lib --tests --target x86_64-unknown-linux-gnu -- -D warnings)

step "node tests on the host (embedded-hal-mock)"
(cd "$fw" && cargo test --lib --target x86_64-unknown-linux-gnu)

step "panic-free link check"
(cd "$fw" && cargo build --release --features panic-free)
echo "panic-free build links: no panic is reachable in the application"
if (cd "$fw" && cargo build --release --features panic-free,panic-on-purpose) >"$out/panic-on-purpose.log" 2>&1; then
  echo "error: the build with a deliberately reachable panic linked: the check proves nothing" >&2
  exit 1
fi
grep -q "undefined symbol: ringtire_panic_is_reachable" "$out/panic-on-purpose.log" || {
  echo "error: the panic-on-purpose build failed, but not on the undefined panic symbol:" >&2
  cat "$out/panic-on-purpose.log" >&2
  exit 1
}
echo "with a panic added on purpose the link fails as it must:"
grep "undefined symbol: ringtire_panic_is_reachable" "$out/panic-on-purpose.log" | head -1

step "firmware build (release, thumbv7em-none-eabihf)"
(cd "$fw" && cargo build --release)
elf="$fw/target/thumbv7em-none-eabihf/release/tire-node"

step "replay inputs: ringtire replay export (30 km/h cleat)"
run_dir="$out/replay"
mkdir -p "$run_dir"
cargo run -q --release -p ringtire-host-sim -- replay export --out "$run_dir/replay-inputs.bin"

step "instruction-count plugin"
gcc -O2 -Wall -Wextra -Werror -shared -fPIC -o "$out/libstep_count.so" "$fw/qemu-plugin/step_count.c"

# replay ELF DIR COUNTS RAW LOG [PROFILE]: runs ELF in QEMU from DIR (where its replay files
# are), with the plugin counting the instructions between the step markers (SysTick's excluded)
# into COUNTS (and where each ran into PROFILE, if given); the defmt stream goes to RAW, QEMU's
# stderr to LOG. Fails with the decoded log if the firmware does not exit with success.
replay() {
  local elf=$1 dir=$2 counts=$3 raw=$4 log=$5 profile=${6:-}
  local begin end systick systick_len
  sym() { "$llvm/llvm-nm" -S "$elf" | awk -v s="$1" '$4 == s { print $1 " " $2 }'; }
  read -r begin _ <<<"$(sym ringtire_step_begin)"
  read -r end _ <<<"$(sym ringtire_step_end)"
  read -r systick systick_len <<<"$(sym SysTick)"
  [ -n "$begin" ] && [ -n "$end" ] && [ -n "$systick" ] || { echo "error: marker or SysTick symbol missing in $elf" >&2; exit 1; }
  (cd "$dir" && timeout 600 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -kernel "$elf" \
    -plugin "$out/libstep_count.so,begin=0x$begin,end=0x$end,exclude=0x$systick+0x$systick_len,out=$counts${profile:+,profile=$profile}" \
    >"$raw" 2>"$log") || {
    echo "error: $elf did not exit with success in $dir; its log:" >&2
    defmt-print -e "$elf" <"$raw" >&2 || true
    cat "$log" >&2
    exit 1
  }
}

step "QEMU replay (mps2-an386, Cortex-M4F), twice"
for run in 1 2; do
  replay "$elf" "$run_dir" "$out/counts$run.txt" "$out/defmt$run.raw" "$out/qemu$run.log" \
    "${PROFILE:+$out/profile$run.txt}"
done
echo "the firmware exited with success"
defmt-print -e "$elf" <"$out/defmt1.raw" >"$out/defmt.log"
cat "$out/defmt.log"
grep -q "replay done: " "$out/defmt.log" || { echo "error: no 'replay done' in the decoded defmt log" >&2; exit 1; }
cmp "$out/counts1.txt" "$out/counts2.txt" || { echo "error: the per-step instruction counts differ between runs" >&2; exit 1; }
cp "$out/counts1.txt" "$out/counts.txt"
plugin_summary=$(grep "^step_count:" "$out/qemu1.log")
echo "$plugin_summary"
echo "per-step instruction counts identical in both runs"
if [ -n "${PROFILE:-}" ]; then
  python3 "$fw/qemu-plugin/profile.py" "$elf" "$out/profile1.txt" "$(wc -l <"$out/counts1.txt")" | tee "$out/profile.txt"
fi

step "bit identity: ringtire replay check"
cargo run -q --release -p ringtire-host-sim -- replay check --inputs "$run_dir/replay-inputs.bin" \
  --trace "$run_dir/replay-trace.bin" --outputs "$run_dir/replay-outputs.bin" 2>&1 | tee "$out/check.txt"

step "transmission faults: a bad CRC and a sequence gap are counted and ignored, the node goes on"
fault_dir="$out/replay-faults"
mkdir -p "$fault_dir"
cargo run -q --release -p ringtire-host-sim -- replay export --faults --out "$fault_dir/replay-inputs.bin"
(cd "$fault_dir" && timeout 600 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
  -semihosting-config enable=on,target=native -kernel "$elf" >"$out/defmt-faults.raw") || {
  echo "error: the firmware did not exit with success on the faulty inputs" >&2
  defmt-print -e "$elf" <"$out/defmt-faults.raw" >&2 || true
  exit 1
}
defmt-print -e "$elf" <"$out/defmt-faults.raw" >"$out/defmt-faults.log"
grep -E "bad frame ignored|sequence gap|replay done" "$out/defmt-faults.log"
grep -q "bad CRC 1, bad frames 0, sequence gaps 1" "$out/defmt-faults.log" || {
  echo "error: the node did not count one bad CRC and one gap" >&2
  exit 1
}
cargo run -q --release -p ringtire-host-sim -- replay check --inputs "$fault_dir/replay-inputs.bin" \
  --trace "$fault_dir/replay-trace.bin" --outputs "$fault_dir/replay-outputs.bin" 2>&1 | tee "$out/check-faults.txt"

step "sizes (llvm-size; the coefficient table's share)"
"$llvm/llvm-size" -A "$elf" | awk 'NR <= 2 || $1 ~ /^\.(vector_table|text|rodata|data|bss|uninit|defmt)$/' | tee "$out/sizes.txt"
coeff_hex=$("$llvm/llvm-nm" -S "$elf" | awk '$4 ~ /exported12COEFFICIENTS/ { print $2 }')
[ -n "$coeff_hex" ] || { echo "error: no COEFFICIENTS symbol in the firmware" >&2; exit 1; }
coeff=$((16#$coeff_hex))
read -r text data bss <<<"$("$llvm/llvm-size" -B "$elf" | awk 'NR == 2 { print $1, $2, $3 }')"
flash=$((text + data))
ram=$((data + bss))
printf 'flash (text + data) %d bytes, static RAM (data + bss) %d bytes; coefficient table %d bytes = %s %% of flash\n' \
  "$flash" "$ram" "$coeff" "$(awk -v c="$coeff" -v f="$flash" 'BEGIN { printf "%.1f", 100 * c / f }')" | tee -a "$out/sizes.txt"
grep -o "stack: .*" "$out/defmt.log" | tee -a "$out/sizes.txt"

# Models that fit a 168 MHz Cortex-M4F: the same firmware source, built with coefficients of
# another size and rate (RINGTIRE_EXPORTED, see build.rs): SysTick runs at their rate and the
# node steps that size. The replay is the same cleat scenario, 0.9 s at that rate. Each run's
# summary line lands in "$out/small.txt".
: >"$out/small.txt"
small_model() {
  local n=$1 m=$2 rate=$3 steps=$4
  step "a smaller model for a Cortex-M4F: N = $n, M = $m at $rate Hz, replayed and checked"
  local dir="$out/small-$n-$m-$rate"
  mkdir -p "$dir/replay"
  cargo run -q --release -p ringtire-host-sim -- export --modes "$n" --elements "$m" --rate-hz "$rate" --rust "$dir/exported.rs"
  (cd "$fw" && RINGTIRE_EXPORTED="$dir/exported.rs" cargo build --release)
  cp "$elf" "$dir/tire-node"
  local selfp="$dir/tire-node"
  cargo run -q --release -p ringtire-host-sim -- replay export --rate-hz "$rate" --steps "$steps" --out "$dir/replay/replay-inputs.bin"
  replay "$selfp" "$dir/replay" "$dir/counts.txt" "$dir/defmt.raw" "$dir/qemu.log"
  defmt-print -e "$selfp" <"$dir/defmt.raw" >"$dir/defmt.log"
  grep -E "tire node|replay done|stack" "$dir/defmt.log"
  grep -q "replay done: $steps of $steps frames stepped" "$dir/defmt.log" || { echo "error: N = $n, M = $m did not step every frame" >&2; exit 1; }
  cargo run -q --release -p ringtire-host-sim -- replay check --modes "$n" --elements "$m" --rate-hz "$rate" \
    --inputs "$dir/replay/replay-inputs.bin" --trace "$dir/replay/replay-trace.bin" \
    --outputs "$dir/replay/replay-outputs.bin" 2>&1 | tee "$dir/check.txt"
  local st sd sbss
  read -r st sd sbss <<<"$("$llvm/llvm-size" -B "$selfp" | awk 'NR == 2 { print $1, $2, $3 }')"
  {
    echo "N = $n, M = $m at $rate Hz: $(grep "^step_count:" "$dir/qemu.log")"
    head -2 "$dir/check.txt" | tail -1
    echo "flash (text + data) $((st + sd)) bytes, static RAM (data + bss) $((sd + sbss)) bytes; $(grep -o "stack: .*" "$dir/defmt.log")"
  } | tee -a "$out/small.txt"
}
small_model 12 24 2500 2250
small_model 8 16 2000 1800
# Rebuilt with the default coefficients, so that the target folder holds the default firmware.
(cd "$fw" && cargo build --release)

{
  echo "firmware summary ($(date -u +%Y-%m-%dT%H:%MZ), $(qemu-system-arm --version | head -1))"
  echo "$plugin_summary"
  head -3 "$out/check.txt"
  tail -2 "$out/sizes.txt"
  cat "$out/small.txt"
} >"$out/summary.txt"
step "summary (target/firmware/summary.txt)"
cat "$out/summary.txt"
