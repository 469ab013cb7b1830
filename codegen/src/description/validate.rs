//! Checks on the raw tree and on the lumped wheels: errors for what cannot be modelled,
//! warnings (with the numbers) for what is physically suspicious.

use super::raw::{RawKind, RawTree};
use super::{Joint, Link};
use crate::Error;
use nalgebra::Vector3;
use std::collections::BTreeMap;
use std::path::Path;

/// Absolute tolerance for geometric checks on unit vectors (directions built from rpy
/// rotations carry rounding of order 1e-16, far below this).
pub(crate) const GEOMETRY_TOL: f64 = 1e-9;

const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "static", "struct", "super", "trait", "true", "try", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield",
];

/// The model name becomes a module and a file name: lowercase snake_case, not a keyword.
pub(crate) fn module_name(yaml: &Path, name: &str) -> Result<(), Error> {
    let mut chars = name.chars();
    let first_ok = chars.next().is_some_and(|c| c.is_ascii_lowercase());
    let rest_ok = chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    if !first_ok || !rest_ok {
        let problem = format!("'{name}' is not a lowercase Rust identifier ([a-z][a-z0-9_]*)");
        return Err(Error::invalid(yaml, "name", problem));
    }
    if KEYWORDS.contains(&name) {
        return Err(Error::invalid(
            yaml,
            "name",
            format!("'{name}' is a Rust keyword"),
        ));
    }
    Ok(())
}

fn finite(tree: &RawTree, element: &str, what: &str, values: &[f64]) -> Result<(), Error> {
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        let problem = format!("{what} holds a non-finite number ({v})");
        return Err(Error::invalid(&tree.file, element, problem));
    }
    Ok(())
}

/// Per-link and per-joint checks before the tree is built (the inertia policy follows in
/// `repair::inertias`, once overrides and locks are applied).
pub(crate) fn raw(tree: &RawTree) -> Result<(), Error> {
    let bad = |element: &str, problem: String| Error::invalid(&tree.file, element, problem);
    let mut seen = BTreeMap::new();
    for l in &tree.links {
        if let Some(first) = seen.insert(l.name.as_str(), l.element.as_str()) {
            return Err(bad(
                &l.element,
                format!("duplicate link name (also {first})"),
            ));
        }
    }
    let mut seen = BTreeMap::new();
    for j in &tree.joints {
        if let Some(first) = seen.insert(j.name.as_str(), j.element.as_str()) {
            return Err(bad(
                &j.element,
                format!("duplicate joint name (also {first})"),
            ));
        }
    }
    for l in &tree.links {
        finite(tree, &l.element, "mass", &[l.mass])?;
        finite(tree, &l.element, "centre of mass xyz", &l.com_xyz)?;
        finite(tree, &l.element, "inertial rpy", &l.com_rpy)?;
        finite(tree, &l.element, "inertia", &l.inertia)?;
        if l.mass < 0.0 {
            return Err(bad(&l.element, format!("negative mass {}", l.mass)));
        }
        let scale = l.inertia.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        if l.mass == 0.0 && scale > 0.0 {
            return Err(bad(&l.element, "zero mass but nonzero inertia".into()));
        }
        if let Some(r) = l.collision_radius {
            finite(tree, &l.element, "collision radius", &[r])?;
        }
    }
    for j in &tree.joints {
        finite(tree, &j.element, "origin xyz", &j.xyz)?;
        finite(tree, &j.element, "origin rpy", &j.rpy)?;
        finite(tree, &j.element, "axis", &j.axis)?;
        if let Some(l) = j.limit
            && [l.lower, l.upper, l.effort, l.velocity]
                .iter()
                .any(|v| v.is_nan())
        {
            return Err(bad(&j.element, "limit holds NaN".into()));
        }
        match j.kind {
            RawKind::Floating | RawKind::Planar | RawKind::Spherical => {
                let problem = format!(
                    "{} joints are not supported: the base pose comes from base.link, arm joints must be revolute, continuous or prismatic",
                    j.kind.as_str()
                );
                return Err(bad(&j.element, problem));
            }
            RawKind::Fixed => {}
            RawKind::Revolute | RawKind::Continuous | RawKind::Prismatic => {
                if Vector3::from(j.axis).norm() == 0.0 {
                    return Err(bad(&j.element, "joint axis is zero".into()));
                }
            }
        }
    }
    Ok(())
}

/// The wheel's spin axis in the base frame: R_origin a (unit).
pub(crate) fn axis_in_base(j: &Joint) -> Vector3<f64> {
    j.origin_rotation * j.axis
}

/// Axisymmetry of a wheel about its spin axis `a` (unit, wheel frame): the centre-of-mass
/// offset |c - (c.a) a| (m) and the inertia asymmetry max(|I_uu - I_ww|, |I_uw|, |I_ua|, |I_wa|)
/// (kg m^2) for an orthonormal (u, w) perpendicular to a.
pub(crate) fn wheel_asymmetry(link: &Link, a: &Vector3<f64>) -> (f64, f64) {
    let offset = (link.com - a * link.com.dot(a)).norm();
    let seed = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = (seed - a * seed.dot(a)).normalize();
    let w = a.cross(&u);
    let i = &link.inertia;
    let q = |x: &Vector3<f64>, y: &Vector3<f64>| x.dot(&(i * y));
    let asym = [q(&u, &u) - q(&w, &w), q(&u, &w), q(&u, a), q(&w, a)]
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    (offset, asym)
}
