//! Snapshot tests: the readable summary of every robot is reviewed.
//!
//! Snapshots live in tests/snapshots/ as `summary_<name>.snap`: coordinates, parameters,
//! what the verifier established, and for small robots every symbolic entry. The generated
//! source itself is pinned once, by `cargo xtask codegen --check` (byte comparison with what
//! the generator produces now). A change in a summary fails this test until the new snapshot
//! is reviewed: run `cargo insta review` (install with
//! `cargo install cargo-insta`), or `INSTA_UPDATE=always cargo test -p tests --test snapshots`
//! and read the diff. CI sets `INSTA_UPDATE=no` (and `CI=true`), so it never writes snapshots.

use codegen::generate::generate;
use std::path::Path;

use tests::robots;

#[test]
fn summary_of_every_robot_matches_its_snapshot() {
    let robots = robots();
    assert!(!robots.is_empty(), "no robot under model/robots");
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(Path::new(env!("CARGO_MANIFEST_DIR")).join("snapshots"));
    settings.set_prepend_module_to_snapshot(false);
    settings.set_omit_expression(true);
    let mut failures = Vec::new();
    settings.bind(|| {
        for (name, yaml) in &robots {
            let g = generate(yaml).unwrap_or_else(|e| panic!("{name}: {e}"));
            // Check every robot before failing, so one review shows every change.
            let snap = format!("summary_{name}");
            let r = std::panic::catch_unwind(|| insta::assert_snapshot!(snap.clone(), g.summary));
            if r.is_err() {
                failures.push(snap);
            }
        }
    });
    assert!(
        failures.is_empty(),
        "snapshots differ (review with `cargo insta review`): {failures:?}"
    );
}
