//! Inertial parameters of every lumped link and the wheel radius, overridable by the contract's field names.
//!
//! Naming (shared with the derivation): per link `<link>` with its sanitized name (non-alphanumerics become `_`,
//! lowercase) the fields `m_`, `cx_`, `cy_`, `cz_`, `ixx_`, `ixy_`, `ixz_`, `iyy_`, `iyz_`, `izz_` followed by the
//! link name; the wheel radius is `r`.

use super::Error;
use codegen::description::Robot;
use nalgebra::{Matrix3, Vector3};
use std::collections::BTreeMap;

/// The contract's sanitized form of a link name: non-alphanumerics become `_`, letters are lowercased.
pub fn sanitize(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// Mass, centre of mass (link frame) and inertia about the centre of mass (link-frame axes) of one link.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, kg m^2 (symmetric).
    pub inertia: Matrix3<f64>,
}

/// All numeric parameters the oracle uses, indexed like `Robot::links`.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// One entry per link of the robot, same order as `Robot::links`.
    pub links: Vec<Inertial>,
    /// Wheel radius r, m.
    pub wheel_radius: f64,
    sanitized: Vec<String>,
}

impl Params {
    /// The robot's own values.
    pub fn from_robot(robot: &Robot) -> Params {
        Params {
            links: robot
                .links
                .iter()
                .map(|l| Inertial {
                    mass: l.mass,
                    com: l.com,
                    inertia: l.inertia,
                })
                .collect(),
            wheel_radius: robot.wheel_radius,
            sanitized: robot.links.iter().map(|l| sanitize(&l.name)).collect(),
        }
    }

    /// Every parameter by its field name with its current value (sorted by name, deterministic).
    pub fn named(&self) -> BTreeMap<String, f64> {
        let mut out = BTreeMap::new();
        out.insert("r".to_owned(), self.wheel_radius);
        for (name, l) in self.sanitized.iter().zip(&self.links) {
            for (field, value) in fields(l) {
                out.insert(format!("{field}_{name}"), value);
            }
        }
        out
    }

    /// Overrides parameters by field name; an unknown name or a non-finite value is an error naming the key.
    pub fn apply(&mut self, overrides: &BTreeMap<String, f64>) -> Result<(), Error> {
        for (key, &value) in overrides {
            if !value.is_finite() {
                return Err(Error::Parameter {
                    name: key.clone(),
                    problem: format!("value {value} is not finite"),
                });
            }
            if key == "r" {
                self.wheel_radius = value;
                continue;
            }
            let target = key.split_once('_').and_then(|(field, link)| {
                let index = self.sanitized.iter().position(|s| s == link)?;
                Some((field, index))
            });
            let Some((field, index)) = target else {
                return Err(Error::Parameter {
                    name: key.clone(),
                    problem: "no such parameter (expected r or <m|cx|..|izz>_<link>)".to_owned(),
                });
            };
            let l = &mut self.links[index];
            match field {
                "m" => l.mass = value,
                "cx" => l.com.x = value,
                "cy" => l.com.y = value,
                "cz" => l.com.z = value,
                "ixx" => l.inertia[(0, 0)] = value,
                "iyy" => l.inertia[(1, 1)] = value,
                "izz" => l.inertia[(2, 2)] = value,
                "ixy" => set_sym(&mut l.inertia, 0, 1, value),
                "ixz" => set_sym(&mut l.inertia, 0, 2, value),
                "iyz" => set_sym(&mut l.inertia, 1, 2, value),
                _ => {
                    return Err(Error::Parameter {
                        name: key.clone(),
                        problem: format!("unknown field '{field}'"),
                    });
                }
            }
        }
        Ok(())
    }
}

/// Writes an off-diagonal inertia product on both sides so the tensor stays symmetric.
fn set_sym(m: &mut Matrix3<f64>, i: usize, j: usize, value: f64) {
    m[(i, j)] = value;
    m[(j, i)] = value;
}

/// The ten field prefixes of one link with their values.
fn fields(l: &Inertial) -> [(&'static str, f64); 10] {
    let i = &l.inertia;
    [
        ("m", l.mass),
        ("cx", l.com.x),
        ("cy", l.com.y),
        ("cz", l.com.z),
        ("ixx", i[(0, 0)]),
        ("ixy", i[(0, 1)]),
        ("ixz", i[(0, 2)]),
        ("iyy", i[(1, 1)]),
        ("iyz", i[(1, 2)]),
        ("izz", i[(2, 2)]),
    ]
}
