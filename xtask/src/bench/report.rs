//! The bench report: one table per run, power-law fits over the family, targets, BENCHMARKS.md.

use super::child::GenCost;
use super::fit::{PowerLaw, power_law};
use anyhow::{Context, bail};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The heading of the section this tool owns in BENCHMARKS.md.
pub const HEADING: &str = "## Benchmarks and scaling";
/// The section `cargo xtask bench --native` writes.
pub const HEADING_NATIVE: &str = "## Benchmarks and scaling, native CPU";

/// The section heading of a portable (`native = false`) or a `--native` run.
pub fn heading(native: bool) -> &'static str {
    if native { HEADING_NATIVE } else { HEADING }
}

/// Everything measured for one robot.
#[derive(Clone, Debug)]
pub struct Row {
    /// Module name.
    pub name: String,
    /// Arm DoF for family members (the fits use these rows).
    pub family_dof: Option<usize>,
    /// NQ = 3 + arm coordinates.
    pub nq: usize,
    /// Generation costs from the child process.
    pub generation: GenCost,
    /// Release build time of the robot's harness crate, s.
    pub build_s: f64,
    /// Harness timings (`*_ns`, medians) and oracle agreement (`check_*_rel`).
    pub eval: BTreeMap<String, f64>,
}

impl Row {
    fn ns(&self, key: &str) -> f64 {
        self.eval.get(key).copied().unwrap_or(f64::NAN)
    }

    /// Largest relative difference between generated M, C qd, G and the oracle's at one state.
    fn worst_check(&self) -> f64 {
        [
            "check_mass_rel",
            "check_gravity_rel",
            "check_coriolis_qd_rel",
        ]
        .iter()
        .map(|k| self.ns(k))
        .fold(0.0, f64::max)
    }
}

/// A robot to measure: name, description, family DoF.
pub type Target = (String, PathBuf, Option<usize>);

/// Joins the inputs of one run into rows (all in the order of `targets`).
pub fn rows(
    targets: &[Target],
    costs: Vec<GenCost>,
    builds: Vec<(String, Duration)>,
    evals: Vec<serde_json::Value>,
) -> anyhow::Result<Vec<Row>> {
    if costs.len() != targets.len() || builds.len() != targets.len() || evals.len() != targets.len()
    {
        bail!(
            "bench: {} robots but {} generations, {} builds, {} timings",
            targets.len(),
            costs.len(),
            builds.len(),
            evals.len()
        );
    }
    let mut out = Vec::new();
    for (((t, generation), (_, build)), eval) in targets.iter().zip(costs).zip(builds).zip(evals) {
        let obj = eval
            .as_object()
            .with_context(|| format!("{}: harness output is not an object", t.0))?;
        let nq = obj
            .get("nq")
            .and_then(serde_json::Value::as_u64)
            .with_context(|| format!("{}: no nq", t.0))?;
        let eval = obj
            .iter()
            .filter(|(k, _)| k.as_str() != "nq")
            .filter_map(|(k, v)| v.as_f64().map(|x| (k.clone(), x)))
            .collect();
        out.push(Row {
            name: generation.name.clone(),
            family_dof: t.2,
            nq: nq as usize,
            generation,
            build_s: build.as_secs_f64(),
            eval,
        });
    }
    Ok(out)
}

/// The `--json` object of one robot.
pub fn json(row: &Row) -> serde_json::Value {
    let g = &row.generation;
    let mut obj = serde_json::Map::new();
    obj.insert("robot".into(), row.name.clone().into());
    obj.insert("nq".into(), row.nq.into());
    for (k, v) in &row.eval {
        obj.insert(k.clone(), (*v).into());
    }
    for (k, v) in [
        ("load_ms", g.load_ms),
        ("derive_ms", g.derive_ms),
        ("verify_ms", g.verify_ms),
        ("emit_ms", g.emit_ms),
        ("derive_emit_ms", g.derive_emit_ms()),
        ("build_release_s", row.build_s),
    ] {
        obj.insert(k.into(), v.into());
    }
    obj.insert("peak_kib".into(), g.peak_kib.into());
    obj.insert("lines".into(), g.lines.into());
    obj.insert("ops_before_cse".into(), g.ops_before.into());
    obj.insert("ops_after_cse".into(), g.ops_after.into());
    serde_json::Value::Object(obj)
}

/// The generated-function columns of the table: (json key, header).
const EVALS: [(&str, &str); 13] = [
    ("mass_matrix_ns", "M"),
    ("coriolis_matrix_ns", "C"),
    ("coriolis_times_qd_ns", "C·qd"),
    ("gravity_vector_ns", "G"),
    ("reduced_mass_matrix_ns", "Mbar"),
    ("reduced_coriolis_matrix_ns", "Cbar"),
    ("reduced_gravity_vector_ns", "Gbar"),
    ("reduced_input_matrix_ns", "Bbar"),
    ("reduced_forward_terms_ns", "fwd terms"),
    ("mass_factor_ns", "LtDL"),
    ("forward_dynamics_ns", "FD"),
    ("forward_cholesky_ns", "FD chol"),
    ("inverse_dynamics_ns", "ID"),
];

fn fmt_ns(v: f64) -> String {
    if v >= 10_000.0 {
        format!("{:.1} µs", v / 1e3)
    } else if v >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// Text of a command's first output line, or "unknown".
pub(crate) fn command_line(cmd: &str, args: &[&str]) -> String {
    std::process::Command::new(cmd)
        .args(args)
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .and_then(|s| s.lines().next().map(str::to_owned))
        .unwrap_or_else(|| "unknown".to_owned())
}

/// Machine description: CPU model (`/proc/cpuinfo`), nproc and the rustc version.
pub(crate) fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".to_owned());
    let nproc = std::thread::available_parallelism().map_or(0, std::num::NonZeroUsize::get);
    format!(
        "{cpu}, nproc {nproc}, {}",
        command_line("rustc", &["--version"])
    )
}

/// The load average (1, 5, 15 min): how much other work shared the cores while the run went on.
pub(crate) fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".to_owned())
}

/// The commit the measured code was built from, marked when tracked files had local changes.
pub(crate) fn commit() -> String {
    let head = command_line("git", &["rev-parse", "--short=12", "HEAD"]);
    let dirty = std::process::Command::new("git")
        .args(["status", "--porcelain", "--untracked-files=no"])
        .output()
        .map(|o| !o.stdout.is_empty())
        .unwrap_or(false);
    if dirty {
        format!("{head} with uncommitted changes")
    } else {
        head
    }
}

/// A named cost read off a row.
type Cost = (String, Box<dyn Fn(&Row) -> f64>);

/// The fits over the family rows: (cost, fit against arm DoF n, fit against NQ).
fn fits(rows: &[Row]) -> Vec<(String, Option<PowerLaw>, Option<PowerLaw>)> {
    let fam: Vec<&Row> = rows.iter().filter(|r| r.family_dof.is_some()).collect();
    let mut costs: Vec<Cost> = vec![
        (
            "derivation + emission time".into(),
            Box::new(|r: &Row| r.generation.derive_emit_ms()),
        ),
        (
            "derivation time".into(),
            Box::new(|r: &Row| r.generation.derive_ms),
        ),
        (
            "peak memory".into(),
            Box::new(|r: &Row| r.generation.peak_kib as f64),
        ),
        (
            "emitted lines".into(),
            Box::new(|r: &Row| r.generation.lines as f64),
        ),
        (
            "ops after CSE".into(),
            Box::new(|r: &Row| r.generation.ops_after as f64),
        ),
        ("release build time".into(), Box::new(|r: &Row| r.build_s)),
    ];
    for (key, head) in EVALS {
        costs.push((format!("eval {head}"), Box::new(move |r: &Row| r.ns(key))));
    }
    for (key, head) in [
        ("oracle_crba_ns", "CRBA M_f"),
        ("oracle_rnea_bias_ns", "RNEA C_f qd_f + G_f"),
    ] {
        costs.push((format!("oracle {head}"), Box::new(move |r: &Row| r.ns(key))));
    }
    costs
        .into_iter()
        .map(|(name, f)| {
            let by_n: Vec<(f64, f64)> = fam
                .iter()
                .map(|r| (r.family_dof.unwrap_or(0) as f64, f(r)))
                .collect();
            let by_nq: Vec<(f64, f64)> = fam.iter().map(|r| (r.nq as f64, f(r))).collect();
            (name, power_law(&by_n), power_law(&by_nq))
        })
        .collect()
}

/// One target line: (what, limit, measured, met).
fn targets(rows: &[Row]) -> Vec<(String, String, String, bool)> {
    let mut out = Vec::new();
    // Both 7-DoF arms on a base: the generated family member and the shipped arm7.
    for r in rows
        .iter()
        .filter(|r| r.family_dof == Some(7) || r.name == "arm7")
    {
        for (key, head, limit) in [
            ("mass_matrix_ns", "mass_matrix", 120.0),
            ("coriolis_matrix_ns", "coriolis_matrix", 500.0),
            ("gravity_vector_ns", "gravity_vector", 120.0),
        ] {
            let v = r.ns(key);
            out.push((
                format!("{}: {head}", r.name),
                format!("<= {limit} ns"),
                format!("{v:.1} ns"),
                v <= limit,
            ));
        }
        let d = r.generation.derive_emit_ms();
        out.push((
            format!("{}: derivation + emission", r.name),
            "< 1000 ms".into(),
            format!("{d:.0} ms"),
            d < 1000.0,
        ));
    }
    // A derivation target can be read as the symbolic derivation alone; report both readings.
    for r in rows
        .iter()
        .filter(|r| r.family_dof == Some(7) || r.name == "arm7" || r.name == "big13")
    {
        let (d, limit) = (
            r.generation.derive_ms,
            if r.name == "big13" { 5000.0 } else { 1000.0 },
        );
        out.push((
            format!("{}: symbolic derivation alone", r.name),
            format!("< {limit} ms"),
            format!("{d:.0} ms"),
            d < limit,
        ));
    }
    if let Some(r) = rows.iter().find(|r| r.name == "big13") {
        let d = r.generation.derive_emit_ms();
        out.push((
            "big13: derivation + emission".into(),
            "< 5000 ms".into(),
            format!("{d:.0} ms"),
            d < 5000.0,
        ));
        let mib = r.generation.peak_kib as f64 / 1024.0;
        out.push((
            "big13: peak memory of generation".into(),
            "< 1024 MiB".into(),
            format!("{mib:.0} MiB"),
            mib < 1024.0,
        ));
        out.push((
            "big13: release build of its module".into(),
            "< 90 s".into(),
            format!("{:.1} s", r.build_s),
            r.build_s < 90.0,
        ));
    }
    out
}

/// Renders the whole section (heading included) as Markdown.
pub fn render(rows: &[Row], command: &str, samples: usize, rounds: usize, native: bool) -> String {
    let mut s = String::new();
    let date = command_line("date", &["-u", "+%Y-%m-%d %H:%M UTC"]);
    let _ = writeln!(s, "{}\n", heading(native));
    if native {
        let _ = writeln!(
            s,
            "The same bench with the harness compiled for this machine's CPU \
             (`RUSTFLAGS=\"-C target-cpu=native\"`, its own target directory): the generated code is \
             unchanged, the compiler may use every instruction set extension the host has. Not \
             portable to other x86-64 machines; the table above is the portable build.\n"
        );
    }
    let _ = writeln!(
        s,
        "- Command: `{command}` (rewrites this section; CI does not run it)\n\
         - Date: {date}\n\
         - Commit: {}\n\
         - Machine: {}\n\
         - Load average at the end: {}\n",
        commit(),
        machine(),
        load_average()
    );
    let _ = writeln!(
        s,
        "Method: each robot is generated in a child process (its own VmHWM is the peak memory; \
         derivation + emission excludes verification, shown separately). Every emitted module is compiled in \
         release in its own crate of one harness workspace (`target/bench/harness/`, `-j2`, timed per robot, \
         the generic functions instantiated in f64). The harness inherits the workspace's release \
         profile, fat LTO with one codegen unit, so \"build s\" is the crate's front end and bitcode; \
         its optimisation runs when the timing binary links. Evaluation times are medians over {samples} samples \
         of a `black_box`ed loop, then the median over {rounds} complete timing runs one after the other; f64, \
         numeric parameters (`Params::default()`), inputs varied per sample from a \
         seeded generator. Times in ns unless marked. Baseline: the independent numeric oracle \
         (`tests::oracle`, nalgebra dynamic matrices, preallocated workspace) on the full tree of NQ + 2 \
         coordinates: CRBA for M_f, RNEA with qdd = 0 for C_f qd_f + G_f, RNEA with qd = qdd = 0 for G_f. The \
         generated `coriolis_matrix` returns the whole NQ x NQ matrix while RNEA returns the vector C qd: the \
         `C·qd` column times `coriolis_matrix(..) * qd`, and the RNEA speed-up is against C·qd + G. Speed-ups (x) \
         = oracle / generated. \"oracle diff\" is the largest relative difference of generated M, C qd, G from \
         the oracle's folded model at one state: both sides compute the same thing.\n"
    );
    let _ = write!(
        s,
        "| robot | NQ | derive+emit ms | verify ms | peak MiB | lines | ops after CSE | build s |"
    );
    for (_, head) in EVALS {
        let _ = write!(s, " {head} |");
    }
    let _ = writeln!(
        s,
        " CRBA M_f (x) | RNEA C qd + G (x) | RNEA G (x) | oracle diff |"
    );
    let _ = writeln!(s, "|{}", "---|".repeat(8 + EVALS.len() + 4));
    for r in rows {
        let g = &r.generation;
        let _ = write!(
            s,
            "| {} | {} | {:.0} | {:.0} | {:.0} | {} | {} | {:.1} |",
            r.name,
            r.nq,
            g.derive_emit_ms(),
            g.verify_ms,
            g.peak_kib as f64 / 1024.0,
            g.lines,
            g.ops_after,
            r.build_s
        );
        for (key, _) in EVALS {
            let _ = write!(s, " {} |", fmt_ns(r.ns(key)));
        }
        let (crba, bias, grav) = (
            r.ns("oracle_crba_ns"),
            r.ns("oracle_rnea_bias_ns"),
            r.ns("oracle_rnea_gravity_ns"),
        );
        let cqd_g = r.ns("coriolis_times_qd_ns") + r.ns("gravity_vector_ns");
        let _ = writeln!(
            s,
            " {} ({:.1}) | {} ({:.1}) | {} ({:.1}) | {:.0e} |",
            fmt_ns(crba),
            crba / r.ns("mass_matrix_ns"),
            fmt_ns(bias),
            bias / cqd_g,
            fmt_ns(grav),
            grav / r.ns("gravity_vector_ns"),
            r.worst_check()
        );
    }
    let fam: Vec<&str> = rows
        .iter()
        .filter(|r| r.family_dof.is_some())
        .map(|r| r.name.as_str())
        .collect();
    if fam.len() >= 2 {
        let _ = writeln!(
            s,
            "\nGrowth over the family ({}): least-squares fit of log(cost) on log(n), cost ~ n^k, with n the arm \
             DoF and, alternatively, NQ = n + 3.\n",
            fam.join(", ")
        );
        let _ = writeln!(
            s,
            "| cost | k (n = arm DoF) | R² | k (n = NQ) | R² |\n|---|---|---|---|---|"
        );
        for (name, a, b) in fits(rows) {
            let cell = |f: Option<PowerLaw>| {
                f.map_or("n/a | n/a".to_owned(), |f| {
                    format!("{:.2} | {:.3}", f.k, f.r2)
                })
            };
            let _ = writeln!(s, "| {name} | {} | {} |", cell(a), cell(b));
        }
    }
    let t = targets(rows);
    if !t.is_empty() {
        let _ = writeln!(
            s,
            "\nTargets:\n\n| target | limit | measured | met |\n|---|---|---|---|"
        );
        for (what, limit, measured, met) in t {
            let _ = writeln!(
                s,
                "| {what} | {limit} | {measured} | {} |",
                if met { "yes" } else { "**no**" }
            );
        }
    }
    s
}

/// Replaces (or appends) the section starting at `heading` up to the next `## ` heading in `path`.
pub fn write_section(path: &Path, heading: &str, section: &str) -> anyhow::Result<()> {
    let old = match std::fs::read_to_string(path) {
        Ok(s) => s,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => "# Benchmarks\n".to_owned(),
        Err(e) => return Err(e).with_context(|| format!("{}: cannot read", path.display())),
    };
    let new = replace_section(&old, heading, section);
    std::fs::write(path, new).with_context(|| format!("{}: cannot write", path.display()))
}

/// The text of `doc` with its `heading` section replaced by `section` (appended when absent).
fn replace_section(doc: &str, heading: &str, section: &str) -> String {
    let section = format!("{}\n", section.trim_end());
    let lines: Vec<&str> = doc.lines().collect();
    let Some(start) = lines.iter().position(|l| l.trim_end() == heading) else {
        return format!("{}\n\n{section}", doc.trim_end());
    };
    let end = lines[start + 1..]
        .iter()
        .position(|l| l.starts_with("## "))
        .map_or(lines.len(), |i| start + 1 + i);
    let mut out = lines[..start].join("\n");
    if !out.is_empty() {
        out.push('\n');
    }
    out.push_str(&section);
    if end < lines.len() {
        out.push('\n');
        out.push_str(&lines[end..].join("\n"));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section_is_replaced_between_headings_only() {
        let doc = "# Benchmarks\n\n## Engine\nfast\n\n## Benchmarks and scaling\nold\nold\n\n## Controller\nstep\n";
        let new = replace_section(doc, HEADING, "## Benchmarks and scaling\nnew");
        assert_eq!(
            new,
            "# Benchmarks\n\n## Engine\nfast\n\n## Benchmarks and scaling\nnew\n\n## Controller\nstep\n"
        );
        // Replacing again is idempotent.
        assert_eq!(
            replace_section(&new, HEADING, "## Benchmarks and scaling\nnew"),
            new
        );
    }

    #[test]
    fn section_is_appended_when_absent_or_last() {
        assert_eq!(
            replace_section(
                "# B\n\n## Engine\nx\n",
                HEADING,
                "## Benchmarks and scaling\ny"
            ),
            "# B\n\n## Engine\nx\n\n## Benchmarks and scaling\ny\n"
        );
        assert_eq!(
            replace_section(
                "## Benchmarks and scaling\nold\n",
                HEADING,
                "## Benchmarks and scaling\ny"
            ),
            "## Benchmarks and scaling\ny\n"
        );
    }

    #[test]
    fn section_opens_with_command_date_commit_and_machine() {
        let text = render(&[], "cargo xtask bench --rounds 5", 51, 5, false);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], HEADING);
        assert_eq!(
            lines[2],
            "- Command: `cargo xtask bench --rounds 5` (rewrites this section; CI does not run it)"
        );
        for (line, key) in lines[3..7].iter().zip([
            "- Date: ",
            "- Commit: ",
            "- Machine: ",
            "- Load average at the end: ",
        ]) {
            assert!(line.starts_with(key), "{line:?} should start with {key:?}");
            assert!(line.len() > key.len(), "{line:?} has no value");
        }
        assert!(lines[5].contains("nproc "), "{}", lines[5]);
        assert!(
            text.contains("median over 5 complete timing runs"),
            "{text}"
        );
    }
}
