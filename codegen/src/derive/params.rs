//! Inertial parameters as named symbols (`p.<field>`) or baked-in numbers.
//!
//! In symbolic mode every lumped body's mass, centre of mass (3) and inertia
//! tensor (6 independent entries) and the wheel radius become symbols whose
//! defaults are the description's values; in numeric mode they are constants
//! and the canonicalising constructors fold them away.

use super::Param;
use crate::description::{ParamMode, Robot};
use crate::expr::{Arena, Id, Matrix};

/// The inertial parameters of one lumped body as expressions.
#[derive(Clone, Debug)]
pub struct BodyParams {
    /// Mass, kg.
    pub mass: Id,
    /// Centre of mass in the link frame, m.
    pub com: [Id; 3],
    /// Inertia about the centre of mass in link-frame axes (3 x 3, symmetric), kg m^2.
    pub inertia: Matrix,
}

impl BodyParams {
    /// Whether the mass is exactly zero.
    pub fn is_massless(&self, a: &Arena) -> bool {
        a.as_num(self.mass) == Some(0.0)
    }

    /// Whether the body carries neither mass nor inertia (it contributes nothing to M, C or G).
    pub fn is_void(&self, a: &Arena) -> bool {
        self.is_massless(a) && self.inertia.data.iter().all(|&x| a.as_num(x) == Some(0.0))
    }
}

/// Every body's parameters plus the wheel radius, and the `Param` list of symbolic mode.
#[derive(Clone, Debug)]
pub struct ParamSet {
    /// One entry per link, in [`Robot::links`] order.
    pub bodies: Vec<BodyParams>,
    /// Wheel radius r, m.
    pub wheel_radius: Id,
    /// Symbols and defaults (empty in numeric mode).
    pub params: Vec<Param>,
}

/// The Rust-identifier form of a link name: non-alphanumerics become `_`, lowercase.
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

/// Builds the parameter expressions of `robot` in `arena`.
pub fn build(arena: &mut Arena, robot: &Robot) -> ParamSet {
    let symbolic = robot.parameters == ParamMode::Symbolic;
    let mut params = Vec::new();
    let mut value = |arena: &mut Arena, field: String, default: f64, doc: String| -> Id {
        if symbolic {
            let symbol = arena.sym(&format!("p.{field}"));
            params.push(Param {
                field,
                symbol,
                default,
                doc,
            });
            symbol
        } else {
            arena.num(default)
        }
    };
    let mut bodies = Vec::with_capacity(robot.links.len());
    for link in &robot.links {
        let s = sanitize(&link.name);
        let mass = value(
            arena,
            format!("m_{s}"),
            link.mass,
            format!("mass of link `{}`, kg", link.name),
        );
        let mut com = [mass; 3];
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            com[k] = value(
                arena,
                format!("c{axis}_{s}"),
                link.com[k],
                format!(
                    "centre of mass of link `{}` along its frame's {axis} axis, m",
                    link.name
                ),
            );
        }
        let mut inertia = Matrix::zeros(arena, 3, 3);
        let names = ["x", "y", "z"];
        for i in 0..3 {
            for j in i..3 {
                let (a, b) = (names[i], names[j]);
                let v = value(
                    arena,
                    format!("i{a}{b}_{s}"),
                    link.inertia[(i, j)],
                    format!(
                        "inertia I{a}{b} of link `{}` about its centre of mass, link axes, kg m^2",
                        link.name
                    ),
                );
                inertia.set(i, j, v);
                inertia.set(j, i, v);
            }
        }
        bodies.push(BodyParams { mass, com, inertia });
    }
    let wheel_radius = value(
        arena,
        "r".to_owned(),
        robot.wheel_radius,
        "wheel radius, m".to_owned(),
    );
    ParamSet {
        bodies,
        wheel_radius,
        params,
    }
}
