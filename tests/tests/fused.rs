//! The fused `reduced_dynamics` of a generated model equals its five separate functions.

use model::Dynamics;
use nalgebra::SVector;

/// A small deterministic generator, so the states differ without a dependency.
fn states<const NQ: usize, const NV: usize>(n: usize) -> Vec<(SVector<f64, NQ>, SVector<f64, NV>)> {
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    };
    (0..n)
        .map(|_| {
            (
                SVector::from_fn(|_, _| next()),
                SVector::from_fn(|_, _| next()),
            )
        })
        .collect()
}

fn check<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(m: &D)
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    for (q, nu) in states::<NQ, NV>(50) {
        let r = m.reduced_dynamics(&q, &nu);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()));
        assert!(
            r.mbar
                .iter()
                .zip(m.reduced_mass_matrix(&q).iter())
                .all(|(a, b)| close(*a, *b))
        );
        let cbar = m.reduced_coriolis_matrix(&q, &nu);
        assert!(r.cbar.iter().zip(cbar.iter()).all(|(a, b)| close(*a, *b)));
        assert!(
            r.gbar
                .iter()
                .zip(m.reduced_gravity_vector(&q).iter())
                .all(|(a, b)| close(*a, *b))
        );
        assert!(
            r.bbar
                .iter()
                .zip(m.reduced_input_matrix(&q).iter())
                .all(|(a, b)| close(*a, *b))
        );
        assert!(
            r.s.iter()
                .zip(m.null_space(&q).iter())
                .all(|(a, b)| close(*a, *b))
        );
    }
}

#[test]
fn fused_reduced_dynamics_equals_the_separate_functions() {
    check(&model::paper::Model::<f64>::default());
    check(&model::offset_base::Model::<f64>::default());
}
