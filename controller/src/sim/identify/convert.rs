//! Fitted base parameters back to a robot's parameters, and their physical consistency.
//!
//! The base parameters beta = P theta fix only NB combinations of the NTH standard parameters theta.
//! Of all theta that give the fitted beta, the write-back takes the one closest to the nominal
//! theta_0 in the norm of the change relative to each parameter's nominal size: with
//! D = diag(d_j), d_j = max(|theta_0,j|, 1e-6 max_k |theta_0,k|), it minimises ||D^-1 (theta -
//! theta_0)|| subject to P theta = beta, so theta = theta_0 + D (P D)^+ (beta - P theta_0), (P D)^+
//! the Moore-Penrose pseudo-inverse (by SVD). In the unscaled norm a grouped term with a large
//! coefficient (400 yy_wheel in the vehicle's forward inertia m + 400 yy_wheel + ...) would take
//! the whole correction and turn a wheel's inertia negative; scaled, each parameter changes in
//! proportion to its size. Directions the base parameters do not see keep their nominal values. `params_from_standard` then
//! turns theta into masses, centres of mass and inertias about the centre of mass. A link is
//! physically consistent when its mass is positive and its inertia about the centre of mass is
//! positive definite and satisfies the triangle inequality of its principal moments
//! (I_1 + I_2 >= I_3 for every order).

use super::RobotModel;
use super::report::Consistency;
use nalgebra::{DMatrix, DVector, Matrix3};
use std::collections::BTreeMap;

/// The written-back parameters by name and each link's consistency.
pub type WrittenBack = (Vec<(String, f64)>, Vec<Consistency>);

/// The named parameters of theta_0 + P^+ (beta - P theta_0), and each link's consistency.
pub fn write_back<const NQ: usize, const NV: usize>(
    robot: &RobotModel<'_, NQ, NV>,
    theta_nominal: &DVector<f64>,
    beta: &DVector<f64>,
) -> Result<WrittenBack, String> {
    let p = &robot.base_map;
    let big = theta_nominal.amax();
    let d = theta_nominal.map(|t| t.abs().max(1e-6 * big).max(f64::MIN_POSITIVE));
    let pd = p * DMatrix::from_diagonal(&d);
    let pinv = pd
        .clone()
        .pseudo_inverse(1e-12 * pd.norm().max(f64::MIN_POSITIVE))
        .map_err(|e| format!("no pseudo-inverse of the base-parameter map: {e}"))?;
    let step = pinv * (beta - p * theta_nominal);
    let theta = theta_nominal + step.component_mul(&d);
    let params = (robot.params_of)(&theta, &robot.nominal);
    let consistency = consistency(&params);
    Ok((params, consistency))
}

/// Each link's mass, principal moments about its centre of mass and the two checks, from named
/// parameters (`m_<link>`, `ixx_<link>` ... `izz_<link>`, the inertia about the centre of mass).
pub fn consistency(params: &[(String, f64)]) -> Vec<Consistency> {
    let map: BTreeMap<&str, f64> = params.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let mut out = Vec::new();
    for (name, mass) in params {
        let Some(link) = name.strip_prefix("m_") else {
            continue;
        };
        let get = |k: &str| {
            map.get(format!("{k}_{link}").as_str())
                .copied()
                .unwrap_or(0.0)
        };
        let i = Matrix3::new(
            get("ixx"),
            get("ixy"),
            get("ixz"),
            get("ixy"),
            get("iyy"),
            get("iyz"),
            get("ixz"),
            get("iyz"),
            get("izz"),
        );
        let mut moments: Vec<f64> = i.symmetric_eigenvalues().iter().copied().collect();
        moments.sort_by(f64::total_cmp);
        let positive_definite = moments.iter().all(|m| *m > 0.0);
        // Rounding of a thin rod's zero moment must not count as a violation.
        let tol = 1e-9 * moments.iter().copied().fold(0.0, f64::max);
        let triangle = moments.len() == 3 && moments[0] + moments[1] + tol >= moments[2];
        out.push(Consistency {
            link: link.to_string(),
            mass: *mass,
            principal_moments: moments,
            mass_positive: *mass > 0.0,
            positive_definite,
            triangle_inequality: triangle,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_is_consistent_and_a_flat_violator_is_not() {
        let disc = [
            ("m_a", 1.0),
            ("ixx_a", 0.25),
            ("iyy_a", 0.25),
            ("izz_a", 0.5),
            ("m_b", 1.0),
            ("ixx_b", 0.1),
            ("iyy_b", 0.1),
            ("izz_b", 0.5),
            ("m_c", -1.0),
        ]
        .map(|(n, v)| (n.to_string(), v));
        let c = consistency(&disc);
        assert!(c[0].mass_positive && c[0].positive_definite && c[0].triangle_inequality);
        assert!(c[1].positive_definite && !c[1].triangle_inequality);
        assert!(!c[2].mass_positive && !c[2].positive_definite);
    }
}
