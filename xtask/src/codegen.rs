//! `cargo xtask codegen [--check] [--robot PATH] [--out DIR]`: regenerate the model crate.
//!
//! Every robot `model/robots/<name>/robot.yaml` (sorted by name) becomes
//! `model/src/<name>.rs`, and the set of names becomes the module list
//! `model/src/lib.rs`. Generation is atomic: everything is generated in memory
//! first, and only when every robot succeeded are files written, each through a
//! temporary file renamed into place in the same directory. Files whose bytes
//! are already right are left untouched (their modification times too).
//!
//! - `--check` writes nothing and fails naming every stale, missing or orphaned file.
//! - `--robot PATH` generates one description. Without `--out` its module goes to
//!   `model/src/<name>.rs` and the module list is recomputed from the robot
//!   directories plus this name (it depends only on names, not on contents).
//! - `--out DIR` writes `<DIR>/<name>.rs` only and never touches the module list:
//!   an out-of-tree crate includes the module itself next to `pub use model::{ArmJoint, Dynamics, ForwardTerms, JointKind, MassFactor, ReducedTerms, ResidualPartials, trig};`.

use anyhow::{Context, Result, bail};
use codegen::generate::{Generated, HEADER, generate, modlist::module_list};
use std::collections::BTreeMap;
use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};

/// Command-line arguments of `cargo xtask codegen`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Write nothing; exit non-zero naming every file that is stale.
    #[arg(long)]
    pub check: bool,
    /// Generate only this description (a robot.yaml) instead of every model/robots/*/robot.yaml.
    #[arg(long, value_name = "PATH")]
    pub robot: Option<PathBuf>,
    /// Write the module(s) into DIR instead of model/src; the module list is not touched.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Every `<robots>/<name>/robot.yaml`, sorted by directory name.
pub fn discover(robots: &Path) -> Result<Vec<(String, PathBuf)>> {
    let mut found = Vec::new();
    let entries = std::fs::read_dir(robots)
        .with_context(|| format!("{}: cannot list robot directories", robots.display()))?;
    for entry in entries {
        let entry = entry
            .with_context(|| format!("{}: cannot list robot directories", robots.display()))?;
        let yaml = entry.path().join("robot.yaml");
        if entry.path().is_dir() && yaml.is_file() {
            found.push((entry.file_name().to_string_lossy().into_owned(), yaml));
        }
    }
    found.sort();
    Ok(found)
}

/// The files a run should leave on disk: path -> exact bytes, plus the orphans to remove.
#[derive(Debug, Default)]
pub struct Plan {
    /// Every file to be written, with its contents.
    pub files: BTreeMap<PathBuf, String>,
    /// Generated files (recognised by their header) that no robot produces any more.
    pub orphans: Vec<PathBuf>,
}

/// Runs `cargo xtask codegen`.
pub fn run(args: Args) -> Result<()> {
    let root = crate::workspace::root()?;
    let src = root.join("model/src");
    let robots_dir = root.join("model/robots");
    let all = discover(&robots_dir)?;
    let targets: Vec<(Option<String>, PathBuf)> = match &args.robot {
        Some(p) => vec![(None, p.clone())],
        None => all
            .iter()
            .map(|(n, p)| (Some(n.clone()), p.clone()))
            .collect(),
    };
    if targets.is_empty() {
        bail!(
            "{}: no robot found (expected <name>/robot.yaml directories)",
            robots_dir.display()
        );
    }
    let generated = generate_all(&targets)?;
    let out = args.out.clone().unwrap_or_else(|| src.clone());
    let mut plan = Plan::default();
    for g in &generated {
        plan.files
            .insert(out.join(format!("{}.rs", g.name)), g.source.clone());
    }
    if args.out.is_none() {
        let mut names: Vec<String> = all.iter().map(|(n, _)| n.clone()).collect();
        names.extend(generated.iter().map(|g| g.name.clone()));
        plan.files.insert(src.join("lib.rs"), module_list(&names));
        if args.robot.is_none() {
            plan.orphans = orphans(&src, &plan)?;
        }
    }
    for g in &generated {
        let s = &g.stats;
        println!(
            "{:<16} derive {:>8.3} s  verify {:>8.3} s  emit {:>7.3} s  ops {:>9} -> {:>7} after CSE  partials {:>7}  {:>6} lines",
            g.name,
            s.derive.as_secs_f64(),
            s.verify.as_secs_f64(),
            s.emit.as_secs_f64(),
            s.ops_before.total,
            s.ops_after.total,
            s.ops_derivatives.total,
            s.lines
        );
        for w in &g.warnings {
            println!("  warning: {}: {w}", g.name);
        }
    }
    if args.check {
        check(&plan, &root)
    } else {
        write(&plan, &root)
    }
}

/// Generates every target in memory; on any failure reports all failures and writes nothing.
fn generate_all(targets: &[(Option<String>, PathBuf)]) -> Result<Vec<Generated>> {
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(targets.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.enable_steady_tick(std::time::Duration::from_millis(100));
        b
    });
    let mut ok = Vec::new();
    let mut errors = Vec::new();
    for (dir_name, yaml) in targets {
        if let Some(b) = &bar {
            b.set_message(yaml.display().to_string());
        }
        match generate(yaml) {
            Ok(g) => match dir_name {
                Some(n) if *n != g.name => errors.push(format!(
                    "{}: name: the robot is called '{}' but its directory is '{n}' (they must match)",
                    yaml.display(),
                    g.name
                )),
                _ => ok.push(g),
            },
            Err(e) => errors.push(e.to_string()),
        }
        if let Some(b) = &bar {
            b.inc(1);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let mut seen = std::collections::BTreeSet::new();
    for g in &ok {
        if !seen.insert(g.name.clone()) {
            errors.push(format!("robot name '{}' is generated twice", g.name));
        }
    }
    if !errors.is_empty() {
        for e in &errors {
            eprintln!("error: {e}");
        }
        bail!(
            "{} of {} robots failed; nothing was written",
            errors.len(),
            targets.len()
        );
    }
    Ok(ok)
}

/// Generated files in `dir` (first line is the header) that the plan does not produce.
fn orphans(dir: &Path, plan: &Plan) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for entry in
        std::fs::read_dir(dir).with_context(|| format!("{}: cannot list", dir.display()))?
    {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "rs") && !plan.files.contains_key(&path) {
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            if text.lines().next() == Some(HEADER) {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

fn rel<'a>(p: &'a Path, root: &Path) -> std::path::Display<'a> {
    p.strip_prefix(root).unwrap_or(p).display()
}

/// Fails naming every file whose bytes differ from the plan, and every orphan.
pub fn check(plan: &Plan, root: &Path) -> Result<()> {
    let mut stale = Vec::new();
    for (path, want) in &plan.files {
        match std::fs::read(path) {
            Ok(have) if have == want.as_bytes() => {}
            Ok(_) => stale.push(format!("{} is stale", rel(path, root))),
            Err(_) => stale.push(format!("{} is missing", rel(path, root))),
        }
    }
    for o in &plan.orphans {
        stale.push(format!(
            "{} is generated but no robot produces it any more",
            rel(o, root)
        ));
    }
    if stale.is_empty() {
        println!("codegen --check: {} files fresh", plan.files.len());
        return Ok(());
    }
    for s in &stale {
        eprintln!("stale: {s}");
    }
    bail!(
        "{} generated files are stale; run `cargo xtask codegen`",
        stale.len()
    )
}

/// Writes every changed file atomically, then removes orphans.
pub fn write(plan: &Plan, root: &Path) -> Result<()> {
    let mut changed = 0;
    for (path, want) in &plan.files {
        if std::fs::read(path).is_ok_and(|have| have == want.as_bytes()) {
            continue;
        }
        write_atomic(path, want.as_bytes())?;
        println!("wrote {}", rel(path, root));
        changed += 1;
    }
    for o in &plan.orphans {
        std::fs::remove_file(o)
            .with_context(|| format!("{}: cannot remove orphaned generated file", o.display()))?;
        println!("removed {}", rel(o, root));
        changed += 1;
    }
    if changed == 0 {
        println!("all {} files already up to date", plan.files.len());
    }
    Ok(())
}

/// Writes `bytes` to a temporary file next to `path` and renames it over `path`,
/// so a reader (or a crash) never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create directory", dir.display()))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes).with_context(|| format!("{}: cannot write", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: cannot rename into place", path.display())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh empty directory and its path; the directory is removed when the guard drops.
    fn temp_dir(tag: &str) -> (tempfile::TempDir, PathBuf) {
        let guard = tempfile::Builder::new()
            .prefix(&format!("xtask-codegen-{tag}-"))
            .tempdir()
            .expect("temp dir");
        let d = guard.path().to_path_buf();
        (guard, d)
    }

    #[test]
    fn discovery_is_sorted_and_skips_directories_without_yaml() {
        let (_guard, d) = temp_dir("discover");
        for n in ["zeta", "alpha", "mid"] {
            std::fs::create_dir_all(d.join(n)).expect("dir");
            std::fs::write(d.join(n).join("robot.yaml"), "name: x\n").expect("yaml");
        }
        std::fs::create_dir_all(d.join("empty")).expect("dir");
        let names: Vec<String> = discover(&d)
            .expect("discover")
            .into_iter()
            .map(|(n, _)| n)
            .collect();
        assert_eq!(names, ["alpha", "mid", "zeta"]);
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let (_guard, d) = temp_dir("atomic");
        let p = d.join("f.rs");
        write_atomic(&p, b"one").expect("write");
        write_atomic(&p, b"two").expect("rewrite");
        assert_eq!(std::fs::read(&p).expect("read"), b"two");
        let left: Vec<_> = std::fs::read_dir(&d).expect("list").collect();
        assert_eq!(left.len(), 1, "temporary file left behind");
    }

    #[test]
    fn check_names_stale_missing_and_orphaned_files_and_write_fixes_them() {
        let (_guard, d) = temp_dir("check");
        let fresh = d.join("fresh.rs");
        let stale = d.join("stale.rs");
        let orphan = d.join("old.rs");
        std::fs::write(&fresh, "a").expect("w");
        std::fs::write(&stale, "old").expect("w");
        std::fs::write(&orphan, format!("{HEADER}\n")).expect("w");
        std::fs::write(d.join("hand.rs"), "//! hand written\n").expect("w");
        let mut plan = Plan::default();
        plan.files.insert(fresh.clone(), "a".into());
        plan.files.insert(stale.clone(), "new".into());
        plan.files.insert(d.join("missing.rs"), "m".into());
        plan.orphans = orphans(&d, &plan).expect("orphans");
        assert_eq!(
            plan.orphans,
            vec![orphan.clone()],
            "only files with the header are orphans"
        );
        let err = check(&plan, &d).expect_err("stale files must fail the check");
        assert!(
            err.to_string().contains("3 generated files are stale"),
            "{err}"
        );
        assert_eq!(
            std::fs::read_to_string(&stale).expect("r"),
            "old",
            "check must not write"
        );
        write(&plan, &d).expect("write");
        plan.orphans.clear();
        check(&plan, &d).expect("fresh after write");
        assert!(!orphan.exists());
        assert!(
            d.join("hand.rs").exists(),
            "hand-written files are never removed"
        );
    }
}
