#!/usr/bin/env bash
# Builds the firmware (release, thumbv7em-none-eabihf) with the toolchain firmware/toolchain.sh
# picks and prints the ELF's path as the last line of stdout (everything else goes to stderr).
#   WMM_FIRMWARE_TOOLCHAIN  auto (default), rustup or debian;
#   WMM_FIRMWARE_CONFIG     the settings file `cargo xtask pil` writes (default: the paper's);
#   WMM_FIRMWARE_ROBOT      the robot feature (default paper: see firmware/Cargo.toml);
#   CARGO_TARGET_DIR        the workspace target directory (default ../target); the firmware goes
#                           to its firmware/<toolchain>/ sub-directory.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=firmware/toolchain.sh
source "$here/toolchain.sh"
mode="${WMM_FIRMWARE_TOOLCHAIN:-auto}"
if ! thumb_toolchain "$mode"; then
    echo "error: no toolchain for thumbv7em-none-eabihf ($mode): install the rustup target, or Debian's rustc-web cargo-web rust-web-src lld-19" >&2
    exit 1
fi
target_dir="${CARGO_TARGET_DIR:-$here/../target}/firmware/$THUMB_KIND"
echo "firmware: building with the $THUMB_KIND toolchain into $target_dir" >&2
# The build runs in firmware/ so that its .cargo/config.toml (target, link script) applies.
cd "$here"
robot="${WMM_FIRMWARE_ROBOT:-paper}"
env -u CARGO_TARGET_DIR "${THUMB_CARGO[@]}" build --locked --release --target thumbv7em-none-eabihf \
    --no-default-features --features "$robot" --target-dir "$target_dir" "${THUMB_FLAGS[@]}" -j2 >&2
echo "$target_dir/thumbv7em-none-eabihf/release/wmm-firmware"
