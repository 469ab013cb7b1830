//! Tree building, re-rooting at the base link and lumping of fixed joints.
//!
//! Links joined by fixed joints form one rigid body (a cluster). Each cluster
//! becomes one [`Link`] expressed in the frame of its representative: the
//! cluster's top link, except for the root cluster, whose representative is
//! the base link (so fixed ancestors such as `base_footprint` are lumped into
//! the base through the inverse transform).

use super::raw::{RawKind, RawTree, inertia_matrix, rpy_matrix, vec3};
use super::{Joint, JointKind, Limit, Link};
use crate::Error;
use nalgebra::{Matrix3, Vector3};
use std::collections::{BTreeMap, BTreeSet, VecDeque};

/// A rigid transform: a point p in the child frame is `rot * p + trans` in the parent frame.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Pose {
    pub rot: Matrix3<f64>,
    pub trans: Vector3<f64>,
}

impl Pose {
    pub(crate) fn identity() -> Self {
        Self {
            rot: Matrix3::identity(),
            trans: Vector3::zeros(),
        }
    }
    /// URDF origin: translation `xyz`, rotation R = Rz(yaw) Ry(pitch) Rx(roll).
    pub(crate) fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self {
            rot: rpy_matrix(rpy),
            trans: vec3(xyz),
        }
    }
    /// self * other: first `other`, then `self` (T_ac = T_ab T_bc).
    pub(crate) fn then(&self, other: &Pose) -> Pose {
        Pose {
            rot: self.rot * other.rot,
            trans: self.rot * other.trans + self.trans,
        }
    }
    /// T^-1 = (R^T, -R^T p).
    pub(crate) fn inverse(&self) -> Pose {
        let rt = self.rot.transpose();
        Pose {
            rot: rt,
            trans: -(rt * self.trans),
        }
    }
}

/// One body's inertial data: mass m (kg), centre of mass c (m) and inertia about c (kg m^2), one frame.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Body {
    pub mass: f64,
    pub com: Vector3<f64>,
    pub inertia: Matrix3<f64>,
}

impl Body {
    /// The same body seen from a parent frame: c' = R c + p, I' = R I R^T.
    pub(crate) fn transformed(&self, t: &Pose) -> Body {
        Body {
            mass: self.mass,
            com: t.rot * self.com + t.trans,
            inertia: t.rot * self.inertia * t.rot.transpose(),
        }
    }
}

/// Combines bodies given in one frame by the parallel-axis theorem:
/// m = sum m_i, c = sum m_i c_i / m, I = sum (I_i + m_i (|d_i|^2 1 - d_i d_i^T)), d_i = c_i - c.
pub(crate) fn combine(bodies: &[Body]) -> Body {
    if let [only] = bodies {
        return *only;
    }
    let mass: f64 = bodies.iter().map(|b| b.mass).sum();
    let com = if mass > 0.0 {
        bodies
            .iter()
            .fold(Vector3::zeros(), |acc, b| acc + b.com * b.mass)
            / mass
    } else {
        Vector3::zeros()
    };
    let inertia = bodies.iter().fold(Matrix3::zeros(), |acc, b| {
        let d = b.com - com;
        acc + b.inertia + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * b.mass
    });
    Body { mass, com, inertia }
}

/// The lumped tree, plus what assembly needs to resolve YAML names.
#[derive(Debug)]
pub(crate) struct Lumped {
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    /// For each lumped joint, its index in the raw tree.
    pub raw_joint: Vec<usize>,
    /// Raw link index -> lumped link index (every member of a cluster maps to it).
    pub cluster_of: Vec<usize>,
}

fn err(tree: &RawTree, element: &str, problem: String) -> Error {
    Error::invalid(&tree.file, element, problem)
}

/// The raw tree's edges: each link's parent joint, each joint's (parent, child) links, the root.
struct Edges {
    parent_joint: Vec<Option<usize>>,
    ends: Vec<(usize, usize)>,
    root: usize,
}

/// Resolves joint ends to links and checks the result is one tree (one parent per link, one root).
fn edges(tree: &RawTree) -> Result<Edges, Error> {
    let link_index: BTreeMap<&str, usize> = tree
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let n = tree.links.len();
    // parent_joint[child link] = joint index; the tree allows one parent per link.
    let mut parent_joint: Vec<Option<usize>> = vec![None; n];
    let mut ends = Vec::with_capacity(tree.joints.len());
    for (ji, j) in tree.joints.iter().enumerate() {
        let find = |name: &str, role: &str| {
            link_index.get(name).copied().ok_or_else(|| {
                err(
                    tree,
                    &j.element,
                    format!("{role} link '{name}' is not defined"),
                )
            })
        };
        let (p, c) = (find(&j.parent, "parent")?, find(&j.child, "child")?);
        if p == c {
            return Err(err(
                tree,
                &j.element,
                format!("joins link '{}' to itself (a cycle)", j.parent),
            ));
        }
        if let Some(other) = parent_joint[c] {
            let problem = format!(
                "link '{}' is already the child of joint '{}' (a link has one parent; this closes a cycle)",
                j.child, tree.joints[other].name
            );
            return Err(err(tree, &j.element, problem));
        }
        parent_joint[c] = Some(ji);
        ends.push((p, c));
    }
    let roots: Vec<usize> = (0..n).filter(|&i| parent_joint[i].is_none()).collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(err(
                tree,
                "tree",
                "the joints form a cycle: no link is a root".into(),
            ));
        }
        many => {
            let names: Vec<&str> = many.iter().map(|&i| tree.links[i].name.as_str()).collect();
            let problem = format!(
                "several root links ({}): the description must be one tree",
                names.join(", ")
            );
            return Err(err(tree, "tree", problem));
        }
    };
    Ok(Edges {
        parent_joint,
        ends,
        root,
    })
}

/// Builds the tree rooted at raw link `base`, lumps fixed joints and orders joints topologically.
pub(crate) fn lump(tree: &RawTree, base: usize) -> Result<Lumped, Error> {
    let Edges {
        parent_joint,
        ends,
        root,
    } = edges(tree)?;
    let n = tree.links.len();
    // Breadth-first from the root, children in joint order, giving each link its cluster top and pose.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (ji, &(p, _)) in ends.iter().enumerate() {
        children[p].push(ji);
    }
    let mut top = vec![usize::MAX; n];
    let mut pose = vec![Pose::identity(); n];
    let mut queue = VecDeque::from([root]);
    top[root] = root;
    while let Some(l) = queue.pop_front() {
        for &ji in &children[l] {
            let (_, c) = ends[ji];
            let j = &tree.joints[ji];
            if j.kind == RawKind::Fixed {
                top[c] = top[l];
                pose[c] = pose[l]
                    .then(&Pose::from_xyz_rpy(j.xyz, j.rpy))
                    .then(&locked_motion(j));
            } else {
                top[c] = c;
            }
            queue.push_back(c);
        }
    }
    if let Some(lost) = (0..n).find(|&i| top[i] == usize::MAX) {
        let problem = "is not reachable from the root: its joints form a cycle".to_owned();
        return Err(err(tree, &tree.links[lost].element, problem));
    }
    if top[base] != root {
        let mut l = base;
        while let Some(ji) = parent_joint[l] {
            if tree.joints[ji].kind != RawKind::Fixed {
                let problem = format!(
                    "movable joint above the base link '{}': the base must be the root or fixed to it",
                    tree.links[base].name
                );
                return Err(err(tree, &tree.joints[ji].element, problem));
            }
            l = ends[ji].0;
        }
    }
    // Re-root the root cluster at the base: T_base<-link = T_root<-base^-1 T_root<-link.
    let to_base = pose[base].inverse();
    for i in 0..n {
        if top[i] == root {
            pose[i] = to_base.then(&pose[i]);
        }
    }
    let rep = |i: usize| if top[i] == root { base } else { top[i] };
    let ordered = topological(tree, &ends, rep(root), &rep);
    // Lumped links: base first, then each movable joint's child in joint order.
    let mut raw_link = vec![base];
    raw_link.extend(ordered.iter().map(|&ji| ends[ji].1));
    let mut lumped_of_rep = BTreeMap::new();
    for (li, &r) in raw_link.iter().enumerate() {
        lumped_of_rep.insert(r, li);
    }
    let cluster_of: Vec<usize> = (0..n).map(|i| lumped_of_rep[&rep(i)]).collect();
    let links = raw_link
        .iter()
        .enumerate()
        .map(|(li, &r)| {
            let members: Vec<Body> = (0..n)
                .filter(|&i| cluster_of[i] == li)
                .map(|i| raw_body(tree, i).transformed(&pose[i]))
                .collect();
            let b = combine(&members);
            Link {
                name: tree.links[r].name.clone(),
                mass: b.mass,
                com: b.com,
                inertia: b.inertia,
            }
        })
        .collect();
    let joints = ordered
        .iter()
        .map(|&ji| {
            let j = &tree.joints[ji];
            let (p, c) = ends[ji];
            let origin = pose[p].then(&Pose::from_xyz_rpy(j.xyz, j.rpy));
            let axis = vec3(j.axis);
            Joint {
                name: j.name.clone(),
                kind: match j.kind {
                    RawKind::Revolute => JointKind::Revolute,
                    RawKind::Prismatic => JointKind::Prismatic,
                    _ => JointKind::Continuous,
                },
                parent: cluster_of[p],
                child: cluster_of[c],
                origin_rotation: origin.rot,
                origin_translation: origin.trans,
                axis: axis / axis.norm(),
                limit: j.limit.map(|l| Limit {
                    lower: l.lower,
                    upper: l.upper,
                    effort: l.effort,
                    velocity: l.velocity,
                }),
            }
        })
        .collect();
    Ok(Lumped {
        links,
        joints,
        raw_joint: ordered,
        cluster_of,
    })
}

/// The joint motion a locked joint is frozen at (identity for a joint fixed in the file):
/// a rotation by p about the unit axis (Rodrigues), or a translation by p along it.
fn locked_motion(j: &super::raw::RawJoint) -> Pose {
    let Some((kind, p)) = j.locked else {
        return Pose::identity();
    };
    let axis = vec3(j.axis).normalize();
    if kind == RawKind::Prismatic {
        Pose {
            rot: Matrix3::identity(),
            trans: axis * p,
        }
    } else {
        let rot = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), p);
        Pose {
            rot: rot.into_inner(),
            trans: Vector3::zeros(),
        }
    }
}

/// A raw link's body in its own frame: I_link = R_rpy I R_rpy^T about c = xyz.
pub(crate) fn raw_body(tree: &RawTree, i: usize) -> Body {
    let l = &tree.links[i];
    let r = rpy_matrix(l.com_rpy);
    Body {
        mass: l.mass,
        com: vec3(l.com_xyz),
        inertia: r * inertia_matrix(l.inertia) * r.transpose(),
    }
}

/// Movable joints ordered parent-before-child, ties broken by file order (deterministic).
fn topological(
    tree: &RawTree,
    ends: &[(usize, usize)],
    base: usize,
    rep: &dyn Fn(usize) -> usize,
) -> Vec<usize> {
    let movable = |ji: usize| tree.joints[ji].kind != RawKind::Fixed;
    // A movable joint is ready once the cluster holding its parent link is reached.
    let mut reached = BTreeSet::from([base]);
    let mut pending: BTreeSet<usize> = (0..tree.joints.len()).filter(|&j| movable(j)).collect();
    let mut order = Vec::with_capacity(pending.len());
    while let Some(&ji) = pending
        .iter()
        .find(|&&ji| reached.contains(&rep(ends[ji].0)))
    {
        pending.remove(&ji);
        reached.insert(ends[ji].1);
        order.push(ji);
    }
    order
}
