#!/usr/bin/env bash
# No-std proof of the controller, called by CI. Does whichever of these is possible:
#  1. host: build the `#![no_std] #![no_main]` check binary with panic=abort and -nostartfiles (no crt,
#     no entry point needed) and verify that no std symbol made it into the binary;
#  2. thumbv7em-none-eabihf (with the toolchain firmware/toolchain.sh picks): build the controller
#     library and the check binary for the bare-metal target, where std does not even exist.
# Exit status is non-zero when any attempted build fails, or when neither could be attempted.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
manifest="$here/Cargo.toml"
# Default: the workspace target directory (ignored by git), in its own sub-directory.
target_dir="${CARGO_TARGET_DIR:-$here/../../target}/nostd-check"
done_any=0

echo "== host no_std build"
# Link flags only for the final binary (`cargo rustc`), not for build scripts; panic=abort is in the profile.
# The host's precompiled libcore was built with unwinding and references rust_eh_personality, which is
# never called with panic=abort: define it as 0. memcpy/memset come from the C library (-lc) on the host;
# on bare-metal targets compiler_builtins provides them.
cargo rustc --locked --manifest-path "$manifest" --release --target-dir "$target_dir/host" -j2 -- \
    -C link-arg=-nostartfiles -C link-arg=-lc -C link-arg=-Wl,--defsym=rust_eh_personality=0
bin="$target_dir/host/release/controller-nostd-check"
test -f "$bin"
if command -v nm >/dev/null; then
    # Captured first: with pipefail, `nm | grep -q` fails when grep closes the pipe early.
    symbols="$(nm -C "$bin")"
    if grep -E ' std::' <<<"$symbols"; then
        echo "error: std symbols in the no_std binary" >&2
        exit 1
    fi
    # The controller step must be present (kept by the #[used] static), else the proof is empty.
    if ! grep -Eq 'controller::controller::Controller.*::(step|run_once)' <<<"$symbols"; then
        echo "error: controller code was not linked into the check binary" >&2
        exit 1
    fi
fi
echo "host: ok ($(stat -c %s "$bin") bytes)"
done_any=1

echo "== thumbv7em-none-eabihf"
# The toolchain the firmware uses (rustup's target within a time bound, else Debian's Rust with
# -Z build-std=core): firmware/toolchain.sh.
# shellcheck source=firmware/toolchain.sh
source "$here/../../firmware/toolchain.sh"
if thumb_toolchain "${WMM_FIRMWARE_TOOLCHAIN:-auto}"; then
    env -u CARGO_TARGET_DIR "${THUMB_CARGO[@]}" build --locked --manifest-path "$manifest" --release \
        --target thumbv7em-none-eabihf --target-dir "$target_dir/thumb-$THUMB_KIND" "${THUMB_FLAGS[@]}" -j2
    echo "thumbv7em-none-eabihf ($THUMB_KIND toolchain): ok"
else
    echo "no toolchain for thumbv7em-none-eabihf; skipping"
fi
test "$done_any" = 1
