//! URDF reading: a roxmltree pre-pass for positions and strict checks, then urdf-rs for the values.
//!
//! urdf-rs re-serialises the document before its serde pass, so its error
//! positions do not point into the user's file, and its vector parser skips
//! tokens it cannot read. The pre-pass therefore checks well-formedness,
//! names, duplicates and every numeric attribute against the original text,
//! with line numbers; urdf-rs remains the reader of record for the values.

use super::raw::{RawJoint, RawKind, RawLimit, RawLink, RawMimic, RawTree};
use super::yaml::read_text;
use crate::Error;
use roxmltree::{Document, Node};
use std::collections::BTreeMap;
use std::path::Path;

/// What the pre-pass learns about each named element.
#[derive(Default)]
struct Index {
    /// Link name -> line.
    links: BTreeMap<String, u32>,
    /// Joint name -> (line, has `<limit>`, mimicked joint).
    joints: BTreeMap<String, (u32, bool, Option<RawMimic>)>,
}

/// Reads the URDF at `path` into the raw tree.
pub(crate) fn read(path: &Path) -> Result<RawTree, Error> {
    let text = read_text(path)?;
    let index = prepass(path, &text)?;
    let robot = urdf_rs::read_from_string(&text)
        .map_err(|e| Error::invalid(path, "urdf", format!("urdf-rs rejected the file: {e}")))?;
    let links = robot
        .links
        .iter()
        .map(|l| {
            let line = index.links.get(&l.name).copied().unwrap_or(0);
            let i = &l.inertial.inertia;
            RawLink {
                name: l.name.clone(),
                element: format!("link '{}' (line {line})", l.name),
                mass: l.inertial.mass.value,
                com_xyz: l.inertial.origin.xyz.0,
                com_rpy: l.inertial.origin.rpy.0,
                inertia: [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz],
                collision_radius: l.collision.iter().find_map(|c| match c.geometry {
                    urdf_rs::Geometry::Cylinder { radius, .. }
                    | urdf_rs::Geometry::Sphere { radius } => Some(radius),
                    _ => None,
                }),
            }
        })
        .collect();
    let joints = robot
        .joints
        .iter()
        .map(|j| {
            let (line, has_limit, mimic) = index.joints.get(&j.name).cloned().unwrap_or_default();
            RawJoint {
                name: j.name.clone(),
                element: format!("joint '{}' (line {line})", j.name),
                kind: kind(&j.joint_type),
                parent: j.parent.link.clone(),
                child: j.child.link.clone(),
                xyz: j.origin.xyz.0,
                rpy: j.origin.rpy.0,
                axis: j.axis.xyz.0,
                limit: has_limit.then_some(RawLimit {
                    lower: j.limit.lower,
                    upper: j.limit.upper,
                    effort: j.limit.effort,
                    velocity: j.limit.velocity,
                }),
                mimic,
                locked: None,
            }
        })
        .collect();
    Ok(RawTree {
        file: path.to_path_buf(),
        links,
        joints,
    })
}

fn kind(t: &urdf_rs::JointType) -> RawKind {
    match t {
        urdf_rs::JointType::Revolute => RawKind::Revolute,
        urdf_rs::JointType::Continuous => RawKind::Continuous,
        urdf_rs::JointType::Prismatic => RawKind::Prismatic,
        urdf_rs::JointType::Fixed => RawKind::Fixed,
        urdf_rs::JointType::Floating => RawKind::Floating,
        urdf_rs::JointType::Planar => RawKind::Planar,
        urdf_rs::JointType::Spherical => RawKind::Spherical,
    }
}

fn line(doc: &Document, n: Node) -> u32 {
    doc.text_pos_at(n.range().start).row
}

/// Checks the document against the original text and indexes its links and joints.
fn prepass(path: &Path, text: &str) -> Result<Index, Error> {
    let doc = Document::parse(text)
        .map_err(|e| Error::invalid(path, "xml", format!("malformed XML: {e}")))?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        let problem = format!(
            "root element is <{}>, expected <robot>",
            root.tag_name().name()
        );
        return Err(Error::invalid(
            path,
            format!("line {}", line(&doc, root)),
            problem,
        ));
    }
    let mut index = Index::default();
    for n in root.children().filter(Node::is_element) {
        let tag = n.tag_name().name();
        if tag != "link" && tag != "joint" {
            // transmission, gazebo, material and the like carry nothing the dynamics need.
            continue;
        }
        let ln = line(&doc, n);
        let Some(name) = n.attribute("name") else {
            let problem = "missing the name attribute";
            return Err(Error::invalid(
                path,
                format!("<{tag}> (line {ln})"),
                problem,
            ));
        };
        let element = format!("{tag} '{name}' (line {ln})");
        let earlier = if tag == "link" {
            index.links.insert(name.to_owned(), ln)
        } else {
            check_joint(path, &element, n)?;
            let limit = n.children().any(|c| c.has_tag_name("limit"));
            let mimic = n.children().find(|c| c.has_tag_name("mimic")).map(|c| {
                // URDF defaults: multiplier 1, offset 0 (check_numbers validates both).
                let number = |attr: &str, default: f64| {
                    c.attribute(attr)
                        .and_then(|v| v.trim().parse::<f64>().ok())
                        .unwrap_or(default)
                };
                RawMimic {
                    joint: c.attribute("joint").unwrap_or("").to_owned(),
                    multiplier: number("multiplier", 1.0),
                    offset: number("offset", 0.0),
                }
            });
            index
                .joints
                .insert(name.to_owned(), (ln, limit, mimic))
                .map(|e| e.0)
        };
        if let Some(first) = earlier {
            let problem = format!("duplicate {tag} name (first defined on line {first})");
            return Err(Error::invalid(path, element, problem));
        }
        check_inertial(path, &doc, &element, n)?;
        check_numbers(path, &doc, &element, n)?;
    }
    Ok(index)
}

/// Requires the attributes urdf-rs would otherwise report without a position.
fn check_joint(path: &Path, element: &str, n: Node) -> Result<(), Error> {
    if n.attribute("type").is_none() {
        return Err(Error::invalid(path, element, "missing the type attribute"));
    }
    for tag in ["parent", "child"] {
        let link = n
            .children()
            .find(|c| c.has_tag_name(tag))
            .and_then(|c| c.attribute("link"));
        if link.is_none() {
            let problem = format!("missing <{tag} link=\"...\"/>");
            return Err(Error::invalid(path, element, problem));
        }
    }
    Ok(())
}

/// An `<inertial>` needs `<mass value>` and `<inertia>` (urdf-rs would say so without a position).
fn check_inertial(path: &Path, doc: &Document, element: &str, n: Node) -> Result<(), Error> {
    for inertial in n.children().filter(|c| c.has_tag_name("inertial")) {
        for tag in ["mass", "inertia"] {
            if !inertial.children().any(|c| c.has_tag_name(tag)) {
                let problem = format!("<inertial> on line {} has no <{tag}>", line(doc, inertial));
                return Err(Error::invalid(path, element, problem));
            }
        }
    }
    Ok(())
}

/// How many numbers each numeric attribute holds, by element tag.
fn numeric_attributes(tag: &str) -> &'static [(&'static str, usize)] {
    match tag {
        "origin" => &[("xyz", 3), ("rpy", 3)],
        "axis" => &[("xyz", 3)],
        "mass" => &[("value", 1)],
        "inertia" => &[
            ("ixx", 1),
            ("ixy", 1),
            ("ixz", 1),
            ("iyy", 1),
            ("iyz", 1),
            ("izz", 1),
        ],
        "limit" => &[("lower", 1), ("upper", 1), ("effort", 1), ("velocity", 1)],
        "cylinder" => &[("radius", 1), ("length", 1)],
        "sphere" => &[("radius", 1)],
        "mimic" => &[("multiplier", 1), ("offset", 1)],
        _ => &[],
    }
}

/// Every numeric attribute below `n` must hold exactly the expected count of finite numbers.
fn check_numbers(path: &Path, doc: &Document, element: &str, n: Node) -> Result<(), Error> {
    for d in n.descendants().filter(Node::is_element) {
        let tag = d.tag_name().name();
        for &(attr, count) in numeric_attributes(tag) {
            let Some(value) = d.attribute(attr) else {
                continue;
            };
            let parsed: Vec<Option<f64>> = value
                .split_whitespace()
                .map(|t| t.parse::<f64>().ok())
                .collect();
            let ok = parsed.len() == count && parsed.iter().all(|p| p.is_some_and(f64::is_finite));
            // Unbounded limits are written as infinities by some exporters: allow them there only.
            let inf_ok =
                tag == "limit" && parsed.len() == 1 && parsed[0].is_some_and(|v| v.is_infinite());
            if !ok && !inf_ok {
                let what = if count == 1 {
                    "one finite number".to_owned()
                } else {
                    format!("{count} finite numbers")
                };
                let problem = format!(
                    "<{tag} {attr}=\"{value}\"> on line {}: expected {what}",
                    line(doc, d)
                );
                return Err(Error::invalid(path, element, problem));
            }
        }
    }
    Ok(())
}
