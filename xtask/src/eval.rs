//! `cargo xtask eval <name> --q a,b,... --nu c,d,... [--interpreted]`: one state as JSON.
//!
//! The compiled route runs the `model-eval` binary, which links the
//! generated `model` crate; xtask itself never depends on `model`, so a broken
//! generated file can always be regenerated. `--interpreted` evaluates the
//! symbolic model in-process instead (and then also accepts a path to a
//! robot.yaml kept outside the repository).

use crate::codegen::discover;
use anyhow::{Context, Result, bail};
use codegen::generate::{derive_only, report::evaluate};
use std::path::PathBuf;
use std::process::Command;

/// Command-line arguments of `cargo xtask eval`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot module name (a directory under model/robots); with --interpreted also a path to a robot.yaml.
    pub name: String,
    /// Coordinates q = (x, y, theta, q_r), comma separated.
    #[arg(long, allow_hyphen_values = true, value_name = "a,b,...")]
    pub q: String,
    /// Independent velocities nu = (v, omega, qdot_r), comma separated; qd = S(q) nu.
    #[arg(long, allow_hyphen_values = true, value_name = "c,d,...")]
    pub nu: String,
    /// Evaluate the symbolic model (derivation + interpreter) instead of the compiled module.
    #[arg(long)]
    pub interpreted: bool,
}

/// Parses a comma-separated list of finite numbers; `what` names the option in errors.
pub fn parse_vector(what: &str, text: &str) -> Result<Vec<f64>> {
    if text.trim().is_empty() {
        return Ok(Vec::new());
    }
    text.split(',')
        .enumerate()
        .map(|(i, s)| {
            let s = s.trim();
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => bail!("--{what}: entry {} '{s}' is not a finite number", i + 1),
                Err(_) => bail!("--{what}: entry {} '{s}' is not a number", i + 1),
            }
        })
        .collect()
}

/// The robot.yaml for `name`: an in-tree robot, or (when `allow_path`) a file path.
fn resolve(name: &str, allow_path: bool) -> Result<PathBuf> {
    let root = crate::workspace::root()?;
    let as_path = PathBuf::from(name);
    if allow_path && (name.ends_with(".yaml") || name.ends_with(".yml") || name.contains('/')) {
        if as_path.is_file() {
            return Ok(as_path);
        }
        bail!("{name}: no such robot description file");
    }
    let known = discover(&root.join("model/robots"))?;
    if let Some((_, yaml)) = known.iter().find(|(n, _)| n == name) {
        return Ok(yaml.clone());
    }
    let names: Vec<&str> = known.iter().map(|(n, _)| n.as_str()).collect();
    bail!("unknown robot '{name}'; known robots: {}", names.join(", "))
}

/// Runs `cargo xtask eval`.
pub fn run(args: Args) -> Result<()> {
    let q = parse_vector("q", &args.q)?;
    let nu = parse_vector("nu", &args.nu)?;
    let yaml = resolve(&args.name, args.interpreted)?;
    if args.interpreted {
        let d = derive_only(&yaml)?;
        let report = evaluate(&d, &q, &nu)?;
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(crate::workspace::root()?)
        .args(["run", "-q", "-p", "model-eval", "--"])
        .arg(&args.name)
        .arg("--q")
        .arg(&args.q)
        .arg("--nu")
        .arg(&args.nu)
        .status()
        .context("cannot run the compiled evaluator (cargo run -p model-eval)")?;
    if !status.success() {
        bail!(
            "the compiled evaluator failed for robot '{}' (see its message above)",
            args.name
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectors_parse_and_bad_entries_are_named() {
        assert_eq!(
            parse_vector("q", "1, -2.5,3e-1").expect("ok"),
            vec![1.0, -2.5, 0.3]
        );
        assert_eq!(parse_vector("q", "").expect("ok"), Vec::<f64>::new());
        let e = parse_vector("nu", "1,abc")
            .expect_err("abc is no number")
            .to_string();
        assert_eq!(e, "--nu: entry 2 'abc' is not a number");
        let e = parse_vector("q", "1,inf")
            .expect_err("inf rejected")
            .to_string();
        assert!(e.contains("not a finite number"), "{e}");
    }

    #[test]
    fn unknown_robot_lists_known_ones() {
        let e = resolve("no_such_robot_xyz", false)
            .expect_err("unknown")
            .to_string();
        assert!(
            e.starts_with("unknown robot 'no_such_robot_xyz'; known robots:"),
            "{e}"
        );
        let e = resolve("/nonexistent/robot.yaml", true)
            .expect_err("missing file")
            .to_string();
        assert!(e.contains("no such robot description file"), "{e}");
    }
}
