//! Criterion benches of generation: load, derivation, emission and the whole `generate` per robot.
//!
//! Robots: every `model/robots/<name>/robot.yaml` of the workspace (the paper robot, the 7-DoF arm,
//! big13, ...). Run with `cargo bench -p codegen --bench generate`; `cargo xtask bench` reports the
//! same costs per robot in one table, together with peak memory and evaluation times.

use codegen::derive::{derive, verify};
use codegen::description::load;
use codegen::generate::{generate, module::emit_module};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

/// Every checked-in robot description, sorted by name.
fn robots() -> Vec<(String, PathBuf)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../model/robots");
    let mut out: Vec<(String, PathBuf)> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| {
                    (
                        e.file_name().to_string_lossy().into_owned(),
                        e.path().join("robot.yaml"),
                    )
                })
                .filter(|(_, p)| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

fn bench_generation(c: &mut Criterion) {
    for (name, yaml) in robots() {
        let Ok(robot) = load(&yaml) else {
            eprintln!("skipping {name}: its description does not load");
            continue;
        };
        let Ok(mut derived) = derive(&robot) else {
            eprintln!("skipping {name}: its derivation fails");
            continue;
        };
        // Emission documents what verification established, so it needs the report.
        let Ok(report) = verify(&mut derived) else {
            eprintln!("skipping {name}: its verification fails");
            continue;
        };
        let mut group = c.benchmark_group(name.as_str());
        // Derivations take from milliseconds to seconds: few samples, bounded time.
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(3));
        group.bench_function("load", |b| {
            b.iter(|| load(black_box(&yaml)).map(|r| r.links.len()))
        });
        group.bench_function("derive", |b| {
            b.iter(|| derive(black_box(&robot)).map(|d| d.m.data.len()))
        });
        group.bench_function("emit", |b| {
            b.iter(|| emit_module(black_box(&derived), &report).map(|m| m.source.len()))
        });
        group.bench_function("generate (load, derive, verify, emit)", |b| {
            b.iter(|| generate(black_box(&yaml)).map(|g| g.source.len()))
        });
        group.finish();
    }
}

criterion_group!(benches, bench_generation);
criterion_main!(benches);
