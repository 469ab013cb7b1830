//! Numeric evaluation of a model at one state: the JSON object `cargo xtask eval` prints.
//!
//! The same [`EvalReport`] is filled by two independent routes: the compiled
//! route (the generated module, in the `model-eval` crate's binary) and the
//! interpreted route here (the symbolic model through the engine's `Evaluator`),
//! so that comparing the two checks the emitted code against the expressions.

use super::shared::names;
use crate::Error;
use crate::derive::Derived;
use crate::expr::eval::Evaluator;
use crate::expr::{Id, Matrix};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One evaluated state: names, q, qd = S(q) nu, nu, and every model quantity.
/// Matrices are row-major nested arrays, vectors flat.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    /// Module name.
    pub robot: String,
    /// Names of q.
    pub coordinates: Vec<String>,
    /// Names of nu.
    pub velocities: Vec<String>,
    /// Names of tau.
    pub inputs: Vec<String>,
    /// The coordinates, NQ.
    pub q: Vec<f64>,
    /// qd = S(q) nu, NQ.
    pub qd: Vec<f64>,
    /// The independent velocities, NV.
    pub nu: Vec<f64>,
    /// M(q), NQ x NQ.
    #[serde(rename = "M")]
    pub m: Vec<Vec<f64>>,
    /// C(q, qd), NQ x NQ.
    #[serde(rename = "C")]
    pub c: Vec<Vec<f64>>,
    /// G(q), NQ.
    #[serde(rename = "G")]
    pub g: Vec<f64>,
    /// A(q), NC x NQ.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// S(q), NQ x NV.
    #[serde(rename = "S")]
    pub s: Vec<Vec<f64>>,
    /// B(q), NQ x NU.
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    /// Mbar(q), NV x NV.
    #[serde(rename = "Mbar")]
    pub mbar: Vec<Vec<f64>>,
    /// Cbar(q, nu), NV x NV.
    #[serde(rename = "Cbar")]
    pub cbar: Vec<Vec<f64>>,
    /// Gbar(q), NV.
    #[serde(rename = "Gbar")]
    pub gbar: Vec<f64>,
    /// Bbar(q), NV x NU.
    #[serde(rename = "Bbar")]
    pub bbar: Vec<Vec<f64>>,
}

/// Splits row-major `data` into `cols`-long rows.
pub fn rows(data: &[f64], cols: usize) -> Vec<Vec<f64>> {
    data.chunks(cols.max(1)).map(<[f64]>::to_vec).collect()
}

/// Checks that `values` has one entry per name, naming the vector and the expected names.
///
/// # Errors
/// [`Error::Generate`] naming the vector (`q` or `nu`) with expected and given lengths.
pub fn check_length(
    d: &Derived,
    what: &str,
    values: &[f64],
    names: &[String],
) -> Result<(), Error> {
    if values.len() == names.len() {
        return Ok(());
    }
    Err(Error::Generate {
        path: d.robot.source.clone(),
        element: format!("--{what}"),
        problem: format!(
            "expected {} values ({}), got {}",
            names.len(),
            names.join(", "),
            values.len()
        ),
    })
}

/// Evaluates the symbolic model `d` with its default parameters at `q`, with
/// qd = S(q) nu: each quantity through the engine's interpreter.
///
/// # Errors
/// Wrong lengths of `q` or `nu` (naming the coordinates), or an unbound symbol.
pub fn evaluate(d: &Derived, q: &[f64], nu: &[f64]) -> Result<EvalReport, Error> {
    let (coords, vels, inputs) = names(d);
    check_length(d, "q", q, &coords)?;
    check_length(d, "nu", nu, &vels)?;
    let mut env: BTreeMap<Id, f64> = BTreeMap::new();
    env.extend(d.params.iter().map(|p| (p.symbol, p.default)));
    env.extend(d.q.iter().copied().zip(q.iter().copied()));
    env.extend(d.nu.iter().copied().zip(nu.iter().copied()));
    // qd = S(q) nu needs S first; S depends on q and parameters only.
    let s = eval_matrix(d, &d.s, &env)?;
    let qd: Vec<f64> = (0..d.s.rows)
        .map(|i| (0..d.s.cols).map(|j| s[i * d.s.cols + j] * nu[j]).sum())
        .collect();
    env.extend(d.qd.iter().copied().zip(qd.iter().copied()));
    let m = |mat: &Matrix| -> Result<Vec<Vec<f64>>, Error> {
        Ok(rows(&eval_matrix(d, mat, &env)?, mat.cols))
    };
    Ok(EvalReport {
        robot: d.robot.name.clone(),
        coordinates: coords,
        velocities: vels,
        inputs,
        q: q.to_vec(),
        qd,
        nu: nu.to_vec(),
        m: m(&d.m)?,
        c: m(&d.c)?,
        g: eval_matrix(d, &d.g, &env)?,
        a: m(&d.a)?,
        s: rows(&s, d.s.cols),
        b: m(&d.b)?,
        mbar: m(&d.mbar)?,
        cbar: m(&d.cbar)?,
        gbar: eval_matrix(d, &d.gbar, &env)?,
        bbar: m(&d.bbar)?,
    })
}

fn eval_matrix(d: &Derived, mat: &Matrix, env: &BTreeMap<Id, f64>) -> Result<Vec<f64>, Error> {
    Evaluator::new(&d.arena, &mat.data).eval_map(env)
}
