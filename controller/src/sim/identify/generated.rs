//! The identification model of a robot module with a generated regressor (`model::<robot>::NB`,
//! `base_regressor`, `base_parameters`, `standard_parameters`, `params_from_standard`), as a
//! [`super::RobotModel`].

/// Builds the [`super::RobotModel`] of the generated module `$m` (an identifier naming it) for robot
/// name `$robot`, starting from the named parameters `$nominal` (a `BTreeMap<String, f64>`): its
/// base regressor at the description's kinematic parameters (the wheel radius), P (beta = P theta)
/// as `base_parameters` of each unit vector at the same radius, and the conversions by name through
/// `Params::get_mut`. The plant must share the description's kinematic parameters.
#[macro_export]
macro_rules! identification_model {
    ($m:ident, $robot:expr, $nominal:expr) => {{
        use nalgebra::{DMatrix, DVector, SVector};
        use $crate::sim::identify::RobotModel;
        let named = |on: &std::collections::BTreeMap<String, f64>| {
            let mut p = $m::Params::<f64>::default();
            for (n, v) in on {
                match p.get_mut(n) {
                    Some(slot) => *slot = *v,
                    None => return Err(format!("robot '{}' has no parameter '{n}'", $robot)),
                }
            }
            Ok(p)
        };
        let params = $m::Params::<f64>::default();
        let base_map = DMatrix::from_fn($m::NB, $m::NTH, |i, j| {
            $m::base_parameters(
                &params,
                &SVector::<f64, { $m::NTH }>::from_fn(|k, _| if k == j { 1.0 } else { 0.0 }),
            )[i]
        });
        RobotModel::<{ $m::NQ }, { $m::NV }> {
            robot: $robot,
            regressor: "generated",
            base_names: $m::BASE_PARAMETERS.iter().map(|s| s.to_string()).collect(),
            base_expressions: $m::BASE_PARAMETER_EXPRESSIONS
                .iter()
                .map(|s| s.to_string())
                .collect(),
            base_regressor: Box::new(move |q, nu, nd| {
                let y = $m::base_regressor(&params, q, nu, nd);
                DMatrix::from_fn($m::NV, $m::NB, |i, j| y[(i, j)])
            }),
            base_map,
            standard_of: Box::new(move |on| {
                let p = named(on)?;
                let th = $m::standard_parameters(&p);
                Ok(DVector::from_iterator($m::NTH, th.iter().copied()))
            }),
            params_of: Box::new(move |theta, on| {
                let mut p = named(on).unwrap_or_default();
                let th = SVector::<f64, { $m::NTH }>::from_fn(|k, _| {
                    theta.get(k).copied().unwrap_or(0.0)
                });
                $m::params_from_standard(&th, &mut p);
                $m::Params::<f64>::NAMES
                    .iter()
                    .filter_map(|n| p.get(n).map(|v| (n.to_string(), v)))
                    .collect()
            }),
            nominal: $nominal,
        }
    }};
}
