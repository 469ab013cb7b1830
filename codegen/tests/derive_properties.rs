//! Every shipped robot derives and passes verification, in symbolic and numeric parameter mode.

use codegen::derive::{Method, VerifyOptions, derive, verify_with};
use codegen::description::{ParamMode, load};
use std::path::PathBuf;
use std::time::Instant;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn check(rel: &str, mode: ParamMode, states: usize) {
    let mut robot = load(&root().join(rel)).unwrap_or_else(|e| panic!("{e}"));
    robot.parameters = mode;
    let t0 = Instant::now();
    let mut d = derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let t_derive = t0.elapsed();
    let opts = VerifyOptions {
        states,
        ..Default::default()
    };
    let report = verify_with(&mut d, &opts).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "{rel} {mode:?}: derive {t_derive:?}, {} nodes, verify {:?}\n{report}",
        d.arena.len(),
        t0.elapsed() - t_derive
    );
    assert_eq!(report.checks.len(), 9);
    assert_eq!(report.tolerance, opts.tolerance);
    for c in &report.checks {
        match c.method {
            Method::Numeric { states: s, .. } | Method::Sampled { states: s, .. } => {
                assert_eq!(s, states, "{}", c.property);
            }
            Method::Exact | Method::ExactToRounding { .. } => {}
        }
    }
    // Definiteness and rank have no residual: they can only be sampled, never proven.
    for c in &report.checks[5..] {
        assert!(
            matches!(c.method, Method::Sampled { .. }),
            "{}: {:?}",
            c.property,
            c.method
        );
    }
}

#[test]
fn small_robots_verify_in_both_modes() {
    for rel in [
        "tests/robots/diffdrive/robot.yaml",
        "tests/robots/planar2/robot.yaml",
        "model/robots/paper/robot.yaml",
    ] {
        for mode in [ParamMode::Symbolic, ParamMode::Numeric] {
            check(rel, mode, 200);
        }
    }
}

#[test]
fn offset_base_and_arm7_verify() {
    for rel in [
        "model/robots/offset_base/robot.yaml",
        "model/robots/arm7/robot.yaml",
    ] {
        for mode in [ParamMode::Symbolic, ParamMode::Numeric] {
            check(rel, mode, 20);
        }
    }
}
