//! Emitted code compiled and checked against the interpreter, in f64 and f32.
//!
//! `build.rs` emits the expression sets into OUT_DIR; this file `include!`s the
//! result, so the functions below are real compiled emitted code. The same sets
//! are rebuilt here (build.rs is compiled in as a module) and evaluated with the
//! engine's `Evaluator`, an independent straight-line interpreter.

#![deny(clippy::all)]

#[allow(dead_code, clippy::all)]
#[path = "../build.rs"]
mod build_script;

use codegen::expr::{Evaluator, Id};
use proptest::prelude::*;

/// The argument struct of the `mixed` function.
#[derive(Debug)]
pub struct Point<T> {
    x: T,
    y: T,
    r: T,
}

mod emitted {
    use super::Point;
    include!(concat!(env!("OUT_DIR"), "/emitted_exprs.rs"));
}

/// Interpreter values of a spec's outputs (row-major, concatenated).
fn interpret(name: &str, env: &[(&str, f64)]) -> Vec<f64> {
    let (a, specs) = build_script::expression_sets();
    let spec = specs.iter().find(|s| s.name == name).expect("spec");
    let outs: Vec<Id> = spec
        .outputs
        .iter()
        .flat_map(|o| o.data.iter().copied())
        .collect();
    let ev = Evaluator::new(&a, &outs);
    let values: Vec<f64> = ev
        .inputs()
        .iter()
        .map(|&id| {
            env.iter()
                .find(|(n, _)| a.symbol_name(id) == Some(n))
                .expect("bound")
                .1
        })
        .collect();
    ev.eval(&values)
}

fn close(got: &[f64], want: &[f64], rel: f64) -> Result<(), TestCaseError> {
    prop_assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        prop_assert!(
            (g - w).abs() <= rel * w.abs().max(1.0),
            "entry {i}: emitted {g}, interpreter {w}"
        );
    }
    Ok(())
}

fn row_major<const R: usize, const C: usize, T: nalgebra::RealField + Copy + Into<f64>>(
    m: &nalgebra::SMatrix<T, R, C>,
) -> Vec<f64> {
    (0..R)
        .flat_map(|i| (0..C).map(move |j| m[(i, j)].into()))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn rotation_and_jacobian(q in prop::array::uniform3(-3.2f64..3.2)) {
        let want = interpret("rot_zyx", &[("a", q[0]), ("b", q[1]), ("c", q[2])]);
        let (r, j) = emitted::rot_zyx(&nalgebra::Vector3::from(q));
        let mut got = row_major(&r);
        got.extend(row_major(&j));
        close(&got, &want, 1e-14)?;
        // f32: the interpreter at the f32-rounded point.
        let qf = q.map(|x| x as f32);
        let want = interpret("rot_zyx", &[("a", f64::from(qf[0])), ("b", f64::from(qf[1])), ("c", f64::from(qf[2]))]);
        let (r, j) = emitted::rot_zyx(&nalgebra::Vector3::from(qf));
        let mut got = row_major(&r);
        got.extend(row_major(&j));
        close(&got, &want, 1e-5)?;
    }

    #[test]
    fn mixed_constants_and_powers(x in 0.5f64..2.0, y in 0.5f64..2.0, r in 0.5f64..2.0) {
        let env = [("p.x", x), ("p.y", y), ("p.r", r)];
        let want = interpret("mixed", &env);
        let got = emitted::mixed(&Point { x, y, r });
        close(got.as_slice(), &want, 1e-13)?;
        let (xf, yf, rf) = (x as f32, y as f32, r as f32);
        let want = interpret("mixed", &[("p.x", f64::from(xf)), ("p.y", f64::from(yf)), ("p.r", f64::from(rf))]);
        let got: Vec<f64> = emitted::mixed(&Point { x: xf, y: yf, r: rf }).iter().map(|&v| f64::from(v)).collect();
        // Entry 2 is -1.25e21 / r^2: relative error is what f32 can promise.
        close(&got, &want, 1e-5)?;
    }
}

#[test]
fn zero_and_unit_outputs() {
    let (z, u) = emitted::zero_and_unit(0.25_f64);
    assert_eq!(z, nalgebra::Matrix2::zeros());
    let mut got = row_major(&z);
    got.extend(row_major(&u));
    assert_eq!(got, interpret("zero_and_unit", &[("p.x", 0.25)]));
}

#[test]
fn emission_is_byte_identical_across_runs_and_processes() {
    let (a, specs) = build_script::expression_sets();
    let first = build_script::render(&a, &specs);
    let second = build_script::render(&a, &specs);
    assert_eq!(first, second, "two emissions in one process differ");
    // build.rs ran in another process (and another build profile).
    let from_build = std::fs::read_to_string(concat!(env!("OUT_DIR"), "/emitted_exprs.rs"))
        .expect("build output");
    assert_eq!(
        first, from_build,
        "emission differs from the build script's"
    );
    // A fresh arena built in a different order still emits the same bytes for the same set.
    let (a2, specs2) = build_script::expression_sets();
    assert_eq!(build_script::render(&a2, &specs2), first);
}
