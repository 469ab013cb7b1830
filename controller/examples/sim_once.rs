//! Runs one controller variant of one scenario once, without file output: a target for profilers.
//!
//! `cargo run --release -p controller --features sim --example sim_once -- fig7_friction_nn nn`, or
//! the same binary under `valgrind --tool=callgrind` for instruction counts that do not depend on
//! how busy the machine is.

use controller::sim::scenario::Scenario;
use model::paper;
use std::path::Path;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("fig7_friction_nn", String::as_str);
    let variant = args.get(1).map_or("nn", String::as_str);
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(format!("{name}.yaml"));
    let s = match Scenario::load(&path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let (nominal, plant) = match controller::sim_models!(paper, &s, &path) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let variants = vec![variant.to_string()];
    let t0 = Instant::now();
    let r = controller::run_robot!(
        run_scenario,
        paper,
        &s,
        &nominal,
        &plant,
        Some(&variants),
        &mut |_, _| {}
    );
    let wall = t0.elapsed().as_secs_f64();
    match r {
        Ok(r) => {
            let m = &r[0].metrics;
            println!(
                "{name}/{variant}: {:.3} s wall, {} steps, rms position (2nd half) {:.3e} m",
                wall, m.steps, m.rms_position_second_half
            );
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
