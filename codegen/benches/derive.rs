//! Criterion benches of the symbolic derivation (and of its verification) per robot and parameter mode.
//!
//! Before the timed runs, each case is derived once with the process's peak resident set reset
//! (`/proc/self/clear_refs`, Linux) so the printed `peak RSS` is that derivation's high-water mark.
//! Run with `cargo bench -p codegen --bench derive`.

use codegen::derive::{derive, verify};
use codegen::description::{ParamMode, Robot, load};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

const ROBOTS: [&str; 4] = ["paper", "offset_base", "arm7", "big13"];

fn robot(name: &str, mode: ParamMode) -> Option<Robot> {
    let yaml = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../model/robots/{name}/robot.yaml"));
    let mut r = load(&yaml)
        .map_err(|e| eprintln!("skipping {name}: {e}"))
        .ok()?;
    r.parameters = mode;
    Some(r)
}

/// VmHWM (peak resident set) of this process in KiB, after an optional reset.
fn peak_kib(reset: bool) -> Option<u64> {
    if reset {
        std::fs::write("/proc/self/clear_refs", "5").ok()?;
    }
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn report_memory() {
    for name in ROBOTS {
        for mode in [ParamMode::Symbolic, ParamMode::Numeric] {
            let Some(r) = robot(name, mode) else { continue };
            let before = peak_kib(true);
            let t0 = Instant::now();
            let d = match derive(&r) {
                Ok(d) => d,
                Err(e) => {
                    eprintln!("skipping {name} {mode:?}: {e}");
                    continue;
                }
            };
            let dt = t0.elapsed();
            let after = peak_kib(false);
            eprintln!(
                "{name} {mode:?}: nq {}, one derivation {dt:.2?}, {} nodes, arena {:.1} MiB, peak RSS {} MiB (baseline {} MiB)",
                d.q.len(),
                d.arena.len(),
                d.arena.heap_bytes() as f64 / (1u64 << 20) as f64,
                after.map_or("?".into(), |k| format!("{:.1}", k as f64 / 1024.0)),
                before.map_or("?".into(), |k| format!("{:.1}", k as f64 / 1024.0)),
            );
        }
    }
}

fn bench_derive(c: &mut Criterion) {
    report_memory();
    for name in ROBOTS {
        let mut group = c.benchmark_group(format!("derive/{name}"));
        group
            .sample_size(10)
            .measurement_time(Duration::from_secs(3));
        for mode in [ParamMode::Symbolic, ParamMode::Numeric] {
            let Some(r) = robot(name, mode).filter(|r| derive(r).is_ok()) else {
                continue;
            };
            let tag = format!("{mode:?}").to_lowercase();
            group.bench_function(format!("derive_{tag}"), |b| {
                b.iter(|| derive(black_box(&r)).expect("derivation"))
            });
            group.bench_function(format!("derive_verify_{tag}"), |b| {
                b.iter(|| {
                    let mut d = derive(black_box(&r)).expect("derivation");
                    verify(&mut d).expect("verification")
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench_derive);
criterion_main!(benches);
