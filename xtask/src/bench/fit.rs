//! Power-law fits cost ~ c n^k by least squares on log(cost) against log(n).

/// A fitted power law cost = c n^k and its coefficient of determination in log space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerLaw {
    /// The exponent k.
    pub k: f64,
    /// The prefactor c.
    pub c: f64,
    /// R^2 of the straight-line fit of log(cost) on log(n).
    pub r2: f64,
}

/// Fits cost ~ c n^k to the points (n_i, cost_i), i = 1..N, N >= 2, every value > 0.
///
/// With x = ln n, y = ln cost: k = sum (x - xbar)(y - ybar) / sum (x - xbar)^2,
/// ln c = ybar - k xbar, R^2 = 1 - SS_res / SS_tot (1 when every y is equal and fitted).
/// Returns `None` for fewer than two distinct n or a non-positive or non-finite value.
pub fn power_law(points: &[(f64, f64)]) -> Option<PowerLaw> {
    if points
        .iter()
        .any(|&(n, y)| !(n > 0.0 && y > 0.0 && n.is_finite() && y.is_finite()))
    {
        return None;
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|&(n, y)| (n.ln(), y.ln())).collect();
    let len = logs.len() as f64;
    let xbar = logs.iter().map(|p| p.0).sum::<f64>() / len;
    let ybar = logs.iter().map(|p| p.1).sum::<f64>() / len;
    let sxx: f64 = logs.iter().map(|p| (p.0 - xbar).powi(2)).sum();
    if sxx <= 0.0 || sxx.is_nan() {
        return None;
    }
    let sxy: f64 = logs.iter().map(|p| (p.0 - xbar) * (p.1 - ybar)).sum();
    let k = sxy / sxx;
    let ln_c = ybar - k * xbar;
    let ss_res: f64 = logs.iter().map(|p| (p.1 - (ln_c + k * p.0)).powi(2)).sum();
    let ss_tot: f64 = logs.iter().map(|p| (p.1 - ybar).powi(2)).sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    Some(PowerLaw {
        k,
        c: ln_c.exp(),
        r2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// An exact power law is recovered exactly, for any exponent and prefactor.
    #[test]
    fn exact_power_laws_are_recovered() {
        for (c, k) in [(3.0, 2.0), (0.5, 3.7), (120.0, -1.0), (7.0, 0.0)] {
            let pts: Vec<(f64, f64)> = (2..=7)
                .map(|n| (n as f64, c * (n as f64).powf(k)))
                .collect();
            let f = power_law(&pts).unwrap();
            assert!((f.k - k).abs() < 1e-12, "k {} vs {k}", f.k);
            assert!((f.c - c).abs() < 1e-10 * c, "c {} vs {c}", f.c);
            assert!((f.r2 - 1.0).abs() < 1e-12);
        }
    }

    /// Two points determine the line: the slope through them, computed by hand.
    #[test]
    fn two_points_give_the_secant_slope() {
        let f = power_law(&[(2.0, 10.0), (4.0, 80.0)]).unwrap();
        assert!((f.k - 3.0).abs() < 1e-12);
    }

    #[test]
    fn degenerate_inputs_are_refused() {
        assert_eq!(power_law(&[(2.0, 1.0)]), None);
        assert_eq!(power_law(&[(2.0, 1.0), (2.0, 3.0)]), None);
        assert_eq!(power_law(&[(2.0, 1.0), (3.0, 0.0)]), None);
        assert_eq!(power_law(&[(2.0, 1.0), (3.0, f64::NAN)]), None);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Multiplicative noise within +-1 % moves the exponent by a bounded amount only,
        /// and the residual drops R^2 below 1 unless the noise happens to be a power law.
        #[test]
        fn noisy_power_law_is_close(k in -2.0f64..4.0, noise in proptest::collection::vec(-0.01f64..0.01, 6)) {
            let pts: Vec<(f64, f64)> =
                (2..=7).zip(&noise).map(|(n, e)| (n as f64, (n as f64).powf(k) * (1.0 + e))).collect();
            let f = power_law(&pts).unwrap();
            // ln(1.01) / (half the spread of ln n over 2..7) bounds the slope error.
            prop_assert!((f.k - k).abs() < 0.05, "k {} vs {}", f.k, k);
            prop_assert!(f.r2 <= 1.0 + 1e-12);
        }
    }
}
