//! The nominal and plant models of a scenario, with parameters addressed by name through the generated
//! `Params::NAMES` and `Params::get_mut` of every robot module.

use super::error::Error;
use super::scenario::{PerturbationSpec, Scenario};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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

/// Whether a field is a centre-of-mass offset (`cx_<link>`, `cy_<link>`, `cz_<link>`).
pub fn is_com(name: &str) -> bool {
    ["cx_", "cy_", "cz_"].iter().any(|p| name.starts_with(p))
}

/// The link an inertial field belongs to (`izz_link2` -> `link2`), or None for any other field.
pub fn link_of(name: &str) -> Option<&str> {
    if is_mass(name) || is_com(name) || is_inertia(name) {
        name.split_once('_').map(|(_, link)| link)
    } else {
        None
    }
}

/// The factors (mass, centre of mass, inertia) of [`PerturbationSpec`] for each link, in the order the
/// links first appear in `names`: 1 +- fraction, each sign one draw of a ChaCha8 stream seeded by
/// `seed`.
pub fn perturbation_factors<'a>(
    spec: &PerturbationSpec,
    names: &[&'a str],
) -> BTreeMap<&'a str, [f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let mut out = BTreeMap::new();
    for name in names {
        if let Some(link) = link_of(name) {
            out.entry(link).or_insert_with(|| {
                core::array::from_fn(|_| {
                    let sign = if rng.next_u32() & 1 == 0 { 1.0 } else { -1.0 };
                    1.0 + sign * spec.fraction
                })
            });
        }
    }
    out
}

/// A parameter file applied to the controller's nominal model (`nominal_params_file:`), as
/// `cargo xtask identify --out` writes it.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalParamsFile {
    /// The robot module the parameters are of.
    pub robot: String,
    /// Parameter values by name (`Params::NAMES`).
    pub params: BTreeMap<String, f64>,
}

impl NominalParamsFile {
    /// Reads and parses a parameter file; errors name the file and, for YAML errors, the line and
    /// column.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        yaml_serde::from_str(&text).map_err(|e| Error::Scenario {
            path: path.to_path_buf(),
            element: "yaml".into(),
            problem: e.to_string(),
        })
    }
}

/// Where a scenario's `nominal_params_file` is: as given when absolute, else beside the scenario file.
pub fn nominal_params_path(s: &Scenario, scenario_path: &Path) -> Option<PathBuf> {
    let f = s.nominal_params_file.as_ref()?;
    Some(if f.is_absolute() {
        f.clone()
    } else {
        scenario_path
            .parent()
            .map_or_else(|| f.clone(), |d| d.join(f))
    })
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
        || s.plant.inertia_scale != 1.0
        || s.plant.perturbation.is_some()
        || s.nominal_params_file.is_some();
    if names.is_empty() && perturbs {
        return Err(Error::Scenario {
            path: path.to_path_buf(),
            element: "params".into(),
            problem: format!(
                "robot '{}' is generated with numeric parameters, so its plant cannot be perturbed \
                 (params, plant.params, plant.mass_scale, plant.inertia_scale, plant.perturbation, \
                 nominal_params_file); generate it with \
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
    if let Some(spec) = &s.plant.perturbation {
        let factors = perturbation_factors(spec, names);
        for name in names {
            let Some(f) = link_of(name).and_then(|l| factors.get(l)) else {
                continue;
            };
            let k = if is_mass(name) {
                f[0]
            } else if is_com(name) {
                f[1]
            } else {
                f[2]
            };
            if let Some(v) = field(&mut plant, name) {
                *v *= k;
            }
        }
    }
    apply(&mut plant, "plant.params", &s.plant.params)?;
    if let Some(file) = nominal_params_path(s, path) {
        let loaded = NominalParamsFile::load(&file)?;
        if loaded.robot != s.robot {
            return Err(Error::Scenario {
                path: file,
                element: "robot".into(),
                problem: format!(
                    "the parameters are of robot '{}', the scenario runs '{}'",
                    loaded.robot, s.robot
                ),
            });
        }
        for (name, value) in &loaded.params {
            let slot = field(&mut nominal, name).ok_or_else(|| Error::Scenario {
                path: file.clone(),
                element: format!("params.{name}"),
                problem: format!("robot '{}' has no such parameter", s.robot),
            })?;
            if !value.is_finite() {
                return Err(Error::Scenario {
                    path: file.clone(),
                    element: format!("params.{name}"),
                    problem: format!("must be finite, got {value}"),
                });
            }
            *slot = *value;
        }
    }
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
