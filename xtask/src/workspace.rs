//! The workspace root, found at run time from the current directory.
//!
//! A root compiled in (`env!("CARGO_MANIFEST_DIR")`) would make an xtask binary built in one
//! clone act on another clone whenever the two share a target directory; the directory the
//! command is run from is the one the user means.

use anyhow::{Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The nearest directory at or above the current one holding this workspace: a `Cargo.toml`
/// with a `[workspace]` table next to `model/robots` and `xtask/`.
///
/// # Errors
/// When the current directory cannot be read or no such directory encloses it.
pub fn root() -> Result<PathBuf> {
    let here = std::env::current_dir()?;
    match enclosing_root(&here) {
        Some(root) => Ok(root),
        None => bail!(
            "{}: not inside the workspace (no Cargo.toml with [workspace] next to model/robots at or above it); run cargo xtask from the repository",
            here.display()
        ),
    }
}

/// The Cargo target directory this binary was built in (`<target>/<profile>/xtask`).
///
/// # Errors
/// When the running binary's path cannot be read or is not inside a target directory.
pub fn target_dir() -> Result<PathBuf> {
    if let Some(dir) = std::env::var_os("CARGO_TARGET_DIR") {
        let dir = PathBuf::from(dir);
        return Ok(if dir.is_absolute() {
            dir
        } else {
            root()?.join(dir)
        });
    }
    let exe = std::env::current_exe()
        .map_err(|e| anyhow::anyhow!("cannot locate the running xtask binary: {e}"))?;
    exe.parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .ok_or_else(|| anyhow::anyhow!("the xtask binary is not inside a Cargo target directory"))
}

/// `cargo run --release [-q] -p controller --features sim --bin <bin> --` from `root`: one of the
/// simulator's binaries (sim, pil, identify), built if needed, its arguments appended by the caller.
/// `quiet` hides cargo's own output.
pub fn simulator_bin(root: &Path, bin: &str, quiet: bool) -> Command {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root).args(["run", "--release"]);
    if quiet {
        cmd.arg("-q");
    }
    cmd.args(["-p", "controller", "--features", "sim", "--bin", bin, "--"]);
    cmd
}

/// The nearest ancestor of `start` (itself included) that is the workspace root.
fn enclosing_root(start: &Path) -> Option<PathBuf> {
    start
        .ancestors()
        .find(|dir| {
            let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap_or_default();
            manifest.lines().any(|l| l.trim() == "[workspace]")
                && dir.join("model/robots").is_dir()
                && dir.join("xtask").is_dir()
        })
        .map(Path::to_path_buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_is_found_from_any_directory_below_it() {
        let guard = tempfile::Builder::new()
            .prefix("xtask-root-")
            .tempdir()
            .expect("temp dir");
        let d = guard.path().to_path_buf();
        std::fs::create_dir_all(d.join("model/robots/r")).expect("dirs");
        std::fs::create_dir_all(d.join("xtask/src")).expect("dirs");
        std::fs::write(d.join("Cargo.toml"), "[workspace]\nmembers = []\n").expect("manifest");
        // A member's own manifest has no [workspace] table: the search goes past it.
        std::fs::write(d.join("xtask/Cargo.toml"), "[package]\nname = \"x\"\n").expect("member");
        assert_eq!(enclosing_root(&d.join("xtask/src")), Some(d.clone()));
        assert_eq!(enclosing_root(&d.join("model/robots/r")), Some(d.clone()));
        assert_eq!(enclosing_root(&d), Some(d.clone()));
        // A workspace without the robots is some other project.
        std::fs::remove_dir_all(d.join("model")).expect("rm");
        assert_eq!(enclosing_root(&d.join("xtask/src")), None);
    }
}
