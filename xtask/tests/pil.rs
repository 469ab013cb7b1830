//! `cargo xtask pil` end to end: a short run matches the host f32 controller exactly, and a panic or
//! a HardFault injected into the firmware ends the run with a clear error and the last command frame
//! in the safe state (zero duty, brakes engaged, zero arm effort).
//!
//! Ignored in the ordinary test run: they need `qemu-system-arm` and a thumbv7em-none-eabihf
//! toolchain (firmware/toolchain.sh), which `.ci/run` installs before running them with --ignored.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

/// Runs `cargo xtask pil` with `args` into its own output folder; (success, stdout + stderr, folder).
fn pil(name: &str, args: &[&str]) -> (bool, String, PathBuf) {
    let out = root().join("target/pil-test").join(name);
    let o = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .current_dir(root())
        .arg("pil")
        .args(["--duration", "3", "--out"])
        .arg(&out)
        .args(args)
        .output()
        .expect("xtask runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    (o.status.success(), text, out)
}

#[test]
#[ignore = "needs qemu-system-arm and a thumbv7em toolchain; run by .ci/run"]
fn short_run_matches_the_host() {
    let (ok, text, out) = pil("ok", &[]);
    assert!(ok, "{text}");
    let m: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("metrics.json")).expect("metrics.json written"),
    )
    .expect("valid JSON");
    assert_eq!(m["steps"], 300, "{m}");
    assert_eq!(m["max_command_difference"], 0.0, "{m}");
    assert_eq!(m["fault_steps"], 0, "{m}");
    assert_eq!(m["metrics_match_host_f32_3_digits"], true, "{m}");
    for key in [
        "text_bytes",
        "bss_bytes",
        "stack_bytes",
        "instructions_per_step",
    ] {
        assert!(m[key].as_f64().is_some_and(|x| x > 0.0), "{key}: {m}");
    }
}

fn assert_safe_stop(kind: &str, expect: &[&str]) {
    let (ok, text, _) = pil(kind, &["--inject", kind, "--inject-step", "40"]);
    assert!(!ok, "the run must fail: {text}");
    for e in expect {
        assert!(text.contains(e), "missing {e:?} in: {text}");
    }
    assert!(
        text.contains("firmware at step 40")
            && text.contains("duty [0.0, 0.0], arm effort [0.0, 0.0], brakes engaged (safe)"),
        "{text}"
    );
}

#[test]
#[ignore = "needs qemu-system-arm and a thumbv7em toolchain; run by .ci/run"]
fn a_panic_stops_the_run_with_safe_outputs() {
    assert_safe_stop(
        "panic",
        &["panicked;", "wmm-firmware: panic", "deliberate panic"],
    );
}

#[test]
#[ignore = "needs qemu-system-arm and a thumbv7em toolchain; run by .ci/run"]
fn a_hard_fault_stops_the_run_with_safe_outputs() {
    assert_safe_stop("fault", &["hard fault;", "wmm-firmware: hard fault at pc"]);
}
