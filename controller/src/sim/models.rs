//! The nominal and plant models of a scenario, with parameters addressed by name through the generated
//! `Params::NAMES` and `Params::get_mut` of every robot module.

use super::error::Error;
use super::scenario::Scenario;
use std::collections::BTreeMap;
use std::path::Path;

/// Whether a field is a mass (`m_<link>`), scaled by a scenario's `mass_scale`.
pub fn is_mass(name: &str) -> bool {
    name.starts_with("m_")
}

/// Whether a field is an inertia-tensor entry (`ixx_<link>` ... `izz_<link>`), scaled by `inertia_scale`.
pub fn is_inertia(name: &str) -> bool {
    ["ixx_", "ixy_", "ixz_", "iyy_", "iyz_", "izz_"]
        .iter()
        .any(|p| name.starts_with(p))
}

/// The nominal and the plant parameters of a scenario: `params` overrides go to both, then the plant's
/// masses and inertias are scaled and its own overrides applied. `names` lists every field of P in
/// declaration order and `field` gives a field by name (the generated `Params::NAMES` and
/// `Params::get_mut`). Unknown names are errors naming the scenario file and the key; a robot with
/// numeric parameters (no fields) cannot be perturbed, and a scenario that asks for it is an error.
pub fn params<P: Copy>(
    s: &Scenario,
    path: &Path,
    names: &[&str],
    nominal: P,
    field: impl for<'a> Fn(&'a mut P, &str) -> Option<&'a mut f64>,
) -> Result<(P, P), Error> {
    let perturbs = !s.params.is_empty()
        || !s.plant.params.is_empty()
        || s.plant.mass_scale != 1.0
        || s.plant.inertia_scale != 1.0;
    if names.is_empty() && perturbs {
        return Err(Error::Scenario {
            path: path.to_path_buf(),
            element: "params".into(),
            problem: format!(
                "robot '{}' is generated with numeric parameters, so its plant cannot be perturbed \
                 (params, plant.params, plant.mass_scale, plant.inertia_scale); generate it with \
                 `parameters: symbolic` to vary them",
                s.robot
            ),
        });
    }
    let apply = |p: &mut P, key: &str, map: &BTreeMap<String, f64>| {
        for (name, value) in map {
            let slot = field(p, name).ok_or_else(|| Error::Scenario {
                path: path.to_path_buf(),
                element: format!("{key}.{name}"),
                problem: format!(
                    "robot '{}' has no parameter '{name}' (known: {})",
                    s.robot,
                    names.join(", ")
                ),
            })?;
            *slot = *value;
        }
        Ok::<(), Error>(())
    };
    let mut nominal = nominal;
    apply(&mut nominal, "params", &s.params)?;
    let mut plant = nominal;
    for name in names {
        let scale = if is_mass(name) {
            s.plant.mass_scale
        } else if is_inertia(name) {
            s.plant.inertia_scale
        } else {
            1.0
        };
        if let Some(v) = field(&mut plant, name) {
            *v *= scale;
        }
    }
    apply(&mut plant, "plant.params", &s.plant.params)?;
    Ok((nominal, plant))
}

/// The nominal and plant models of scenario `$s` (file `$path`) for the generated robot module `$m`
/// (an identifier naming the module, e.g. after `use model::paper;` or inside `model::dispatch!`):
/// [`params`] over the module's `Params::NAMES` and `Params::get_mut`, then `Model::new` on each.
#[macro_export]
macro_rules! sim_models {
    ($m:ident, $s:expr, $path:expr) => {
        $crate::sim::models::params(
            $s,
            $path,
            &$m::Params::<f64>::NAMES,
            $m::Params::<f64>::default(),
            $m::Params::<f64>::get_mut,
        )
        .map(|(n, p)| ($m::Model::new(n), $m::Model::new(p)))
    };
}
