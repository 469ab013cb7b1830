//! Timing kit of the bench harness (written by `cargo xtask bench`; do not edit).
//!
//! The method: inputs are drawn from a seeded generator before timing; each sample runs one input
//! many times (enough for the sample to last `sample_ns`), with `std::hint::black_box` on the input
//! and the output so that nothing is hoisted or discarded; the reported cost is the median over
//! samples of the per-call time, and consecutive samples use different inputs.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng as _, SeedableRng};
use std::hint::black_box;
use std::time::Instant;

/// How long and how often to sample.
#[derive(Clone, Copy, Debug)]
pub struct Config {
    /// Number of samples per function (the median is taken over these).
    pub samples: usize,
    /// Target duration of one sample, ns.
    pub sample_ns: u128,
    /// Seed of the input generator.
    pub seed: u64,
}

impl Config {
    /// Reads `--samples N`, `--sample-us N`, `--seed N` from the command line (defaults 51, 1000, 7).
    pub fn from_args() -> Config {
        let args: Vec<String> = std::env::args().collect();
        let get = |flag: &str, default: u64| -> u64 {
            args.iter()
                .position(|a| a == flag)
                .and_then(|i| args.get(i + 1))
                .and_then(|v| v.parse().ok())
                .unwrap_or(default)
        };
        Config {
            samples: get("--samples", 51) as usize,
            sample_ns: u128::from(get("--sample-us", 1000)) * 1000,
            seed: get("--seed", 7),
        }
    }
}

/// The seeded input generator.
#[derive(Debug)]
pub struct Rng(ChaCha8Rng);

impl Rng {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(ChaCha8Rng::seed_from_u64(seed))
    }

    /// A uniform draw in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }
}

/// Median per-call time of `f`, ns, over `cfg.samples` samples; sample `s` uses `inputs[s % len]`.
pub fn median_ns<I, O>(cfg: &Config, inputs: &[I], mut f: impl FnMut(&I) -> O) -> f64 {
    assert!(!inputs.is_empty(), "median_ns needs at least one input");
    // Warm up and calibrate: double the iteration count until one batch lasts a sample.
    let mut iters: u64 = 1;
    loop {
        let t = Instant::now();
        for _ in 0..iters {
            black_box(f(black_box(&inputs[0])));
        }
        if t.elapsed().as_nanos() >= cfg.sample_ns || iters >= 1 << 30 {
            break;
        }
        iters *= 2;
    }
    let mut per_call: Vec<f64> = (0..cfg.samples)
        .map(|s| {
            let input = &inputs[s % inputs.len()];
            let t = Instant::now();
            for _ in 0..iters {
                black_box(f(black_box(input)));
            }
            t.elapsed().as_nanos() as f64 / iters as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[per_call.len() / 2]
}

/// Largest entry-wise difference of `a` and `b` relative to the largest magnitude of `b` (at least 1).
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}
