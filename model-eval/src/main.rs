//! The compiled-model evaluator behind `cargo xtask eval`: prints one state of a generated module as JSON.
//!
//! Usage: `model-eval <robot> --q a,b,... --nu c,d,...`. The robot is picked at run
//! time through the generated `model::dispatch!` macro, so a new robot needs no
//! edit here. The JSON has the same shape as the interpreted route's
//! (`codegen::generate::report::EvalReport`).

use codegen::generate::report::{EvalReport, rows};
use model::Dynamics;
use nalgebra::{SMatrix, SVector};
use std::process::ExitCode;

/// Parses a comma-separated list of finite numbers; `what` names the option in errors.
fn parse_vector(what: &str, text: &str) -> Result<Vec<f64>, String> {
    if text.trim().is_empty() {
        return Ok(Vec::new());
    }
    text.split(',')
        .enumerate()
        .map(|(i, s)| match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!(
                "--{what}: entry {} '{}' is not a finite number",
                i + 1,
                s.trim()
            )),
        })
        .collect()
}

/// Row-major copy of a fixed-size matrix.
fn flat<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    let data: Vec<f64> = (0..R)
        .flat_map(|i| (0..C).map(move |j| m[(i, j)]))
        .collect();
    rows(&data, C)
}

/// Evaluates every quantity of `d` at `q` with qd = S(q) nu.
fn evaluate<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    d: &D,
    q: &[f64],
    nu: &[f64],
) -> Result<EvalReport, String>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    if q.len() != NQ {
        return Err(format!(
            "--q: expected {NQ} values ({}), got {}",
            D::COORDINATES.join(", "),
            q.len()
        ));
    }
    if nu.len() != NV {
        return Err(format!(
            "--nu: expected {NV} values ({}), got {}",
            D::VELOCITIES.join(", "),
            nu.len()
        ));
    }
    let qv = SVector::<f64, NQ>::from_column_slice(q);
    let nuv = SVector::<f64, NV>::from_column_slice(nu);
    let s = d.null_space(&qv);
    let qd = s * nuv;
    Ok(EvalReport {
        robot: D::NAME.to_owned(),
        coordinates: names(&D::COORDINATES),
        velocities: names(&D::VELOCITIES),
        inputs: names(&D::INPUTS),
        q: q.to_vec(),
        qd: qd.iter().copied().collect(),
        nu: nu.to_vec(),
        m: flat(&d.mass_matrix(&qv)),
        c: flat(&d.coriolis_matrix(&qv, &qd)),
        g: d.gravity_vector(&qv).iter().copied().collect(),
        a: flat(&d.constraint_matrix(&qv)),
        s: flat(&s),
        b: flat(&d.input_matrix(&qv)),
        mbar: flat(&d.reduced_mass_matrix(&qv)),
        cbar: flat(&d.reduced_coriolis_matrix(&qv, &nuv)),
        gbar: d.reduced_gravity_vector(&qv).iter().copied().collect(),
        bbar: flat(&d.reduced_input_matrix(&qv)),
    })
}

fn run(args: &[String]) -> Result<String, String> {
    let usage = "usage: model-eval <robot> --q a,b,... --nu c,d,...";
    let name = args.first().ok_or(usage)?;
    let (mut q, mut nu) = (None, None);
    let mut rest = args[1..].iter();
    while let Some(flag) = rest.next() {
        let value = rest
            .next()
            .ok_or_else(|| format!("{flag}: missing value; {usage}"))?;
        match flag.as_str() {
            "--q" => q = Some(parse_vector("q", value)?),
            "--nu" => nu = Some(parse_vector("nu", value)?),
            other => return Err(format!("unknown option '{other}'; {usage}")),
        }
    }
    let q = q.ok_or_else(|| format!("--q is required; {usage}"))?;
    let nu = nu.ok_or_else(|| format!("--nu is required; {usage}"))?;
    let report = model::dispatch!(
        name.as_str(),
        m => evaluate::<_, { m::NQ }, { m::NV }, { m::NU }, { m::NC }>(&m::Model::<f64>::default(), &q, &nu),
        _ => Err(format!("unknown robot '{name}'; compiled robots: {}", model::ROBOTS.join(", "))),
    )?;
    serde_json::to_string_pretty(&report).map_err(|e| format!("cannot print JSON: {e}"))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
