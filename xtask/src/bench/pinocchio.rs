//! `cargo xtask bench --against pinocchio`: the same robots timed by Pinocchio, code-generated and generic.
//!
//! Pinocchio and CppADCodeGen come from PyPI (the cmeel wheels carry headers and shared libraries) into
//! `target/pinocchio/py`; the C++ program `pinocchio/bench.cpp` is compiled against them with
//! `-O3 -march=x86-64`. Each robot's description is loaded by our loader and written back as a plain URDF
//! (fixed joints lumped, locks and repairs applied), so Pinocchio reads exactly the tree we derive from; the
//! program tapes Pinocchio's algorithms with CppAD, has CppADCodeGen emit and compile C, and times it next
//! to Pinocchio's generic templates. A cross-check of M at one state (Pinocchio's full-tree M folded through
//! our wheel map T against our M) makes sure both sides compute the same thing. Everything is written under
//! `target/pinocchio/`.

mod flops;
mod urdf;

use anyhow::{Context, bail};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The pinned PyPI packages: Pinocchio, CppAD, CppADCodeGen and the headers their C++ interface needs.
const PACKAGES: [&str; 5] = [
    "pin==4.1.0",
    "cmeel-cppad==20250000.2",
    "cmeel-cppadcodegen==2.4.3",
    "cmeel-eigen==3.4.1",
    "cmeel-urdfdom-headers==3.0.0",
];

/// The C++ program, kept in the repository as source: (file name, text). `bench.cpp` times, `tape.cpp`
/// generates (it runs once per robot, so it is compiled with -O1: the build is then minutes shorter).
const SOURCES: [(&str, &str); 3] = [
    ("bench.cpp", include_str!("pinocchio/bench.cpp")),
    ("tape.cpp", include_str!("pinocchio/tape.cpp")),
    ("tape.hpp", include_str!("pinocchio/tape.hpp")),
];

/// Compile definitions Pinocchio's CMake package exports (boost MPL limits, urdfdom), without
/// `PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION`, so that the generic algorithms are compiled here with
/// the flags below rather than taken precompiled from the library.
const DEFINES: [&str; 8] = [
    "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
    "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
    "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
    "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
    "-DPINOCCHIO_WITH_URDFDOM",
    "-DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3",
    "-DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0",
    "-DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0",
];

/// The robots compared (those of model/robots/ that the acceptance names, and the paper's).
pub const ROBOTS: [&str; 3] = ["arm7", "big13", "paper"];

/// Pinocchio's figures for one robot, as the C++ program prints them.
struct PinRobot {
    /// Pinocchio's nv (our NQ + 2: the wheels are joints).
    nv: usize,
    /// M_f at the check state in our full-tree coordinates, row-major.
    m_full: Vec<f64>,
}

/// Installs the packages (once) and compiles the program (when its source changed); returns its path.
pub fn prepare(dir: &Path, progress: &dyn Fn(&str)) -> anyhow::Result<PathBuf> {
    let py = dir.join("py");
    let stamp = py.join("wmm-packages.txt");
    let wanted = PACKAGES.join("\n");
    if std::fs::read_to_string(&stamp).ok().as_deref() != Some(wanted.as_str()) {
        progress("installing Pinocchio and CppADCodeGen from PyPI into target/pinocchio/py");
        if py.exists() {
            std::fs::remove_dir_all(&py)
                .with_context(|| format!("{}: cannot clear", py.display()))?;
        }
        let out = Command::new("python3")
            .args([
                "-m",
                "pip",
                "install",
                "--no-input",
                "--disable-pip-version-check",
                "--target",
            ])
            .arg(&py)
            .args(PACKAGES)
            .output()
            .context(
                "cannot run python3 -m pip (Python 3 with pip is needed for --against pinocchio)",
            )?;
        if !out.status.success() {
            bail!(
                "pip install {} failed:\n{}",
                PACKAGES.join(" "),
                String::from_utf8_lossy(&out.stderr).trim()
            );
        }
        std::fs::write(&stamp, &wanted)
            .with_context(|| format!("{}: cannot write", stamp.display()))?;
    }
    let prefix = py.join("cmeel.prefix");
    let exe = dir.join("bench");
    let src = dir.join("src");
    let fresh = SOURCES
        .iter()
        .all(|(f, text)| std::fs::read_to_string(src.join(f)).ok().as_deref() == Some(*text));
    if exe.is_file() && fresh {
        return Ok(exe);
    }
    let _ = std::fs::remove_file(&exe);
    std::fs::create_dir_all(&src).with_context(|| format!("{}: cannot create", src.display()))?;
    for (f, text) in SOURCES {
        std::fs::write(src.join(f), text)
            .with_context(|| format!("{}: cannot write", src.join(f).display()))?;
    }
    progress(
        "compiling the Pinocchio bench program (g++ -march=x86-64, -O3 for the timed code; minutes)",
    );
    let inc = prefix.join("include");
    let lib = prefix.join("lib");
    let gxx = |args: &[std::ffi::OsString], what: &str| -> anyhow::Result<()> {
        let out = Command::new("g++")
            .args(["-std=c++17", "-march=x86-64", "-DNDEBUG"])
            .args(DEFINES)
            .arg(format!("-I{}", inc.display()))
            .arg(format!("-I{}", inc.join("eigen3").display()))
            .arg(format!("-I{}", inc.join("urdfdom_headers").display()))
            .args(args)
            .output()
            .context("cannot run g++ (a C++17 compiler is needed for --against pinocchio)")?;
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            let head: Vec<&str> = err.lines().take(30).collect();
            bail!(
                "{}: g++ failed to compile {what}:\n{}",
                src.display(),
                head.join("\n")
            );
        }
        Ok(())
    };
    let os = |s: &str| std::ffi::OsString::from(s);
    let (tape_o, bench_o) = (src.join("tape.o"), src.join("bench.o"));
    gxx(
        &[
            os("-O1"),
            os("-c"),
            src.join("tape.cpp").into(),
            os("-o"),
            tape_o.clone().into(),
        ],
        "tape.cpp",
    )?;
    gxx(
        &[
            os("-O3"),
            os("-c"),
            src.join("bench.cpp").into(),
            os("-o"),
            bench_o.clone().into(),
        ],
        "bench.cpp",
    )?;
    gxx(
        &[
            bench_o.into(),
            tape_o.into(),
            os("-o"),
            exe.clone().into(),
            format!("-L{}", lib.display()).into(),
            format!("-Wl,-rpath,{}", lib.display()).into(),
            os("-lpinocchio_parsers"),
            os("-lpinocchio_default"),
            os("-lurdfdom_model"),
            os("-ldl"),
        ],
        "the link",
    )?;
    Ok(exe)
}

/// One compared robot: its description and our side's figures from the harness.
pub struct Ours<'a> {
    /// Module name.
    pub name: &'a str,
    /// Its `robot.yaml`.
    pub yaml: &'a Path,
    /// The emitted module source (for the operation counts).
    pub source: &'a str,
}

/// One robot's Pinocchio program, waiting between timing rounds.
struct Running {
    name: String,
    child: std::process::Child,
    stdin: Option<std::process::ChildStdin>,
    stdout: std::io::BufReader<std::process::ChildStdout>,
    /// Where the program's stderr goes (CppADCodeGen and the compiler write there).
    log: PathBuf,
    nq: usize,
    /// The generated C source of each term.
    sources: serde_json::Value,
    /// The JSON object of each round's times.
    rounds: Vec<serde_json::Value>,
}

impl Running {
    /// The next line the program prints, or an error with the end of its log.
    fn line(&mut self, exe: &Path, what: &str) -> anyhow::Result<serde_json::Value> {
        use std::io::BufRead as _;
        let mut line = String::new();
        let n = self
            .stdout
            .read_line(&mut line)
            .with_context(|| format!("{}: cannot read its output", exe.display()))?;
        if n == 0 {
            let _ = self.child.wait();
            let log = std::fs::read_to_string(&self.log).unwrap_or_default();
            let tail: Vec<&str> = log.lines().rev().take(20).collect();
            bail!(
                "{}: Pinocchio bench ended before {what} on {}: {}",
                exe.display(),
                self.name,
                tail.into_iter().rev().collect::<Vec<_>>().join("\n")
            );
        }
        serde_json::from_str(&line)
            .with_context(|| format!("{}: output is not JSON: {line}", exe.display()))
    }
}

/// Pinocchio's side of the comparison: one waiting program per robot, each having generated and
/// compiled its code and checked its mass matrix against ours before the first round.
pub struct Session {
    exe: PathBuf,
    robots: Vec<Running>,
    checks: String,
}

impl Session {
    /// Loads each robot, writes its URDF, starts its program and waits until its code is compiled;
    /// fails when Pinocchio's M is not ours (then the timings would not be of the same model).
    pub fn start(
        dir: &Path,
        exe: &Path,
        robots: &[Ours<'_>],
        samples: usize,
        sample_us: u64,
        progress: &dyn Fn(&str),
    ) -> anyhow::Result<Session> {
        let mut checks = String::new();
        let mut running = Vec::new();
        for r in robots {
            progress(&format!(
                "Pinocchio: {} (taping, generating and compiling C)",
                r.name
            ));
            let robot = codegen::description::load(r.yaml).map_err(|e| anyhow::anyhow!("{e}"))?;
            let d = codegen::derive::derive(&robot).map_err(|e| anyhow::anyhow!("{e}"))?;
            let work = dir.join(r.name);
            if work.exists() {
                std::fs::remove_dir_all(&work)
                    .with_context(|| format!("{}: cannot clear", work.display()))?;
            }
            std::fs::create_dir_all(&work)
                .with_context(|| format!("{}: cannot create", work.display()))?;
            let urdf_path = work.join("robot.urdf");
            std::fs::write(&urdf_path, urdf::write(&robot))
                .with_context(|| format!("{}: cannot write", urdf_path.display()))?;
            let nq = d.q.len();
            // The check state: x, y, theta, then arm coordinates, and wheel angles (M_f does not depend on them).
            let q: Vec<f64> = (0..nq)
                .map(|i| 0.3 + 0.17 * i as f64 - 0.05 * (i * i) as f64)
                .collect();
            let mut joints = vec![
                robot.joints[robot.right_wheel].name.clone(),
                robot.joints[robot.left_wheel].name.clone(),
            ];
            joints.extend(
                robot
                    .arm_joints
                    .iter()
                    .map(|&j| robot.joints[j].name.clone()),
            );
            let mut state = q[..3].to_vec();
            state.extend([0.4, -0.7]);
            state.extend(&q[3..]);
            let join = |v: &[String]| v.join(",");
            let log = work.join("stderr.log");
            let stderr = std::fs::File::create(&log)
                .with_context(|| format!("{}: cannot create", log.display()))?;
            let mut child = Command::new(exe)
                .arg(&urdf_path)
                .arg(format!("{:?}", robot.gravity))
                .arg(samples.to_string())
                .arg(sample_us.to_string())
                .arg(&work)
                .arg(join(&joints))
                .arg(join(
                    &state.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>(),
                ))
                .stdin(std::process::Stdio::piped())
                .stdout(std::process::Stdio::piped())
                .stderr(stderr)
                .spawn()
                .with_context(|| format!("{}: cannot run", exe.display()))?;
            let stdin = child.stdin.take();
            let stdout = std::io::BufReader::new(
                child
                    .stdout
                    .take()
                    .context("the Pinocchio bench's stdout is not piped")?,
            );
            let mut run = Running {
                name: r.name.to_owned(),
                child,
                stdin,
                stdout,
                log,
                nq,
                sources: serde_json::Value::Null,
                rounds: Vec::new(),
            };
            let v = run.line(exe, "generating its code")?;
            let pin = PinRobot {
                nv: v["nv"].as_u64().unwrap_or(0) as usize,
                m_full: v["m_full"]
                    .as_array()
                    .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect())
                    .unwrap_or_default(),
            };
            run.sources = v["sources"].clone();
            let ours_m = codegen::generate::report::evaluate(&d, &q, &vec![0.0; d.nu.len()])
                .map_err(|e| anyhow::anyhow!("{e}"))?
                .m;
            let diff = m_difference(&d, robot.wheel_radius, &q, &pin, &ours_m)?;
            let _ = writeln!(
                checks,
                "- {}: Pinocchio nv = {} (our NQ = {nq} plus the two wheels); largest |T^T M_f T - M| / max |M| at \
                 the check state: {diff:.1e}",
                r.name, pin.nv
            );
            if diff > 1e-9 {
                bail!(
                    "{}: Pinocchio's M differs from ours by {diff:e} (relative): not the same model",
                    r.name
                );
            }
            running.push(run);
        }
        Ok(Session {
            exe: exe.to_owned(),
            robots: running,
            checks,
        })
    }

    /// One timing round of every robot's program, one after the other.
    pub fn round(&mut self) -> anyhow::Result<()> {
        use std::io::Write as _;
        for run in &mut self.robots {
            let stdin = run
                .stdin
                .as_mut()
                .context("the Pinocchio bench's stdin is closed")?;
            writeln!(stdin, "round")
                .and_then(|()| stdin.flush())
                .with_context(|| format!("{}: cannot write to it", self.exe.display()))?;
            let v = run.line(&self.exe, "a timing round")?;
            run.rounds.push(v["terms"].clone());
        }
        Ok(())
    }

    /// Ends the programs and renders the section "Against Pinocchio" from the rounds: `ours[r][i]` is
    /// our harness's JSON object for robot `i` in round `r` (robots in the order of `robots`).
    pub fn finish(
        mut self,
        robots: &[Ours<'_>],
        ours: &[Vec<serde_json::Value>],
        how: &Method,
    ) -> anyhow::Result<String> {
        for run in &mut self.robots {
            drop(run.stdin.take());
            let status = run
                .child
                .wait()
                .with_context(|| format!("{}: cannot wait for it", self.exe.display()))?;
            if !status.success() {
                bail!(
                    "{}: Pinocchio bench failed on {} ({status}); see {}",
                    self.exe.display(),
                    run.name,
                    run.log.display()
                );
            }
        }
        let median = |xs: Vec<f64>| super::harness::median(xs).unwrap_or(f64::NAN);
        let mut table = String::new();
        let mut verdicts: Vec<(String, Ratio, Ratio)> = Vec::new();
        let mut fd_verdicts: Vec<(String, Ratio)> = Vec::new();
        for (i, (r, run)) in robots.iter().zip(&self.robots).enumerate() {
            let nq = run.nq;
            let our = |key: &str| -> Vec<f64> {
                ours.iter()
                    .map(|round| {
                        round
                            .get(i)
                            .and_then(|v| v[key].as_f64())
                            .unwrap_or(f64::NAN)
                    })
                    .collect()
            };
            let pin = |term: &str, key: &str| -> Vec<f64> {
                run.rounds
                    .iter()
                    .map(|t| t[term][key].as_f64().unwrap_or(f64::NAN))
                    .collect()
            };
            // Each round's ratio, then the median over rounds: a slow phase of the machine touches
            // both sides of one round rather than one side of every ratio.
            let ratio = |a: &[f64], b: &[f64]| {
                let per: Vec<f64> = a.iter().zip(b).map(|(x, y)| x / y).collect();
                let finite = || per.iter().copied().filter(|x| x.is_finite());
                Ratio {
                    median: median(per.clone()),
                    lo: finite().fold(f64::INFINITY, f64::min),
                    hi: finite().fold(f64::NEG_INFINITY, f64::max),
                }
            };
            let terms = [
                ("M", "mass_matrix_ns", "mass_matrix", "M (CRBA)"),
                ("C", "coriolis_matrix_ns", "coriolis_matrix", "C matrix"),
                ("G", "gravity_vector_ns", "gravity_vector", "G"),
                ("bias", "bias_ns", "bias", "C qd + G (RNEA, a = 0)"),
            ];
            for (k, (term, key, func, label)) in terms.iter().enumerate() {
                let (o, g, l) = (our(key), pin(term, "generated_ns"), pin(term, "generic_ns"));
                let pin_flops = run.sources[*term]
                    .as_str()
                    .and_then(|p| std::fs::read_to_string(p).ok())
                    .map(|s| flops::count_c(&s));
                let our_flops = flops::count_rust_fn(r.source, func);
                let (rg, rl) = (ratio(&g, &o), ratio(&l, &o));
                let _ = writeln!(
                    table,
                    "| {} | {label} | {} | {} | {} | {} | {} | {:.1}x | {:.1}x |",
                    if k == 0 {
                        format!("{} (NQ {nq})", r.name)
                    } else {
                        String::new()
                    },
                    fmt_ns(median(o.clone())),
                    our_flops.map_or("-".to_owned(), |f| f.to_string()),
                    fmt_ns(median(g.clone())),
                    pin_flops.map_or("-".to_owned(), |f| f.to_string()),
                    fmt_ns(median(l.clone())),
                    rg.median,
                    rl.median,
                );
                verdicts.push((format!("{}: {term}", r.name), rg, rl));
            }
            // Forward dynamics: ours is `reduced_forward_dynamics` (the fused terms, the generated sparse
            // L^T D L factorisation and solve), Pinocchio's its generic ABA (no generated counterpart).
            let (o, aba) = (our("forward_dynamics_ns"), pin("ABA", "generic_ns"));
            let rf = ratio(&aba, &o);
            let _ = writeln!(
                table,
                "| | forward dynamics (ours: reduced_forward_dynamics; Pinocchio: ABA) | {} | - | - | - | {} | - | {:.1}x |",
                fmt_ns(median(o.clone())),
                fmt_ns(median(aba.clone())),
                rf.median,
            );
            fd_verdicts.push((format!("{}: forward dynamics", r.name), rf));
        }
        Ok(render(
            &table,
            &self.checks,
            &verdicts,
            &fd_verdicts,
            how,
            ours.len(),
        ))
    }
}

/// The section text.
fn render(
    table: &str,
    checks: &str,
    verdicts: &[(String, Ratio, Ratio)],
    fd_verdicts: &[(String, Ratio)],
    how: &Method,
    rounds: usize,
) -> String {
    let Method {
        samples,
        sample_us,
        command,
    } = how;
    let mut s = String::from("## Against Pinocchio\n\n");
    let _ = writeln!(
        s,
        "- Command: `{command}` (rewrites this section; CI does not run it)\n\
         - Date: {}\n- Commit: {}\n- Machine: {}\n- Load average at the end: {}\n",
        super::report::command_line("date", &["-u", "+%Y-%m-%d %H:%M UTC"]),
        super::report::commit(),
        super::report::machine(),
        super::report::load_average()
    );
    let _ = writeln!(
        s,
        "Method: both sides in one invocation, in {rounds} interleaved rounds: each round times our harness once \
         and then each robot's Pinocchio program once (the programs generate and compile their code before the \
         first round and wait between rounds), so that a slow phase of this VM touches both sides of one round. \
         Times are medians over the rounds, each round's figure a median over {samples} samples of {sample_us} us; \
         a ratio is the median over the rounds of that round's ratio. Ours: the portable harness of \"Benchmarks \
         and scaling\", the generated functions in f64. Pinocchio {}: the same description as our loader resolves it (fixed joints lumped, \
         locks and repairs applied) written back as a URDF under target/pinocchio/<robot>/, a planar root joint \
         (q = (x, y, cos theta, sin theta), v = (u_x, u_y, omega) with u in the base frame) and the two wheels as \
         joints, so its nv is our NQ + 2; \"generated\" is CppADCodeGen's C from CppAD tapes of Pinocchio's crba \
         (upper triangle, as Pinocchio's own CodeGenCRBA), computeCoriolisMatrix, computeGeneralizedGravity and \
         rnea with a = 0, compiled by gcc -O3 -march=x86-64 and called through its ForwardZero; \"generic\" is \
         Pinocchio's templates in double compiled into the same program with the same flags, inputs cycled \
         over 64 random states. Our terms are in the folded coordinates \
         q = (x, y, theta, q_r) (the wheel rates are functions of qd), Pinocchio's in the full tree: the same \
         physics, with two more coordinates on Pinocchio's side. Forward dynamics is not the same problem on \
         the two sides: ours, `reduced_forward_dynamics`, is the constrained reduced system (NV = NQ - 1 \
         velocities: rolling without slipping eliminates three of the full tree's NQ + 2), Pinocchio's ABA \
         the unconstrained full tree; the issue's target compares the two as the forward dynamics each \
         library gives for this robot. Operations (\"ops\") are counted by one counter \
         on both generated sources (binary + - * / and sin, cos, each half of a sin_cos). Ratios are Pinocchio / \
         ours.\n",
        PACKAGES[0].trim_start_matches("pin==")
    );
    s.push_str(
        "| robot | term | ours ns | ours ops | Pinocchio generated ns | its ops | Pinocchio generic ns | generated / ours | generic / ours |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    s.push_str(table);
    s.push_str("\nCross-check (M_f = Q^T M_pin Q with Q the planar joint's base-frame rotation, folded by our T):\n\n");
    s.push_str(checks);
    s.push_str("\nTargets (at least 2x Pinocchio's generated code and 5x its generic library; the median ratio over the rounds, the lowest and highest round in parentheses):\n\n| term | vs generated | met | vs generic | met |\n|---|---|---|---|---|\n");
    let yes = |x: &Ratio, t: f64| if x.median >= t { "yes" } else { "**no**" };
    for (name, g, l) in verdicts {
        let _ = writeln!(
            s,
            "| {name} | {g} | {} | {l} | {} |",
            yes(g, 2.0),
            yes(l, 5.0)
        );
    }
    s.push_str("\nForward dynamics (at least 2x Pinocchio's generic ABA):\n\n| robot | ABA / ours | met |\n|---|---|---|\n");
    for (name, x) in fd_verdicts {
        let _ = writeln!(s, "| {name} | {x} | {} |", yes(x, 2.0));
    }
    s
}

/// How the run was made, for the section's method text.
pub struct Method {
    /// Samples per timed function and round.
    pub samples: usize,
    /// Target duration of one sample, microseconds.
    pub sample_us: u64,
    /// The command line that reproduces the run.
    pub command: String,
}

/// A ratio of times over the rounds: the median and the lowest and highest round.
#[derive(Clone, Copy, Debug)]
struct Ratio {
    median: f64,
    lo: f64,
    hi: f64,
}

impl std::fmt::Display for Ratio {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.2}x ({:.2}-{:.2})", self.median, self.lo, self.hi)
    }
}

fn fmt_ns(v: f64) -> String {
    if v >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// max |T^T M_f T - M| / max |M| with T the wheel folding at q (docs/design.md): identity on x, y, theta, q_r,
/// wheel rows (s_w / r) (cos theta, sin theta, -c_wy, 0, ..), c_wy = a_y - l (right), a_y + l (left).
fn m_difference(
    d: &codegen::derive::Derived,
    r: f64,
    q: &[f64],
    pin: &PinRobot,
    ours: &[Vec<f64>],
) -> anyhow::Result<f64> {
    let nq = q.len();
    let nf = nq + 2;
    if pin.nv != nf || pin.m_full.len() != nf * nf || ours.len() != nq {
        bail!(
            "Pinocchio's model has nv = {} where {nf} was expected",
            pin.nv
        );
    }
    let g = &d.geometry;
    let (c, s) = (q[2].cos(), q[2].sin());
    let mut t = vec![vec![0.0; nq]; nf];
    for (i, row) in t.iter_mut().enumerate().take(3) {
        row[i] = 1.0;
    }
    for (row, cy, sign) in [
        (3, g.axle_offset[1] - g.axle_half_length, g.wheel_signs[0]),
        (4, g.axle_offset[1] + g.axle_half_length, g.wheel_signs[1]),
    ] {
        t[row][0] = sign / r * c;
        t[row][1] = sign / r * s;
        t[row][2] = -sign / r * cy;
    }
    for i in 3..nq {
        t[i + 2][i] = 1.0;
    }
    let mf = |i: usize, j: usize| pin.m_full[i * nf + j];
    let scale = ours.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut worst = 0.0_f64;
    for i in 0..nq {
        for j in 0..nq {
            let mut v = 0.0;
            for a in 0..nf {
                for b in 0..nf {
                    v += t[a][i] * mf(a, b) * t[b][j];
                }
            }
            worst = worst.max((v - ours[i][j]).abs());
        }
    }
    Ok(worst / scale)
}
