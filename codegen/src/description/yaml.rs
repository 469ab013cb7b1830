//! The YAML schema (both routes) and its translation into the raw tree.
//!
//! The file is parsed twice: an untyped parse decides the route from the
//! presence of `urdf:`, then the route's strict schema (`deny_unknown_fields`)
//! parses the text again so every error keeps yaml_serde's line and column.

use super::raw::{RawJoint, RawKind, RawLimit, RawLink, RawTree};
use crate::Error;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The drive type of the mobile base.
#[derive(Copy, Clone, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum Drive {
    /// Two driven wheels on one axle.
    Differential,
}

/// `parameters:` in the YAML.
#[derive(Copy, Clone, Debug, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ParamKey {
    #[default]
    Symbolic,
    Numeric,
}

/// The `base:` mapping.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BaseYaml {
    pub link: String,
    pub drive: Drive,
    pub right_wheel: String,
    pub left_wheel: String,
    pub wheel_radius: Option<f64>,
}

/// The keys shared by both routes, after the route-specific ones are split off.
#[derive(Clone, Debug)]
pub(crate) struct Common {
    pub name: String,
    pub base: BaseYaml,
    pub parameters: ParamKey,
    pub gravity: Option<f64>,
    /// Arm coordinate order (URDF route only; the inline route uses definition order).
    pub order: Option<Vec<String>>,
    /// `links:` on the URDF route: inertial data replacing the URDF's, by link name.
    pub overrides: BTreeMap<String, LinkOverride>,
    /// `locked:`: joints fixed at a position (None stands for the default 0).
    pub locked: BTreeMap<String, Option<f64>>,
}

/// One link's inertial override; every field optional, absent ones keep the URDF's value.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LinkOverride {
    pub mass: Option<f64>,
    pub com: Option<PoseOverride>,
    pub inertia: Option<InertiaOverride>,
}

/// A partial inertial frame: xyz and rpy each optional.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PoseOverride {
    pub xyz: Option<[f64; 3]>,
    pub rpy: Option<[f64; 3]>,
}

/// Partial inertia entries (kg m^2, inertial-frame axes); absent ones keep the URDF's value.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct InertiaOverride {
    pub ixx: Option<f64>,
    pub ixy: Option<f64>,
    pub ixz: Option<f64>,
    pub iyy: Option<f64>,
    pub iyz: Option<f64>,
    pub izz: Option<f64>,
}

impl InertiaOverride {
    /// The entries in raw order (ixx, ixy, ixz, iyy, iyz, izz).
    pub(crate) fn entries(&self) -> [Option<f64>; 6] {
        [self.ixx, self.ixy, self.ixz, self.iyy, self.iyz, self.izz]
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct UrdfRoute {
    name: String,
    urdf: String,
    base: BaseYaml,
    joints: Option<Vec<String>>,
    #[serde(default)]
    links: BTreeMap<String, LinkOverride>,
    #[serde(default)]
    locked: BTreeMap<String, Option<f64>>,
    #[serde(default)]
    parameters: ParamKey,
    gravity: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InlineRoute {
    name: String,
    base: BaseYaml,
    links: Vec<LinkYaml>,
    #[serde(default)]
    joints: Vec<JointYaml>,
    #[serde(default)]
    locked: BTreeMap<String, Option<f64>>,
    #[serde(default)]
    parameters: ParamKey,
    gravity: Option<f64>,
}

/// A pose `{xyz: [x, y, z], rpy: [roll, pitch, yaw]}`, both optional (zero).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseYaml {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

/// The six independent inertia entries, each optional (zero).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InertiaYaml {
    #[serde(default)]
    ixx: f64,
    #[serde(default)]
    ixy: f64,
    #[serde(default)]
    ixz: f64,
    #[serde(default)]
    iyy: f64,
    #[serde(default)]
    iyz: f64,
    #[serde(default)]
    izz: f64,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkYaml {
    name: String,
    #[serde(default)]
    mass: f64,
    #[serde(default)]
    com: PoseYaml,
    #[serde(default)]
    inertia: InertiaYaml,
    collision_radius: Option<f64>,
}

#[derive(Copy, Clone, Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum KindYaml {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

#[derive(Copy, Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitYaml {
    lower: f64,
    upper: f64,
    #[serde(default = "infinity")]
    effort: f64,
    #[serde(default = "infinity")]
    velocity: f64,
}

fn infinity() -> f64 {
    f64::INFINITY
}

fn default_axis() -> [f64; 3] {
    [1.0, 0.0, 0.0]
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointYaml {
    name: String,
    #[serde(rename = "type")]
    kind: KindYaml,
    parent: String,
    child: String,
    #[serde(default)]
    origin: PoseYaml,
    #[serde(default = "default_axis")]
    axis: [f64; 3],
    limit: Option<LimitYaml>,
}

/// What the YAML file says: the shared keys and either a URDF path or the inline tree.
pub(crate) enum Parsed {
    /// `urdf:` route, the path resolved against the YAML's directory.
    Urdf(Common, std::path::PathBuf),
    /// YAML-only route.
    Inline(Common, RawTree),
}

/// Reads a file as UTF-8 text, rejecting empty files, with errors naming the file.
pub(crate) fn read_text(path: &Path) -> Result<String, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        reason: e.to_string().to_lowercase(),
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        Error::invalid(
            path,
            "file",
            format!(
                "is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    if text.trim().is_empty() {
        return Err(Error::invalid(path, "file", "is empty"));
    }
    Ok(text)
}

fn yaml_error(path: &Path, e: &yaml_serde::Error) -> Error {
    Error::invalid(path, "yaml", format!("malformed description: {e}"))
}

/// Parses the YAML description at `path` into the shared keys and its route's data.
pub(crate) fn parse(path: &Path) -> Result<Parsed, Error> {
    let text = read_text(path)?;
    // The untyped parse reports syntax errors with positions and tells the two routes apart.
    let value: yaml_serde::Value = yaml_serde::from_str(&text).map_err(|e| yaml_error(path, &e))?;
    let Some(map) = value.as_mapping() else {
        let problem = "the description must be a mapping of keys (name, base, urdf or links, ...)";
        return Err(Error::invalid(path, "yaml", problem));
    };
    // With urdf:, links: is a mapping of overrides by link name; a list means inline links.
    if map.contains_key("urdf") && map.get("links").is_some_and(|l| !l.is_mapping()) {
        let problem = "with urdf, links must be a mapping of inertial overrides by link name \
                       ({<link>: {mass, com, inertia}}); a list of inline links needs the route without urdf";
        return Err(Error::invalid(path, "links", problem));
    }
    if map.contains_key("urdf") {
        let r: UrdfRoute = yaml_serde::from_str(&text).map_err(|e| yaml_error(path, &e))?;
        let dir = path.parent().unwrap_or_else(|| Path::new("."));
        let common = Common {
            name: r.name,
            base: r.base,
            parameters: r.parameters,
            gravity: r.gravity,
            order: r.joints,
            overrides: r.links,
            locked: r.locked,
        };
        return Ok(Parsed::Urdf(common, dir.join(r.urdf)));
    }
    let r: InlineRoute = yaml_serde::from_str(&text).map_err(|e| yaml_error(path, &e))?;
    let links = r
        .links
        .into_iter()
        .enumerate()
        .map(|(i, l)| raw_link(i, l))
        .collect();
    let joints = r
        .joints
        .into_iter()
        .enumerate()
        .map(|(i, j)| raw_joint(i, j))
        .collect();
    let common = Common {
        name: r.name,
        base: r.base,
        parameters: r.parameters,
        gravity: r.gravity,
        order: None,
        overrides: BTreeMap::new(),
        locked: r.locked,
    };
    let tree = RawTree {
        file: path.to_path_buf(),
        links,
        joints,
    };
    Ok(Parsed::Inline(common, tree))
}

fn raw_link(i: usize, l: LinkYaml) -> RawLink {
    let n = &l.inertia;
    RawLink {
        element: format!("links[{i}] '{}'", l.name),
        mass: l.mass,
        com_xyz: l.com.xyz,
        com_rpy: l.com.rpy,
        inertia: [n.ixx, n.ixy, n.ixz, n.iyy, n.iyz, n.izz],
        collision_radius: l.collision_radius,
        name: l.name,
    }
}

fn raw_joint(i: usize, j: JointYaml) -> RawJoint {
    let kind = match j.kind {
        KindYaml::Revolute => RawKind::Revolute,
        KindYaml::Continuous => RawKind::Continuous,
        KindYaml::Prismatic => RawKind::Prismatic,
        KindYaml::Fixed => RawKind::Fixed,
        KindYaml::Floating => RawKind::Floating,
        KindYaml::Planar => RawKind::Planar,
    };
    RawJoint {
        element: format!("joints[{i}] '{}'", j.name),
        kind,
        parent: j.parent,
        child: j.child,
        xyz: j.origin.xyz,
        rpy: j.origin.rpy,
        axis: j.axis,
        limit: j.limit.map(|l| RawLimit {
            lower: l.lower,
            upper: l.upper,
            effort: l.effort,
            velocity: l.velocity,
        }),
        mimic: None,
        locked: None,
        name: j.name,
    }
}
