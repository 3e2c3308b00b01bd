#!/usr/bin/env bash
# Fuzzes the design and constraints parsers and the evaluation behind them (a reliability finding), with
# libFuzzer through cargo-fuzz on a nightly toolchain. Not part of CI: CI replays the
# committed corpus and regression cases (crates/opspace-fuzz/tests/corpus.rs) on stable.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
#
# Targets: design_json (design files as text), design_fields (presets with extreme values
# in every numeric field, links added and removed), constraints_json (constraints files and
# a short optimization), urdf (URDF files) and chain_json (design files of either
# form, the chain's included). New inputs that grow coverage land in crates/opspace-fuzz/fuzz/corpus
# (minimize with `cargo +nightly fuzz cmin --fuzz-dir crates/opspace-fuzz/fuzz TARGET`);
# a crash lands in crates/opspace-fuzz/fuzz/artifacts: fix it, then move the input to
# fuzz/regressions/TARGET so that the replay keeps it fixed.
#
# FUZZ_SANITIZER=none runs about 8 times faster than the default AddressSanitizer (the
# project's own crates deny unsafe code; ASan watches the dependencies' unsafe code).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
seconds="${1:-600}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(design_json design_fields constraints_json urdf chain_json)
fi
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
fuzz_dir=crates/opspace-fuzz/fuzz
for t in "${targets[@]}"; do
    mkdir -p "$fuzz_dir/corpus/$t" "$fuzz_dir/regressions/$t"
    echo "== $t: ${seconds} s"
    dict="$fuzz_dir/design.dict"
    [ "$t" = urdf ] && dict="$fuzz_dir/urdf.dict"
    cargo +nightly fuzz run -s "${FUZZ_SANITIZER:-address}" --fuzz-dir "$fuzz_dir" "$t" "$fuzz_dir/corpus/$t" "$fuzz_dir/regressions/$t" -- \
        -max_total_time="$seconds" -dict="$dict" -max_len=20000 -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1
done
