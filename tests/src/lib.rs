//! Test support: the independent numeric rigid-body oracle used only to check generated models,
//! and the list of checked-in robots the integration tests iterate over.

pub mod oracle;

use std::path::{Path, PathBuf};

/// Every checked-in robot as (directory name, path of its `robot.yaml`), sorted by name:
/// the descriptions `cargo xtask codegen` regenerates from `model/robots/<name>/`.
pub fn robots() -> Vec<(String, PathBuf)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model/robots");
    let mut v: Vec<(String, PathBuf)> = std::fs::read_dir(&dir)
        .expect("model/robots exists")
        .filter_map(|e| {
            let e = e.ok()?;
            let yaml = e.path().join("robot.yaml");
            yaml.is_file()
                .then(|| (e.file_name().to_string_lossy().into_owned(), yaml))
        })
        .collect();
    v.sort();
    v
}
