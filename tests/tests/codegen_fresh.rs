//! The checked-in generated files are fresh: regenerating in memory gives the same bytes.
//!
//! This is the test behind `cargo xtask codegen --check`: when a robot
//! description changes without `cargo xtask codegen`, it names the stale file.

use codegen::generate::{generate, modlist::module_list};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn checked_in_model_sources_are_fresh() {
    let robots = tests::robots();
    assert!(!robots.is_empty(), "no robot under model/robots");
    let mut stale = Vec::new();
    for (name, yaml) in &robots {
        let g = generate(yaml).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            &g.name,
            name,
            "{}: the robot's name must equal its directory",
            yaml.display()
        );
        let path = root().join(format!("model/src/{name}.rs"));
        if std::fs::read_to_string(&path).ok().as_deref() != Some(g.source.as_str()) {
            stale.push(format!("model/src/{name}.rs"));
        }
    }
    let names: Vec<String> = robots.iter().map(|(n, _)| n.clone()).collect();
    let lib = std::fs::read_to_string(root().join("model/src/lib.rs")).unwrap_or_default();
    if lib != module_list(&names) {
        stale.push("model/src/lib.rs".to_owned());
    }
    assert!(
        stale.is_empty(),
        "stale generated files (run `cargo xtask codegen`): {stale:?}"
    );
}
