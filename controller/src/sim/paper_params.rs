//! Named access to the generated `model::paper::Params` fields, for scenario overrides and scaling.
//!
//! The generated struct has plain fields; scenarios name them as strings (`iyy_wheel_r: 0.001`). The list
//! below must name every field: if the generator renames one, this file stops compiling, which is the
//! point (a silently ignored override would make a scenario lie).

use model::paper::Params;

macro_rules! fields {
    ($($f:ident),* $(,)?) => {
        /// Every parameter field name, in declaration order.
        pub const FIELDS: &[&str] = &[$(stringify!($f)),*];

        /// A mutable reference to the field called `name`, or `None` if there is no such field.
        pub fn field_mut<'a>(p: &'a mut Params<f64>, name: &str) -> Option<&'a mut f64> {
            match name {
                $(stringify!($f) => Some(&mut p.$f),)*
                _ => None,
            }
        }
    };
}

fields!(
    m_base_link,
    cx_base_link,
    cy_base_link,
    cz_base_link,
    ixx_base_link,
    ixy_base_link,
    ixz_base_link,
    iyy_base_link,
    iyz_base_link,
    izz_base_link,
    m_wheel_r,
    cx_wheel_r,
    cy_wheel_r,
    cz_wheel_r,
    ixx_wheel_r,
    ixy_wheel_r,
    ixz_wheel_r,
    iyy_wheel_r,
    iyz_wheel_r,
    izz_wheel_r,
    m_wheel_l,
    cx_wheel_l,
    cy_wheel_l,
    cz_wheel_l,
    ixx_wheel_l,
    ixy_wheel_l,
    ixz_wheel_l,
    iyy_wheel_l,
    iyz_wheel_l,
    izz_wheel_l,
    m_link1,
    cx_link1,
    cy_link1,
    cz_link1,
    ixx_link1,
    ixy_link1,
    ixz_link1,
    iyy_link1,
    iyz_link1,
    izz_link1,
    m_link2,
    cx_link2,
    cy_link2,
    cz_link2,
    ixx_link2,
    ixy_link2,
    ixz_link2,
    iyy_link2,
    iyz_link2,
    izz_link2,
    r
);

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

/// The nominal and the plant models of a scenario for the paper robot: `params` overrides go to both,
/// then the plant's masses and inertias are scaled and its own overrides applied. Unknown names are
/// errors naming the scenario file and the key.
pub fn models(
    s: &super::scenario::Scenario,
    path: &std::path::Path,
) -> Result<(model::paper::Model<f64>, model::paper::Model<f64>), super::Error> {
    let apply = |p: &mut Params<f64>, key: &str, map: &std::collections::BTreeMap<String, f64>| {
        for (name, value) in map {
            let slot = field_mut(p, name).ok_or_else(|| super::Error::Scenario {
                path: path.to_path_buf(),
                element: format!("{key}.{name}"),
                problem: format!(
                    "robot 'paper' has no parameter '{name}' (known: {})",
                    FIELDS.join(", ")
                ),
            })?;
            *slot = *value;
        }
        Ok::<(), super::Error>(())
    };
    let mut nominal = Params::<f64>::default();
    apply(&mut nominal, "params", &s.params)?;
    let mut plant = nominal;
    for name in FIELDS {
        let scale = if is_mass(name) {
            s.plant.mass_scale
        } else if is_inertia(name) {
            s.plant.inertia_scale
        } else {
            1.0
        };
        if let Some(v) = field_mut(&mut plant, name) {
            *v *= scale;
        }
    }
    apply(&mut plant, "plant.params", &s.plant.params)?;
    Ok((
        model::paper::Model::new(nominal),
        model::paper::Model::new(plant),
    ))
}
