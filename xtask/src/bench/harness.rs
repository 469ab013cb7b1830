//! The bench harness: a generated Cargo workspace under `target/bench/harness/`, built and run.
//!
//! Layout: `kit/` (timing loop, seeded inputs), one crate `robots/<name>/` per robot holding its
//! emitted module and a `run` function that instantiates every generated function in f64 and
//! times it next to the oracle, and `runner/` that calls each robot and prints one JSON line per
//! robot. Each robot is its own crate so that its release build time is measured on its own: the
//! generated functions are generic, so their machine code is produced where they are instantiated,
//! which is that crate. Dependencies are built once into the harness's own target directory (see
//! [`PORTABLE_RUSTFLAGS`]) with the workspace's `Cargo.lock` and profiles, and reused; `codegen`,
//! `model` and `tests` are copied in at write time, so the run is immune to edits made meanwhile.

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// The rustc flags of the portable harness build: the workspace's release profile (opt-level 3)
/// without LLVM's SLP vectorizer, which rustc runs at opt-level 3 only.
///
/// In the generated straight-line functions that pass packs pairs of unrelated scalar operations
/// into SSE2 registers; the shuffles that gather them and the 16-byte spills of the pairs made
/// arm7's `coriolis_matrix` 38.2 KB of machine code against 33.7 KB without it, on a core whose
/// instruction cache holds 32 KB (BENCHMARKS.md, "The SLP vectorizer and the emission order"). The
/// generated code is the same either way; docs/generated-api.md says how to build it the same way.
/// The harness builds in a target directory of its own (`target/bench-portable`), so that the
/// project's artifacts, built without these flags, are neither rebuilt nor replaced.
pub const PORTABLE_RUSTFLAGS: &str = "-C no-vectorize-slp";

/// The timing kit's source.
const KIT_LIB: &str = include_str!("template/kit_lib.rs");
/// A robot crate's source; `__ROBOT__` stands for the module name.
const ROBOT_LIB: &str = include_str!("template/robot_lib.rs");

/// One robot to put in the harness.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Module name.
    pub name: String,
    /// Its description (the oracle loads it at run time).
    pub yaml: PathBuf,
    /// The emitted module source.
    pub source: String,
}

/// The harness workspace at `dir`, with the project root it depends on.
#[derive(Debug)]
pub struct Harness {
    /// `target/bench/harness`.
    pub dir: PathBuf,
    /// The project's workspace root (path dependencies on `model`, `tests`, `codegen`).
    pub root: PathBuf,
    /// The Cargo target directory (`target/bench-portable`, or `target/bench-native` for `--native`).
    pub target_dir: PathBuf,
    /// RUSTFLAGS for the harness build ([`PORTABLE_RUSTFLAGS`], or `-C target-cpu=native` for
    /// `--native`).
    pub rustflags: String,
}

pub(crate) fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("{}: cannot create directory", parent.display()))?;
    }
    std::fs::write(path, text).with_context(|| format!("{}: cannot write", path.display()))
}

/// The package name of a robot's crate.
fn package(name: &str) -> String {
    format!("bench_{name}")
}

/// The manifest of a robot crate (and of the warm-up crate, which must match it); `up` leads
/// from the crate to the harness root.
fn robot_manifest(pkg: &str, up: &str) -> String {
    format!(
        "[package]\nname = \"{pkg}\"\nversion = \"0.0.0\"\nedition = \"2024\"\npublish = false\n\n\
         [dependencies]\nbench_kit = {{ path = \"{up}/kit\" }}\n\
         model = {{ path = \"{up}/model\", features = [\"std\"] }}\n\
         tests = {{ path = \"{up}/tests\" }}\ncodegen = {{ path = \"{up}/codegen\" }}\n\
         nalgebra = {{ version = \"0.35\", features = [\"std\"] }}\nserde_json = \"1\"\n"
    )
}

/// Copies `from` to `to` recursively, skipping `target` directories.
pub(crate) fn copy_tree(from: &Path, to: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(to)
        .with_context(|| format!("{}: cannot create directory", to.display()))?;
    for entry in
        std::fs::read_dir(from).with_context(|| format!("{}: cannot list", from.display()))?
    {
        let entry = entry.with_context(|| format!("{}: cannot list", from.display()))?;
        let (src, dst) = (entry.path(), to.join(entry.file_name()));
        if src.is_dir() {
            if entry.file_name() != "target" {
                copy_tree(&src, &dst)?;
            }
        } else {
            std::fs::copy(&src, &dst).with_context(|| format!("{}: cannot copy", src.display()))?;
        }
    }
    Ok(())
}

/// The project's root manifest without its `[workspace]` table: package defaults, lints,
/// dependency versions and profiles, which the snapshot crates inherit unchanged.
pub(crate) fn inherited_manifest(root_manifest: &str) -> String {
    let mut out = String::new();
    let mut in_workspace_table = false;
    for line in root_manifest.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            in_workspace_table = t == "[workspace]";
        }
        if !in_workspace_table {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The crates of the project the harness depends on; they are snapshotted into the harness so
/// that edits made while the bench runs neither trigger rebuilds nor mix versions.
const SNAPSHOT: [&str; 4] = ["codegen", "controller", "model", "tests"];

impl Harness {
    /// Writes the whole workspace for `entries`, replacing any previous robots.
    pub fn write(&self, entries: &[Entry]) -> anyhow::Result<()> {
        let robots_dir = self.dir.join("robots");
        if robots_dir.exists() {
            std::fs::remove_dir_all(&robots_dir)
                .with_context(|| format!("{}: cannot clear", robots_dir.display()))?;
        }
        // The workspace's profiles, dependency versions and lock file, so that dependency
        // artifacts are shared and the snapshot crates build as they do in the project.
        let root_manifest = self.root.join("Cargo.toml");
        let inherited = std::fs::read_to_string(&root_manifest)
            .with_context(|| format!("{}: cannot read", root_manifest.display()))?;
        write(
            &self.dir.join("Cargo.toml"),
            &format!(
                "# Written by cargo xtask bench; do not edit.\n[workspace]\nresolver = \"3\"\n\
                 members = [\"kit\", \"warm\", \"runner\", \"robots/*\", \"codegen\", \"model\", \"tests\"]\n\n{}",
                inherited_manifest(&inherited)
            ),
        )?;
        for krate in SNAPSHOT {
            let dst = self.dir.join(krate);
            if dst.exists() {
                std::fs::remove_dir_all(&dst)
                    .with_context(|| format!("{}: cannot clear", dst.display()))?;
            }
            copy_tree(&self.root.join(krate), &dst)?;
        }
        let lock = self.root.join("Cargo.lock");
        std::fs::copy(&lock, self.dir.join("Cargo.lock"))
            .with_context(|| format!("{}: cannot copy", lock.display()))?;
        write(
            &self.dir.join("kit/Cargo.toml"),
            "[package]\nname = \"bench_kit\"\nversion = \"0.0.0\"\nedition = \"2024\"\npublish = false\n\n\
             [dependencies]\nrand_chacha = { version = \"0.10\", default-features = false }\n\
             rand_core = { version = \"0.10\", default-features = false }\n",
        )?;
        write(&self.dir.join("kit/src/lib.rs"), KIT_LIB)?;
        // A crate with exactly a robot crate's dependencies but no module: building it first
        // keeps dependency compilation out of the first robot's measured time.
        write(
            &self.dir.join("warm/Cargo.toml"),
            &robot_manifest("bench_warm", ".."),
        )?;
        write(
            &self.dir.join("warm/src/lib.rs"),
            "//! Dependency warm-up of the bench harness.\npub use model::Dynamics;\n",
        )?;
        let mut runner_deps = String::new();
        let mut runner_calls = String::new();
        for e in entries {
            let dir = robots_dir.join(&e.name);
            let pkg = package(&e.name);
            write(&dir.join("Cargo.toml"), &robot_manifest(&pkg, "../.."))?;
            write(
                &dir.join("src/lib.rs"),
                &ROBOT_LIB.replace("__ROBOT__", &e.name),
            )?;
            write(&dir.join(format!("src/{}.rs", e.name)), &e.source)?;
            runner_deps.push_str(&format!("{pkg} = {{ path = \"../robots/{}\" }}\n", e.name));
            let yaml = e.yaml.display().to_string();
            runner_calls.push_str(&format!(
                "        ({:?}, {:?}, {pkg}::run),\n",
                e.name, yaml
            ));
        }
        write(
            &self.dir.join("runner/Cargo.toml"),
            &format!(
                "[package]\nname = \"bench_runner\"\nversion = \"0.0.0\"\nedition = \"2024\"\npublish = false\n\n\
                 [dependencies]\nbench_kit = {{ path = \"../kit\" }}\nserde_json = \"1\"\n{runner_deps}"
            ),
        )?;
        write(
            &self.dir.join("runner/src/main.rs"),
            &format!(
                "//! Runs every robot's timings and prints one JSON line each (written by cargo xtask bench).\n\n\
                 type Run = fn(&str, &bench_kit::Config) -> Result<serde_json::Value, String>;\n\n\
                 fn main() -> std::process::ExitCode {{\n    let cfg = bench_kit::Config::from_args();\n\
                 \x20   let robots: &[(&str, &str, Run)] = &[\n{runner_calls}    ];\n\
                 \x20   for (name, yaml, run) in robots {{\n        match run(yaml, &cfg) {{\n\
                 \x20           Ok(v) => println!(\"{{v}}\"),\n            Err(e) => {{\n\
                 \x20               eprintln!(\"error: {{name}}: {{e}}\");\n                return std::process::ExitCode::FAILURE;\n\
                 \x20           }}\n        }}\n    }}\n    std::process::ExitCode::SUCCESS\n}}\n"
            ),
        )?;
        Ok(())
    }

    /// `cargo build --release -j2 -p <package>` in the harness; returns the wall time.
    fn cargo_build(&self, package: &str) -> anyhow::Result<Duration> {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let t = Instant::now();
        let out = Command::new(cargo)
            .args([
                "build",
                "--release",
                "-j2",
                "--quiet",
                "-p",
                package,
                "--manifest-path",
            ])
            .arg(self.dir.join("Cargo.toml"))
            .env("CARGO_TARGET_DIR", &self.target_dir)
            .env("RUSTFLAGS", &self.rustflags)
            .output()
            .with_context(|| format!("cannot run cargo to build harness package {package}"))?;
        let elapsed = t.elapsed();
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            let tail: Vec<&str> = err.lines().rev().take(40).collect();
            let tail: Vec<&str> = tail.into_iter().rev().collect();
            bail!(
                "{}: harness package {package} failed to build:\n{}",
                self.dir.display(),
                tail.join("\n")
            );
        }
        Ok(elapsed)
    }

    /// Builds the kit and its dependencies (untimed warm-up), then each robot crate on its own
    /// (timed: the release compile time of its module), then the runner. Returns (name, time).
    pub fn build(
        &self,
        entries: &[Entry],
        progress: &dyn Fn(&str),
    ) -> anyhow::Result<Vec<(String, Duration)>> {
        progress("building harness dependencies (release)");
        self.cargo_build("bench_warm")?;
        let mut times = Vec::new();
        for e in entries {
            progress(&format!("compiling {} in release", e.name));
            let t = self.cargo_build(&package(&e.name))?;
            times.push((e.name.clone(), t));
        }
        progress("linking runner");
        self.cargo_build("bench_runner")?;
        Ok(times)
    }

    /// Runs the runner `rounds` times; one JSON object per robot, in entry order, each number the
    /// median over the rounds (the other fields from the first round).
    ///
    /// `after_round` runs after each round (the Pinocchio comparison times its side there). Returns the
    /// medians and every round's objects.
    pub fn run_rounds(
        &self,
        rounds: usize,
        samples: usize,
        sample_us: u64,
        progress: &dyn Fn(&str),
        after_round: &mut dyn FnMut() -> anyhow::Result<()>,
    ) -> anyhow::Result<(Vec<serde_json::Value>, Vec<Vec<serde_json::Value>>)> {
        let mut runs = Vec::with_capacity(rounds);
        for r in 0..rounds {
            progress(&format!("timing, round {} of {rounds}", r + 1));
            runs.push(self.run(samples, sample_us)?);
            after_round()?;
        }
        Ok((median_of_runs(&runs), runs))
    }

    /// Runs the runner once; one JSON object per robot, in entry order.
    pub fn run(&self, samples: usize, sample_us: u64) -> anyhow::Result<Vec<serde_json::Value>> {
        let exe = self.target_dir.join("release/bench_runner");
        let out = Command::new(&exe)
            .args([
                "--samples",
                &samples.to_string(),
                "--sample-us",
                &sample_us.to_string(),
            ])
            .output()
            .with_context(|| format!("{}: cannot run", exe.display()))?;
        if !out.status.success() {
            bail!(
                "{}: harness run failed: {}",
                exe.display(),
                String::from_utf8_lossy(&out.stderr).trim()
            );
        }
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| {
                serde_json::from_str(l)
                    .with_context(|| format!("harness printed a line that is not JSON: {l}"))
            })
            .collect()
    }
}

/// The median of the finite values of `xs` (an even count takes the lower middle), or None when
/// there is none.
pub(crate) fn median(mut xs: Vec<f64>) -> Option<f64> {
    xs.retain(|x| x.is_finite());
    xs.sort_by(f64::total_cmp);
    xs.get(xs.len().checked_sub(1)? / 2).copied()
}

/// Per robot and per numeric field, the median over `runs` (an even count takes the lower middle);
/// the first run supplies everything else.
fn median_of_runs(runs: &[Vec<serde_json::Value>]) -> Vec<serde_json::Value> {
    let Some(first) = runs.first() else {
        return Vec::new();
    };
    first
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let serde_json::Value::Object(obj) = v else {
                return v.clone();
            };
            let mut out = obj.clone();
            for (key, val) in out.iter_mut() {
                if !val.is_f64() {
                    continue;
                }
                let xs: Vec<f64> = runs
                    .iter()
                    .filter_map(|r| r.get(i)?.get(key)?.as_f64())
                    .collect();
                if let Some(m) = median(xs) {
                    *val = serde_json::json!(m);
                }
            }
            serde_json::Value::Object(out)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::median_of_runs;
    use serde_json::json;

    #[test]
    fn numbers_take_the_median_over_runs_and_the_rest_the_first_run() {
        let runs = vec![
            vec![json!({"robot": "a", "nq": 5, "m_ns": 30.0})],
            vec![json!({"robot": "b", "nq": 5, "m_ns": 10.0})],
            vec![json!({"robot": "c", "nq": 5, "m_ns": 20.0})],
        ];
        let out = median_of_runs(&runs);
        assert_eq!(out, vec![json!({"robot": "a", "nq": 5, "m_ns": 20.0})]);
    }
}
