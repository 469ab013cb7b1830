//! The generator's M_f (composite rigid bodies) and C_f (body Jacobians) equal the textbook ones.
//!
//! Each pair is built from one description in one arena by independent formulas: M_f by the
//! composite-rigid-body algorithm against the kinetic energy's Jacobian form, and C_f from the
//! body Jacobians (never differentiating M_f) against the Christoffel symbols of the energy
//! route's M_f (nothing but its derivatives). They must agree exactly in the trig normal form
//! where that is small enough, and at random states everywhere.

use codegen::derive::check::routes;
use codegen::description::{ParamMode, load};
use codegen::expr::eval::Evaluator;
use codegen::expr::nf::{self, NfLimits};
use codegen::expr::{Arena, Id};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Worst relative difference (entry difference over the reference's largest entry) of `x`
/// against `y` over `states` random states; parameters stay at `defaults`.
fn worst_difference(
    arena: &Arena,
    x: &[Id],
    y: &[Id],
    defaults: &BTreeMap<Id, f64>,
    states: usize,
) -> f64 {
    let n = x.len();
    let mut outs = x.to_vec();
    outs.extend_from_slice(y);
    let ev = Evaluator::new(arena, &outs);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut uniform = |lo: f64, hi: f64| {
        // 53 random bits give a uniform double in [0, 1).
        let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    };
    let mut worst: f64 = 0.0;
    for _ in 0..states {
        // Parameters keep their defaults (the wheels must stay axisymmetric), coordinates and
        // rates roam.
        let env: BTreeMap<Id, f64> = ev
            .inputs()
            .iter()
            .map(|&s| {
                (
                    s,
                    defaults
                        .get(&s)
                        .copied()
                        .unwrap_or_else(|| uniform(-2.0, 2.0)),
                )
            })
            .collect();
        let v = ev.eval_map(&env).unwrap();
        let scale = v[n..].iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
        for k in 0..n {
            worst = worst.max((v[k] - v[n + k]).abs() / scale);
        }
    }
    worst
}

/// Whether every entry of `x - y` is proven zero in the normal form.
fn proven_equal(arena: &mut Arena, x: &[Id], y: &[Id]) -> bool {
    let limits = NfLimits { max_terms: 20_000 };
    x.iter().zip(y).all(|(&u, &v)| {
        let d = arena.sub(u, v);
        nf::is_zero(arena, d, &limits).unwrap_or(false)
    })
}

/// (worst M difference, worst C difference, worst G difference, all proven exactly) for one
/// description.
fn compare(rel: &str, mode: ParamMode, states: usize, exact: bool) -> (f64, f64, f64, bool) {
    let mut robot = load(&root().join(rel)).unwrap_or_else(|e| panic!("{e}"));
    robot.parameters = mode;
    let mut r = routes(&robot).unwrap_or_else(|e| panic!("{e}"));
    let defaults: BTreeMap<Id, f64> = r.params.iter().map(|p| (p.symbol, p.default)).collect();
    let (m1, m2) = (r.mass_crba.data.clone(), r.mass_lagrange.data.clone());
    let (c0, c1, c2) = (
        r.coriolis_recursive.data.clone(),
        r.coriolis_jacobian.data.clone(),
        r.coriolis_christoffel.data.clone(),
    );
    let wm = worst_difference(&r.arena, &m1, &m2, &defaults, states);
    let (g1, g2) = (r.gravity_crba.data.clone(), r.gravity_lagrange.data.clone());
    let wc = worst_difference(&r.arena, &c1, &c2, &defaults, states)
        .max(worst_difference(&r.arena, &c0, &c2, &defaults, states));
    let wg = worst_difference(&r.arena, &g1, &g2, &defaults, states);
    let proven = exact
        && proven_equal(&mut r.arena, &m1, &m2)
        && proven_equal(&mut r.arena, &c1, &c2)
        && proven_equal(&mut r.arena, &c0, &c2)
        && proven_equal(&mut r.arena, &g1, &g2);
    (wm, wc, wg, proven)
}

#[test]
fn small_robots_agree_exactly() {
    for rel in [
        "tests/robots/diffdrive/robot.yaml",
        "tests/robots/planar2/robot.yaml",
        "model/robots/paper/robot.yaml",
    ] {
        for mode in [ParamMode::Symbolic, ParamMode::Numeric] {
            // With symbolic parameters C_f's two routes agree only where the wheels are
            // axisymmetric (equal symbols for equal moments), which the normal form cannot know;
            // numerically both are compared at the description's (axisymmetric) values.
            let exact = mode == ParamMode::Numeric;
            let (wm, wc, wg, proven) = compare(rel, mode, 50, exact);
            eprintln!(
                "{rel} {mode:?}: worst relative difference M {wm:.1e}, C {wc:.1e}, G {wg:.1e}, exact {proven}"
            );
            assert!(
                wm < 1e-12 && wc < 1e-12 && wg < 1e-12,
                "{rel}: M {wm}, C {wc}, G {wg}"
            );
            assert!(proven || !exact, "{rel}: difference not proven zero");
        }
    }
}

#[test]
fn spatial_arms_agree_numerically() {
    for rel in [
        "model/robots/offset_base/robot.yaml",
        "model/robots/arm7/robot.yaml",
        "model/robots/big13/robot.yaml",
    ] {
        let (wm, wc, wg, _) = compare(rel, ParamMode::Numeric, 30, false);
        eprintln!("{rel}: worst relative difference M {wm:.1e}, C {wc:.1e}, G {wg:.1e}");
        assert!(
            wm < 1e-11 && wc < 1e-11 && wg < 1e-11,
            "{rel}: M {wm}, C {wc}, G {wg}"
        );
    }
}

#[test]
fn symbolic_mass_matrices_agree_exactly() {
    // M_f needs no axisymmetry: the two routes are equal for every parameter value.
    let rel = "model/robots/paper/robot.yaml";
    let robot = load(&root().join(rel)).unwrap_or_else(|e| panic!("{e}"));
    let mut r = routes(&robot).unwrap_or_else(|e| panic!("{e}"));
    let (m1, m2) = (r.mass_crba.data.clone(), r.mass_lagrange.data.clone());
    assert!(proven_equal(&mut r.arena, &m1, &m2));
    let (g1, g2) = (r.gravity_crba.data.clone(), r.gravity_lagrange.data.clone());
    assert!(proven_equal(&mut r.arena, &g1, &g2));
}
