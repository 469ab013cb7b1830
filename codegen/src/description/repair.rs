//! What real URDFs need before they can be modelled, each change reported in one line:
//! the YAML's inertial overrides and locked joints, mimic joints following a locked leader,
//! and the projection of negligible, physically inconsistent inertias.
//!
//! Every change is pushed onto the warnings (so `cargo xtask codegen` prints it once and the
//! summary lists it); inconsistencies too large to be rounding stay errors that say how to fix
//! them from the YAML, so a vendor's file never has to be edited.

use super::lump::raw_body;
use super::raw::{RawKind, RawTree, inertia_matrix, rpy_matrix};
use super::yaml::{Common, LinkOverride};
use crate::Error;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use std::path::Path;

/// Largest change of a principal moment, relative to the robot's inertia scale (the largest
/// principal moment of any link), that counts as negligible: below it an inconsistent inertia
/// is a rounding artefact and is projected; above it the description must be corrected.
pub(crate) const INERTIA_REPAIR_TOL: f64 = 1e-6;

fn unknown(yaml: &Path, key: &str, what: &str, name: &str, tree: &RawTree) -> Error {
    let problem = format!("unknown {what} '{name}' (not in {})", tree.file.display());
    Error::invalid(yaml, key, problem)
}

/// Applies `links: {<link>: {mass, com, inertia}}` (URDF route): each given value replaces the
/// URDF's, after the same checks (finite numbers, non-negative mass).
pub(crate) fn overrides(
    yaml: &Path,
    tree: &mut RawTree,
    common: &Common,
    warnings: &mut Vec<String>,
) -> Result<(), Error> {
    for (name, o) in &common.overrides {
        let key = format!("links.{name}");
        let Some(l) = tree.links.iter_mut().find(|l| &l.name == name) else {
            return Err(unknown(yaml, &key, "link", name, tree));
        };
        let fields = checked_fields(yaml, &key, o)?;
        if fields.is_empty() {
            return Err(Error::invalid(
                yaml,
                &key,
                "overrides nothing (give mass, com or inertia)",
            ));
        }
        if let Some(m) = o.mass {
            l.mass = m;
        }
        if let Some(c) = &o.com {
            l.com_xyz = c.xyz.unwrap_or(l.com_xyz);
            l.com_rpy = c.rpy.unwrap_or(l.com_rpy);
        }
        if let Some(i) = &o.inertia {
            for (dst, src) in l.inertia.iter_mut().zip(i.entries()) {
                *dst = src.unwrap_or(*dst);
            }
        }
        warnings.push(format!(
            "{}: {} replaced by the YAML's {key}",
            l.element,
            fields.join(", ")
        ));
        l.element = format!("{} (overridden by {key})", l.element);
    }
    Ok(())
}

/// The names of the overridden fields, after checking each value is finite (and the mass >= 0).
fn checked_fields(yaml: &Path, key: &str, o: &LinkOverride) -> Result<Vec<String>, Error> {
    let mut given: Vec<(String, f64)> = Vec::new();
    if let Some(m) = o.mass {
        given.push(("mass".into(), m));
    }
    if let Some(c) = &o.com {
        for (what, v) in [("xyz", c.xyz), ("rpy", c.rpy)] {
            if let Some(v) = v {
                given.extend(v.iter().map(|&x| (format!("com.{what}"), x)));
            }
        }
    }
    if let Some(i) = &o.inertia {
        let names = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
        for (n, v) in names.iter().zip(i.entries()) {
            given.extend(v.map(|x| (format!("inertia.{n}"), x)));
        }
    }
    let mut fields: Vec<String> = Vec::new();
    for (field, v) in given {
        if !v.is_finite() {
            let problem = format!("must be a finite number, found {v}");
            return Err(Error::invalid(yaml, format!("{key}.{field}"), problem));
        }
        if field == "mass" && v < 0.0 {
            let problem = format!("negative mass {v}");
            return Err(Error::invalid(yaml, format!("{key}.mass"), problem));
        }
        if !fields.contains(&field) {
            fields.push(field);
        }
    }
    Ok(fields)
}

/// Applies `locked: {<joint>: position}`: each joint becomes fixed at its position (default 0),
/// which must lie within its limits; wheels cannot be locked. A mimic joint whose leader is
/// locked is locked where the coupling puts it; any other mimic joint is an error.
pub(crate) fn locks(
    yaml: &Path,
    tree: &mut RawTree,
    common: &Common,
    warnings: &mut Vec<String>,
) -> Result<(), Error> {
    let wheels = [&common.base.right_wheel, &common.base.left_wheel];
    for (name, position) in &common.locked {
        let key = format!("locked.{name}");
        let Some(k) = tree.joints.iter().position(|j| &j.name == name) else {
            return Err(unknown(yaml, &key, "joint", name, tree));
        };
        if wheels.contains(&name) {
            let problem = format!(
                "'{name}' is a driven wheel (base.right_wheel / base.left_wheel) and cannot be locked"
            );
            return Err(Error::invalid(yaml, &key, problem));
        }
        let p = position.unwrap_or(0.0);
        lock(yaml, tree, k, &key, p, warnings)?;
    }
    // A mimic chain may list followers before leaders: sweep until nothing changes.
    loop {
        let next = tree.joints.iter().enumerate().find_map(|(k, j)| {
            let m = j.mimic.as_ref()?;
            if j.locked.is_some() {
                return None;
            }
            let leader = tree.joints.iter().find(|l| l.name == m.joint);
            let at = match leader {
                Some(l) if l.kind == RawKind::Fixed => l.locked.map_or(0.0, |(_, p)| p),
                _ => return None,
            };
            Some((k, m.multiplier * at + m.offset))
        });
        let Some((k, p)) = next else { break };
        let element = tree.joints[k].element.clone();
        lock(yaml, tree, k, &element, p, warnings)?;
    }
    for j in tree.joints.iter().filter(|j| j.locked.is_none()) {
        let Some(m) = &j.mimic else { continue };
        let problem = if tree.joints.iter().any(|l| l.name == m.joint) {
            format!(
                "mimics '{0}', which moves: mimic joints are not coordinates of the model; lock '{0}' in the YAML \
                 (locked: {{{0}: position}}) and this joint follows at {1} * position + {2}, or lock this joint itself",
                m.joint, m.multiplier, m.offset
            )
        } else {
            format!("mimics the unknown joint '{}'", m.joint)
        };
        return Err(Error::invalid(&tree.file, &j.element, problem));
    }
    Ok(())
}

/// Fixes joint `k` at position `p` (rad or m), recording the lock among the warnings.
fn lock(
    yaml: &Path,
    tree: &mut RawTree,
    k: usize,
    key: &str,
    p: f64,
    warnings: &mut Vec<String>,
) -> Result<(), Error> {
    let j = &tree.joints[k];
    // Locks from the YAML are reported against its key, mimic locks against the URDF joint.
    let file = if key.starts_with("locked.") {
        yaml.to_path_buf()
    } else {
        tree.file.clone()
    };
    let bad = |problem: String| Error::invalid(&file, key, problem);
    if !p.is_finite() {
        return Err(bad(format!("lock position must be finite, found {p}")));
    }
    match j.kind {
        RawKind::Fixed => {
            return Err(bad(format!("'{}' is already a fixed joint", j.name)));
        }
        RawKind::Floating | RawKind::Planar | RawKind::Spherical => {
            return Err(bad(format!(
                "'{}' is a {} joint, which cannot be locked at one position",
                j.name,
                j.kind.as_str()
            )));
        }
        RawKind::Revolute | RawKind::Continuous | RawKind::Prismatic => {}
    }
    if Vector3::from(j.axis).norm() == 0.0 {
        return Err(Error::invalid(&tree.file, &j.element, "joint axis is zero"));
    }
    if let Some(l) = j.limit
        && j.kind != RawKind::Continuous
        && !(l.lower <= p && p <= l.upper)
    {
        return Err(bad(format!(
            "lock position {p} is outside the limits [{}, {}] of joint '{}'",
            l.lower, l.upper, j.name
        )));
    }
    let unit = if j.kind == RawKind::Prismatic {
        "m"
    } else {
        "rad"
    };
    let why = if key.starts_with("locked.") {
        format!("by {key}")
    } else {
        let m = j.mimic.as_ref().map_or("", |m| m.joint.as_str());
        format!("as a mimic of locked '{m}'")
    };
    warnings.push(format!(
        "{}: locked at {p} {unit} {why} (a fixed joint; link '{}' is lumped into '{}')",
        j.element, j.child, j.parent
    ));
    let j = &mut tree.joints[k];
    j.locked = Some((j.kind, p));
    j.kind = RawKind::Fixed;
    Ok(())
}

/// Largest distance (rad) of a joint origin's rpy angle from a multiple of pi/2 that is taken for
/// a rounded quarter turn ("1.5708", "3.1416") and snapped onto it. Exact quarter turns keep the
/// symbolic model sparse (cos = 0 exactly); 1e-4 rad still rejects coarse roundings like "1.57".
pub(crate) const RPY_SNAP_TOL: f64 = 1e-4;

/// Snaps rounded quarter turns (see [`RPY_SNAP_TOL`]) in joint origins and inertial frames,
/// one warning per element.
pub(crate) fn rounded_rpy(tree: &mut RawTree, warnings: &mut Vec<String>) {
    let frames = tree
        .joints
        .iter_mut()
        .map(|j| (&j.element, &mut j.rpy, "rpy"))
        .chain(
            tree.links
                .iter_mut()
                .map(|l| (&l.element, &mut l.com_rpy, "inertial rpy")),
        );
    for (element, rpy, what) in frames {
        let written = *rpy;
        if let Some(change) = snap_quarter_turns(rpy) {
            warnings.push(format!(
                "{element}: {what} ({} {} {}) taken for rounded quarter turns and snapped to multiples of pi/2 (largest change {change:e} rad)",
                written[0], written[1], written[2]
            ));
        }
    }
}

/// Replaces each angle within [`RPY_SNAP_TOL`] of a multiple of pi/2 by that multiple; returns
/// the largest change, or None when nothing moved by more than f64 rounding (1e-12 rad).
fn snap_quarter_turns(rpy: &mut [f64; 3]) -> Option<f64> {
    let quarter = std::f64::consts::FRAC_PI_2;
    let snapped = rpy.map(|a| {
        let k = (a / quarter).round();
        if (a - k * quarter).abs() <= RPY_SNAP_TOL {
            k * quarter
        } else {
            a
        }
    });
    let change = (0..3)
        .map(|k| (snapped[k] - rpy[k]).abs())
        .fold(0.0, f64::max);
    if change > 1e-12 {
        *rpy = snapped;
        Some(change)
    } else {
        None
    }
}

/// The largest principal moment of an inertia (kg m^2).
pub(crate) fn largest_moment(i: &Matrix3<f64>) -> f64 {
    eigen(i).0[2]
}

/// Eigenvalues (ascending) and eigenvectors (columns, same order) of a symmetric 3 x 3 matrix.
fn eigen(i: &Matrix3<f64>) -> ([f64; 3], Matrix3<f64>) {
    let e = SymmetricEigen::new(*i);
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
    let vals = idx.map(|k| e.eigenvalues[k]);
    let vecs = Matrix3::from_columns(&idx.map(|k| e.eigenvectors.column(k).into_owned()));
    (vals, vecs)
}

/// The nearest physically consistent principal moments: negative moments clipped to 0, then,
/// if I1 + I2 < I3, the Euclidean projection onto I1 + I2 = I3 (each moment moved by v / 3,
/// v = I3 - I1 - I2), which keeps all three non-negative.
pub(crate) fn consistent_moments(m: [f64; 3]) -> [f64; 3] {
    let mut c = m.map(|x| x.max(0.0));
    let v = c[2] - c[0] - c[1];
    if v > 0.0 {
        c = [c[0] + v / 3.0, c[1] + v / 3.0, c[2] - v / 3.0];
    }
    c
}

/// The inertia policy. A link's inertia is inconsistent when it is not positive semidefinite or
/// its principal moments violate I1 + I2 >= I3 (beyond rounding, 1e-12 of the link's scale).
/// When the projection onto [`consistent_moments`] moves no moment by more than
/// [`INERTIA_REPAIR_TOL`] times the robot's inertia scale, it is applied with a warning;
/// otherwise the inconsistency (either kind: no rigid body has such moments) is an error that
/// prints the nearest consistent inertia and the YAML override that puts it in place.
pub(crate) fn inertias(
    tree: &mut RawTree,
    urdf_route: bool,
    warnings: &mut Vec<String>,
) -> Result<(), Error> {
    let scale = tree
        .links
        .iter()
        .map(|l| eigen(&inertia_matrix(l.inertia)).0[2].abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    for k in 0..tree.links.len() {
        // Principal moments in the link frame (as the lumped model sees them).
        let i = raw_body(tree, k).inertia;
        let l = &mut tree.links[k];
        let own = l.inertia.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let (m, v) = eigen(&i);
        let not_psd = m[0] < -1e-12 * own;
        let triangle = m[0] + m[1] < m[2] * (1.0 - 1e-9);
        if !not_psd && !triangle {
            continue;
        }
        let c = consistent_moments(m);
        let change = (0..3).map(|k| (c[k] - m[k]).abs()).fold(0.0, f64::max);
        let relative = change / scale;
        if relative <= INERTIA_REPAIR_TOL {
            // Back into the inertial frame the raw entries are written in: I' = R^T I R.
            let r = rpy_matrix(l.com_rpy);
            let fixed =
                r.transpose() * v * Matrix3::from_diagonal(&Vector3::from(c)) * v.transpose() * r;
            let fixed = (fixed + fixed.transpose()) * 0.5;
            l.inertia = [
                fixed[(0, 0)],
                fixed[(0, 1)],
                fixed[(0, 2)],
                fixed[(1, 1)],
                fixed[(1, 2)],
                fixed[(2, 2)],
            ];
            warnings.push(format!(
                "{}: inertia {} (principal moments {:.4e}, {:.4e}, {:.4e} kg m^2) projected onto the nearest consistent one \
                 ({:.4e}, {:.4e}, {:.4e} kg m^2): change {change:.2e} kg m^2, {relative:.1e} of the robot's largest moment {scale:.3e}",
                l.element,
                if not_psd { "not positive semidefinite" } else { "violating the triangle inequality" },
                m[0], m[1], m[2], c[0], c[1], c[2]
            ));
        } else {
            let r = rpy_matrix(l.com_rpy);
            let fixed =
                r.transpose() * v * Matrix3::from_diagonal(&Vector3::from(c)) * v.transpose() * r;
            let hint = if urdf_route {
                format!(
                    "correct it in the YAML without editing the URDF: links: {{{}: {{inertia: {{ixx: .., ixy: .., ixz: .., iyy: .., iyz: .., izz: ..}}}}}}",
                    l.name
                )
            } else {
                "correct the link's inertia".to_owned()
            };
            let what = if not_psd {
                format!(
                    "inertia is not positive semidefinite (eigenvalues {:.4e}, {:.4e}, {:.4e} kg m^2)",
                    m[0], m[1], m[2]
                )
            } else {
                format!(
                    "principal moments {:.6e}, {:.6e}, {:.6e} kg m^2 violate the triangle inequality I1 + I2 >= I3",
                    m[0], m[1], m[2]
                )
            };
            let problem = format!(
                "{what}; the nearest consistent inertia \
                 (ixx {:.6e}, ixy {:.6e}, ixz {:.6e}, iyy {:.6e}, iyz {:.6e}, izz {:.6e}) changes it by {change:.3e} kg m^2, {relative:.1e} of the \
                 robot's largest moment, more than the {INERTIA_REPAIR_TOL:e} the loader repairs on its own: {hint}",
                fixed[(0, 0)],
                fixed[(0, 1)],
                fixed[(0, 2)],
                fixed[(1, 1)],
                fixed[(1, 2)],
                fixed[(2, 2)],
            );
            return Err(Error::invalid(&tree.file, &l.element, problem));
        }
    }
    Ok(())
}
