//! Resolving the YAML's names against the lumped tree: base, wheels, radius and arm coordinates.

use super::lump::Lumped;
use super::raw::{RawKind, RawTree};
use super::validate::{GEOMETRY_TOL, axis_in_base, wheel_asymmetry};
use super::yaml::Common;
use crate::Error;
use nalgebra::{Matrix3, Vector3};
use std::collections::BTreeSet;
use std::path::Path;

/// The resolved wheel and arm indices (into the lumped joints) and the wheel radius.
#[derive(Debug)]
pub(crate) struct Resolved {
    pub right_wheel: usize,
    pub left_wheel: usize,
    pub wheel_radius: f64,
    pub arm_joints: Vec<usize>,
    pub warnings: Vec<String>,
}

/// The raw index of the link named by `key` in the YAML.
pub(crate) fn find_link(
    yaml: &Path,
    tree: &RawTree,
    key: &str,
    name: &str,
) -> Result<usize, Error> {
    tree.links
        .iter()
        .position(|l| l.name == name)
        .ok_or_else(|| {
            let problem = format!("unknown link '{name}' (not in {})", tree.file.display());
            Error::invalid(yaml, key, problem)
        })
}

fn find_joint(yaml: &Path, tree: &RawTree, key: &str, name: &str) -> Result<usize, Error> {
    tree.joints
        .iter()
        .position(|j| j.name == name)
        .ok_or_else(|| {
            let problem = format!("unknown joint '{name}' (not in {})", tree.file.display());
            Error::invalid(yaml, key, problem)
        })
}

/// Resolves one wheel joint: revolute or continuous, a child of the base, carrying no joints.
fn wheel(
    yaml: &Path,
    tree: &RawTree,
    lumped: &Lumped,
    key: &str,
    name: &str,
) -> Result<usize, Error> {
    let raw = find_joint(yaml, tree, key, name)?;
    let j = &tree.joints[raw];
    let bad = |problem: String| {
        Error::invalid(
            &tree.file,
            &j.element,
            format!("{problem} (named by {key})"),
        )
    };
    if !matches!(j.kind, RawKind::Revolute | RawKind::Continuous) {
        return Err(bad(format!(
            "wheel joint is {}, expected revolute or continuous",
            j.kind.as_str()
        )));
    }
    // Every movable joint survives lumping; the error only guards that invariant.
    let Some(idx) = lumped.raw_joint.iter().position(|&r| r == raw) else {
        return Err(bad("wheel joint is not part of the tree".to_owned()));
    };
    let joint = &lumped.joints[idx];
    if joint.parent != 0 {
        return Err(bad(format!(
            "wheel joint is not attached to the base link '{}' (its parent is '{}')",
            lumped.links[0].name, lumped.links[joint.parent].name
        )));
    }
    if let Some(sub) = lumped.joints.iter().find(|s| s.parent == joint.child) {
        let link = &lumped.links[joint.child].name;
        return Err(bad(format!(
            "wheel link '{link}' carries the movable joint '{}'",
            sub.name
        )));
    }
    Ok(idx)
}

/// Largest misalignment (sine of the angle) of a wheel axis from the base's +-y that is taken
/// for rounding, e.g. `rpy="1.5708 0 0"` for pi/2 (3.7e-6), and snapped with a warning.
const AXIS_SNAP_TOL: f64 = 1e-3;

/// Checks the axle: both spin axes horizontal, parallel and along the base y axis (within
/// [`AXIS_SNAP_TOL`], then snapped exactly onto +-y with a warning), the wheel centres on that
/// line, the right wheel on the -y side. Errors name the URDF (or inline) joint.
fn axle(
    tree: &RawTree,
    lumped: &mut Lumped,
    right: usize,
    left: usize,
    warnings: &mut Vec<String>,
) -> Result<(), Error> {
    let element = |w: usize| tree.joints[lumped.raw_joint[w]].element.clone();
    let bad = |w: usize, problem: String| Error::invalid(&tree.file, element(w), problem);
    let (ar, al) = (
        axis_in_base(&lumped.joints[right]),
        axis_in_base(&lumped.joints[left]),
    );
    let right_name = lumped.joints[right].name.clone();
    for (w, a) in [(right, ar), (left, al)] {
        if a.z.abs() > AXIS_SNAP_TOL {
            let problem = format!(
                "wheel axis is not horizontal in the base frame (axis {:.6} {:.6} {:.6})",
                a.x, a.y, a.z
            );
            return Err(bad(w, problem));
        }
    }
    if ar.cross(&al).norm() > AXIS_SNAP_TOL {
        let problem = format!(
            "wheel axes are not parallel in the base frame (this wheel: {:.6} {:.6} {:.6}, '{right_name}': {:.6} {:.6} {:.6})",
            al.x, al.y, al.z, ar.x, ar.y, ar.z
        );
        return Err(bad(left, problem));
    }
    if ar.x.abs() > AXIS_SNAP_TOL {
        let problem = format!(
            "wheel axes are not along the base y axis (axis {:.6} {:.6} {:.6}): base x must be the driving direction",
            ar.x, ar.y, ar.z
        );
        return Err(bad(right, problem));
    }
    for (w, a) in [(right, ar), (left, al)] {
        let target = Vector3::new(0.0, a.y.signum(), 0.0);
        let off = a.cross(&target).norm();
        if off > GEOMETRY_TOL {
            // The smallest rotation taking a onto t, by Rodrigues without trigonometry (accurate
            // for tiny angles): R = 1 + [v]x + [v]x^2 / (1 + c), v = a x t, c = a . t.
            let v = a.cross(&target);
            let vx = v.cross_matrix();
            let fix = Matrix3::identity() + vx + vx * vx / (1.0 + a.dot(&target));
            let j = &mut lumped.joints[w];
            j.origin_rotation = fix * j.origin_rotation;
            warnings.push(format!(
                "{}: wheel axis ({:.9} {:.9} {:.9}) is {off:e} rad off the base's {}y axis (rounded rpy?); snapped onto it",
                element(w),
                a.x,
                a.y,
                a.z,
                if target.y > 0.0 { "+" } else { "-" },
            ));
        }
    }
    let (tr, tl) = (
        lumped.joints[right].origin_translation,
        lumped.joints[left].origin_translation,
    );
    let span = tl - tr;
    if span.norm() <= GEOMETRY_TOL {
        return Err(bad(
            left,
            format!("sits at the same point as wheel joint '{right_name}'"),
        ));
    }
    if span.x.hypot(span.z) > GEOMETRY_TOL * (1.0 + span.norm()) {
        let problem = format!(
            "wheel centres are not on one axle line along base y (this minus '{right_name}': {:.6} {:.6} {:.6})",
            span.x, span.y, span.z
        );
        return Err(bad(left, problem));
    }
    if span.y < 0.0 {
        let problem = format!(
            "right wheel is on the +y (left) side of left wheel '{}'; swap base.right_wheel and base.left_wheel",
            lumped.joints[left].name
        );
        return Err(bad(right, problem));
    }
    Ok(())
}

/// The wheel radius: YAML, else the right (then left) wheel link's collision cylinder.
fn radius(
    yaml: &Path,
    tree: &RawTree,
    lumped: &Lumped,
    common: &Common,
    wheels: [usize; 2],
) -> Result<f64, Error> {
    if let Some(r) = common.base.wheel_radius {
        if !(r.is_finite() && r > 0.0) {
            return Err(Error::invalid(
                yaml,
                "base.wheel_radius",
                format!("must be a positive finite number, found {r}"),
            ));
        }
        return Ok(r);
    }
    let of = |w: usize| {
        let cluster = lumped.joints[w].child;
        (0..tree.links.len())
            .filter(|&i| lumped.cluster_of[i] == cluster)
            .find_map(|i| tree.links[i].collision_radius)
    };
    let names = wheels.map(|w| lumped.links[lumped.joints[w].child].name.clone());
    match (of(wheels[0]), of(wheels[1])) {
        (Some(a), Some(b)) if (a - b).abs() > GEOMETRY_TOL => Err(Error::invalid(
            &tree.file,
            format!("link '{}'", names[1]),
            format!(
                "collision radius {b} differs from right wheel link '{}' radius {a}; set base.wheel_radius",
                names[0]
            ),
        )),
        (Some(r), _) | (None, Some(r)) if r > 0.0 => Ok(r),
        (Some(r), _) | (None, Some(r)) => Err(Error::invalid(
            &tree.file,
            format!("link '{}'", names[0]),
            format!("collision radius {r} is not positive"),
        )),
        (None, None) => Err(Error::invalid(
            yaml,
            "base.wheel_radius",
            format!(
                "not given, and wheel links '{}' and '{}' have no collision cylinder",
                names[0], names[1]
            ),
        )),
    }
}

/// Arm coordinates: the YAML order if given (every movable non-wheel joint exactly once), else file order.
fn arm(
    yaml: &Path,
    tree: &RawTree,
    lumped: &Lumped,
    common: &Common,
    wheels: [usize; 2],
) -> Result<Vec<usize>, Error> {
    let wheel_raw = wheels.map(|w| lumped.raw_joint[w]);
    let lumped_of = |raw: usize| lumped.raw_joint.iter().position(|&r| r == raw);
    let movable: Vec<usize> = (0..tree.joints.len())
        .filter(|&r| tree.joints[r].kind != RawKind::Fixed && !wheel_raw.contains(&r))
        .collect();
    let Some(order) = &common.order else {
        return Ok(movable.iter().filter_map(|&r| lumped_of(r)).collect());
    };
    let mut listed = BTreeSet::new();
    let mut arm = Vec::with_capacity(order.len());
    for (k, name) in order.iter().enumerate() {
        let key = format!("joints[{k}]");
        let raw = find_joint(yaml, tree, &key, name)?;
        if wheel_raw.contains(&raw) {
            return Err(Error::invalid(
                yaml,
                &key,
                format!("'{name}' is a wheel joint, not an arm coordinate"),
            ));
        }
        if tree.joints[raw].locked.is_some() {
            return Err(Error::invalid(
                yaml,
                &key,
                format!("'{name}' is locked (locked:), not an arm coordinate"),
            ));
        }
        if tree.joints[raw].kind == RawKind::Fixed {
            return Err(Error::invalid(
                yaml,
                &key,
                format!("'{name}' is a fixed joint, not an arm coordinate"),
            ));
        }
        if !listed.insert(raw) {
            return Err(Error::invalid(
                yaml,
                &key,
                format!("'{name}' is listed twice"),
            ));
        }
        arm.extend(lumped_of(raw));
    }
    let missing: Vec<&str> = movable
        .iter()
        .filter(|r| !listed.contains(r))
        .map(|&r| tree.joints[r].name.as_str())
        .collect();
    if !missing.is_empty() {
        let s = if missing.len() == 1 { "" } else { "s" };
        let problem = format!(
            "movable joint{s} '{}' not listed (every movable non-wheel joint must be a coordinate \
             or be locked: add to the YAML locked: {{{}}})",
            missing.join("', '"),
            missing
                .iter()
                .map(|m| format!("{m}: 0"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        return Err(Error::invalid(yaml, "joints", problem));
    }
    Ok(arm)
}

/// Resolves wheels, radius and arm coordinates and collects the wheel warnings.
pub(crate) fn resolve(
    yaml: &Path,
    tree: &RawTree,
    lumped: &mut Lumped,
    common: &Common,
) -> Result<Resolved, Error> {
    let right = wheel(
        yaml,
        tree,
        lumped,
        "base.right_wheel",
        &common.base.right_wheel,
    )?;
    let left = wheel(
        yaml,
        tree,
        lumped,
        "base.left_wheel",
        &common.base.left_wheel,
    )?;
    if right == left {
        return Err(Error::invalid(
            yaml,
            "base.left_wheel",
            "names the same joint as base.right_wheel".to_owned(),
        ));
    }
    let mut warnings = Vec::new();
    axle(tree, lumped, right, left, &mut warnings)?;
    let wheel_radius = radius(yaml, tree, lumped, common, [right, left])?;
    let arm_joints = arm(yaml, tree, lumped, common, [right, left])?;
    for w in [right, left] {
        let element = tree.joints[lumped.raw_joint[w]].element.clone();
        symmetrize_wheel(&tree.file, &element, lumped, w, wheel_radius, &mut warnings)?;
    }
    Ok(Resolved {
        right_wheel: right,
        left_wheel: left,
        wheel_radius,
        arm_joints,
        warnings,
    })
}

/// Largest deviation from axisymmetry that counts as rounding: the centre of mass's distance
/// from the spin axis relative to the wheel radius, and the inertia asymmetry relative to the
/// wheel's largest principal moment. Below it the wheel is symmetrized with a warning.
pub(crate) const WHEEL_SYMMETRY_TOL: f64 = 1e-3;

/// Makes wheel `w` exactly axisymmetric about its spin axis a when it nearly is: centre of
/// mass projected onto the axis, c' = (c . a) a, and inertia I' = a a^T (a^T I a) + (1 - a a^T) beta
/// with beta = (tr I - a^T I a) / 2 the mean transverse moment (products with the axis dropped).
/// The reduced model assumes M independent of the wheel angles, which only an axisymmetric
/// wheel gives; a significant asymmetry is an error naming the wheel and the numbers.
fn symmetrize_wheel(
    file: &Path,
    element: &str,
    lumped: &mut Lumped,
    w: usize,
    radius: f64,
    warnings: &mut Vec<String>,
) -> Result<(), Error> {
    let a = lumped.joints[w].axis;
    let link = &mut lumped.links[lumped.joints[w].child];
    let (offset, asym) = wheel_asymmetry(link, &a);
    let moment = super::repair::largest_moment(&link.inertia).max(f64::MIN_POSITIVE);
    let (off_rel, asym_rel) = (offset / radius, asym / moment);
    if offset <= GEOMETRY_TOL * radius && asym <= GEOMETRY_TOL * moment {
        return Ok(());
    }
    let numbers = format!(
        "centre of mass {offset:.3e} m off the spin axis ({off_rel:.1e} of the radius), inertia asymmetry {asym:.3e} kg m^2 \
         ({asym_rel:.1e} of its largest moment)"
    );
    if off_rel > WHEEL_SYMMETRY_TOL || asym_rel > WHEEL_SYMMETRY_TOL {
        let problem = format!(
            "wheel link '{}' is not axisymmetric about its spin axis: {numbers}, more than the {WHEEL_SYMMETRY_TOL:e} \
             symmetrized silently; the reduced model assumes M independent of the wheel angle. Correct the wheel's \
             com and inertia in the YAML (links: {{{}: {{com: .., inertia: ..}}}})",
            link.name, link.name
        );
        return Err(Error::invalid(file, element, problem));
    }
    let spin = a.dot(&(link.inertia * a));
    let beta = (link.inertia.trace() - spin) / 2.0;
    let aat = a * a.transpose();
    link.inertia = aat * spin + (Matrix3::identity() - aat) * beta;
    link.com = a * link.com.dot(&a);
    warnings.push(format!(
        "{element}: wheel link '{}' symmetrized about its spin axis ({numbers}): centre of mass projected onto the axis, \
         transverse moments averaged to {beta:.6e} kg m^2, products with the axis dropped",
        link.name
    ));
    Ok(())
}
