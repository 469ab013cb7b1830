//! The fused forward terms with their sines and cosines given (`reduced_forward_terms_trig`, what
//! the simulator's RK4 stages call with rotated values) on every robot: given `forward_trig(q)` they
//! are `reduced_forward_terms` to the bit; they read `sc` only at the coordinates `forward_trig_mask`
//! marks (the simulator rotates every lane but falls back to `forward_trig`, which fills only
//! those); and given (sin, cos) rotated from a nearby state, they agree with the direct evaluation
//! there to rounding.

use model::Dynamics;
use model::trig::{ROTATE_RANGE, rotate};
use nalgebra::SVector;

/// Seed of this file's random states.
const SEED: u64 = 0x0DDB_1A5E_5BAD_5EED;

/// Every field of the forward terms, in one list (for bitwise and tolerance comparisons).
fn fields<const NQ: usize, const NV: usize, const NU: usize>(
    f: &model::ForwardTerms<f64, NQ, NV, NU>,
) -> Vec<f64> {
    f.mbar
        .iter()
        .chain(f.bias.iter())
        .chain(f.bbar.iter())
        .chain(f.qd.iter())
        .copied()
        .collect()
}

fn check<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(m: &D)
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let mask = m.forward_trig_mask();
    assert!(
        mask.iter().any(|&b| b),
        "{}: no angle in the forward terms",
        D::NAME
    );
    for (k, (q, nu)) in tests::random_states::<NQ, NV>(SEED, 40)
        .into_iter()
        .enumerate()
    {
        let direct = fields(&m.reduced_forward_terms(&q, &nu));
        let sc = m.forward_trig(&q);
        for i in 0..NQ {
            let want = if mask[i] {
                model::trig::sin_cos(q[i])
            } else {
                (0.0, 1.0)
            };
            // The batched kernel is within an ulp of libm, not its bits.
            assert!(
                (sc[i].0 - want.0).abs() <= 2.0 * f64::EPSILON
                    && (sc[i].1 - want.1).abs() <= 2.0 * f64::EPSILON,
                "{}: forward_trig[{i}] = {:?}, sin_cos = {want:?}",
                D::NAME,
                sc[i]
            );
        }
        let given = fields(&m.reduced_forward_terms_trig(&sc, &q, &nu));
        assert!(
            given
                .iter()
                .zip(&direct)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "{}: the variant given forward_trig(q) differs from reduced_forward_terms",
            D::NAME
        );
        // Garbage at an unmarked coordinate is not read; at a marked one it is.
        for i in 0..NQ {
            let mut bad = sc;
            bad[i] = (7.0, -3.0);
            let out = fields(&m.reduced_forward_terms_trig(&bad, &q, &nu));
            let same = out
                .iter()
                .zip(&direct)
                .all(|(a, b)| a.to_bits() == b.to_bits());
            if mask[i] {
                assert!(
                    !same,
                    "{}: coordinate {i} is marked but its (sin, cos) is not read",
                    D::NAME
                );
            } else {
                assert!(
                    same,
                    "{}: coordinate {i} is not marked but its (sin, cos) is read",
                    D::NAME
                );
            }
        }
        // An RK4 stage's angles: rotated from q's (sin, cos) by increments up to the range.
        let d: SVector<f64, NQ> = SVector::from_fn(|i, _| {
            ROTATE_RANGE * ((i as f64 + 1.0) * 0.37 + k as f64 * 0.11).sin()
        });
        let q2 = q + d;
        let rotated: [(f64, f64); NQ] = core::array::from_fn(|i| rotate(sc[i], d[i]));
        let near = fields(&m.reduced_forward_terms_trig(&rotated, &q2, &nu));
        let at = fields(&m.reduced_forward_terms(&q2, &nu));
        let scale = at.iter().fold(1.0f64, |a, x| a.max(x.abs()));
        for (j, (a, b)) in near.iter().zip(&at).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * scale,
                "{}: entry {j} with rotated sines and cosines {a}, direct {b}",
                D::NAME
            );
        }
    }
}

#[test]
fn forward_terms_with_given_trigonometry_on_every_robot() {
    check(&model::paper::Model::<f64>::default());
    check(&model::offset_base::Model::<f64>::default());
    check(&model::arm7::Model::<f64>::default());
    check(&model::arm7_sym::Model::<f64>::default());
    check(&model::big13::Model::<f64>::default());
}
