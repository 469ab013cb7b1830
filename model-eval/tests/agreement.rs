//! `cargo xtask eval`: the compiled module, the interpreted symbolic model and the independent oracle agree.
//!
//! For every checked-in robot and a few deterministic pseudo-random states the
//! compiled evaluator binary (the generated code, the route behind
//! `cargo xtask eval`) and the interpreter over the derived expressions
//! (`--interpreted`) must print the same numbers, and both must match the
//! numeric rigid-body oracle, which never looks at the derivation.

use codegen::generate::derive_only;
use codegen::generate::report::{EvalReport, evaluate};
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;
use std::process::Command;
use tests::oracle::Oracle;

use tests::robots;

/// splitmix64: a tiny deterministic generator, so failures reproduce exactly.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn join(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn compiled(name: &str, q: &[f64], nu: &[f64]) -> Result<EvalReport, String> {
    let out = Command::new(env!("CARGO_BIN_EXE_model-eval"))
        .args([name, "--q", &join(q), "--nu", &join(nu)])
        .output()
        .expect("model-eval binary runs");
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    Ok(serde_json::from_slice(&out.stdout).expect("eval prints one JSON report"))
}

/// Largest entry-wise difference relative to the larger magnitude (at least 1).
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "shape mismatch");
    let scale = a.iter().chain(b).fold(1.0_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn dm(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

fn dv(v: &DVector<f64>) -> Vec<f64> {
    v.iter().copied().collect()
}

/// The quantities of a report, named, in one order.
fn quantities(r: &EvalReport) -> Vec<(&'static str, Vec<f64>)> {
    vec![
        ("qd", r.qd.clone()),
        ("M", flat(&r.m)),
        ("C", flat(&r.c)),
        ("G", r.g.clone()),
        ("A", flat(&r.a)),
        ("S", flat(&r.s)),
        ("B", flat(&r.b)),
        ("Mbar", flat(&r.mbar)),
        ("Cbar", flat(&r.cbar)),
        ("Gbar", r.gbar.clone()),
        ("Bbar", flat(&r.bbar)),
    ]
}

#[test]
fn compiled_interpreted_and_oracle_agree_for_every_robot() {
    let robots = robots();
    assert!(!robots.is_empty(), "no robot under model/robots");
    let mut rng = Rng(0x5eed);
    // Collect every disagreement before failing, naming which route is off.
    let mut failures = Vec::new();
    for (name, yaml) in robots {
        let d = derive_only(&yaml).unwrap_or_else(|e| panic!("{name}: {e}"));
        let oracle = Oracle::new(&d.robot);
        for state in 0..3 {
            let q: Vec<f64> = (0..d.q.len()).map(|_| rng.uniform(-1.5, 1.5)).collect();
            let nu: Vec<f64> = (0..d.nu.len()).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let c = compiled(&name, &q, &nu)
                .unwrap_or_else(|e| panic!("{name}: compiled eval failed: {e}"));
            let i = evaluate(&d, &q, &nu)
                .unwrap_or_else(|e| panic!("{name}: interpreted eval failed: {e}"));
            assert_eq!(
                (&c.robot, &c.coordinates, &c.velocities, &c.inputs),
                (&i.robot, &i.coordinates, &i.velocities, &i.inputs)
            );
            for ((what, x), (_, y)) in quantities(&c).into_iter().zip(quantities(&i)) {
                let e = rel_diff(&x, &y);
                if e > 1e-10 {
                    failures.push(format!(
                        "{name} state {state}: {what} compiled vs interpreted differ by {e:e}"
                    ));
                }
            }
            // The oracle's Coriolis terms come from finite differences of its mass matrix.
            let oracle_values = [
                ("M", dm(&oracle.m(&q)), 1e-9),
                ("C", dm(&oracle.c(&q, &c.qd)), 1e-6),
                ("G", dv(&oracle.g(&q)), 1e-9),
                ("A", dm(&oracle.a(&q)), 1e-9),
                ("S", dm(&oracle.s(&q)), 1e-9),
                ("B", dm(&oracle.b(&q)), 1e-9),
                ("Mbar", dm(&oracle.mbar(&q)), 1e-9),
                ("Cbar", dm(&oracle.cbar(&q, &nu)), 1e-6),
                ("Gbar", dv(&oracle.gbar(&q)), 1e-9),
                ("Bbar", dm(&oracle.bbar(&q)), 1e-9),
            ];
            let compiled_values: BTreeMap<_, _> = quantities(&c).into_iter().collect();
            let interpreted_values: BTreeMap<_, _> = quantities(&i).into_iter().collect();
            for (what, want, tol) in oracle_values {
                for (route, values) in [
                    ("compiled", &compiled_values),
                    ("interpreted", &interpreted_values),
                ] {
                    let e = rel_diff(&values[what], &want);
                    if e > tol {
                        failures.push(format!(
                            "{name} state {state}: {what} {route} differs from the oracle by {e:e}"
                        ));
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn compiled_eval_reports_bad_input_clearly() {
    let (name, yaml) = robots().into_iter().next().expect("a robot");
    let d = derive_only(&yaml).expect("derives");
    let q = vec![0.0; d.q.len()];
    let nu = vec![0.0; d.nu.len()];
    let e = compiled("no_such_robot", &q, &nu).expect_err("unknown robot");
    assert!(
        e.contains("unknown robot 'no_such_robot'; compiled robots:"),
        "{e}"
    );
    let e = compiled(&name, &q[1..], &nu).expect_err("short q");
    assert!(
        e.contains(&format!("--q: expected {} values (x, y, theta", d.q.len())),
        "{e}"
    );
    let e = compiled(&name, &q, &[]).expect_err("empty nu");
    assert!(
        e.contains(&format!("--nu: expected {} values (v, omega", d.nu.len())),
        "{e}"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_model-eval"))
        .args([name.as_str(), "--q", "1,x", "--nu", "0"])
        .output()
        .expect("runs");
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("--q: entry 2 'x' is not a finite number"),
        "{e}"
    );
    let i = evaluate(&d, &q[1..], &nu)
        .expect_err("interpreted short q")
        .to_string();
    assert!(i.contains("--q: expected") && i.contains("got"), "{i}");
}
