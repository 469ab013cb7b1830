//! The fused `reduced_dynamics` of a generated model equals its five separate functions.

use model::Dynamics;

/// Seed of this file's random states.
const SEED: u64 = 0x9E37_79B9_7F4A_7C15;

fn check<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(m: &D)
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    for (q, nu) in tests::random_states::<NQ, NV>(SEED, 50) {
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
