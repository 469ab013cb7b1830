# Sourced by firmware/build.sh, controller/nostd-check/run.sh and .ci/run: picks a Rust toolchain
# that can build for thumbv7em-none-eabihf.
#
# thumb_toolchain [auto|rustup|debian] sets
#   THUMB_KIND   rustup or debian,
#   THUMB_CARGO  the cargo command (an array, with the environment it needs),
#   THUMB_FLAGS  the extra cargo arguments (an array),
# and returns 1 when no toolchain is usable.
#  - rustup: the rustup toolchain with its prebuilt target; `rustup target add` is tried when the
#    target is missing, bounded by WMM_RUSTUP_TIMEOUT seconds (default 180) so that a hung download
#    cannot hang the build.
#  - debian: Debian's packages rustc-web, cargo-web, rust-web-src and lld-19 (/usr/bin/rustc and
#    /usr/bin/cargo), building core from source with -Z build-std=core under RUSTC_BOOTSTRAP=1
#    and linking with ld.lld-19.
thumb_toolchain() {
    local mode="${1:-auto}"
    THUMB_KIND=""
    THUMB_CARGO=()
    THUMB_FLAGS=()
    if [ "$mode" != debian ] && command -v rustup >/dev/null 2>&1; then
        if ! rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf; then
            timeout "${WMM_RUSTUP_TIMEOUT:-180}" rustup target add thumbv7em-none-eabihf >&2 ||
                echo "rustup could not install thumbv7em-none-eabihf within ${WMM_RUSTUP_TIMEOUT:-180} s" >&2
        fi
        if rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf; then
            THUMB_KIND=rustup
            THUMB_CARGO=(cargo)
            return 0
        fi
    fi
    if [ "$mode" = rustup ]; then
        return 1
    fi
    if [ -x /usr/bin/cargo ] && [ -x /usr/bin/rustc ] && command -v ld.lld-19 >/dev/null 2>&1 &&
        [ -d "$(/usr/bin/rustc --print sysroot)/lib/rustlib/src/rust/library/core" ]; then
        THUMB_KIND=debian
        THUMB_CARGO=(env RUSTC_BOOTSTRAP=1 RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc
            CARGO_TARGET_THUMBV7EM_NONE_EABIHF_LINKER=ld.lld-19 /usr/bin/cargo)
        THUMB_FLAGS=(-Z build-std=core)
        return 0
    fi
    return 1
}
