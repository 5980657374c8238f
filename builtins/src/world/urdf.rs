//! Articulated models from URDF: links, joints with limits, and forward
//! kinematics.
//!
//! urdf-rs (0.9, the version rapier's URDF crate also uses) parses the
//! file; `<gazebo>`, `<transmission>` and other unknown tags are ignored by
//! its serde model. Before it runs, the text is checked for well-formedness
//! with RustyXML so that a broken file reports the line of the fault
//! (`syntax_error(urdf(Line, Message))`). Mesh URIs `package://PKG/path`
//! are resolved against a list of package roots; relative names against the
//! URDF's folder. A missing visual mesh is only a warning (a robot can be
//! reasoned about without its pictures); a missing collision mesh is an
//! error, since contact and stability would silently be wrong.

use crate::pose::Pose;
use crate::world::meshes::{self, MeshError};
use crate::world::shapes::{mesh_part, primitive_part, Geometry, Part, ShapeSpec};
use envision_interpreter::Atom;
use rapier3d::glamx::{DQuat, DVec3};
use rustc_hash::FxHashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rigid (also used for URDF's `floating` and `planar`, which a
    /// kinematic tree of this world does not actuate).
    Fixed,
    /// Rotation about the axis within limits.
    Revolute,
    /// Rotation about the axis, unlimited.
    Continuous,
    /// Translation along the axis within limits.
    Prismatic,
}

/// A joint of a model.
#[derive(Clone, Debug)]
pub struct JointDef {
    /// Its name.
    pub name: Atom,
    /// How it moves.
    pub kind: JointKind,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// The child frame in the parent's at joint value 0.
    pub origin: Pose,
    /// Unit axis in the joint frame.
    pub axis: DVec3,
    /// Lower limit (radians or metres).
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
    /// `<mimic joint multiplier offset>`: this joint follows another.
    pub mimic: Option<(usize, f64, f64)>,
}

impl JointDef {
    /// Does this joint have a value a KB can set?
    pub fn movable(&self) -> bool {
        self.kind != JointKind::Fixed && self.mimic.is_none()
    }

    /// Are the limits enforced? Continuous joints have none, and URDFs
    /// write `lower = upper = 0` for "no limit given".
    pub fn limited(&self) -> bool {
        matches!(self.kind, JointKind::Revolute | JointKind::Prismatic) && self.lower < self.upper
    }

    /// The motion of the child relative to the joint frame at value `q`.
    fn motion(&self, q: f64) -> Pose {
        match self.kind {
            JointKind::Fixed => Pose::IDENTITY,
            JointKind::Revolute | JointKind::Continuous => Pose {
                t: DVec3::ZERO,
                q: DQuat::from_axis_angle(self.axis, q),
            },
            JointKind::Prismatic => Pose {
                t: self.axis * q,
                q: DQuat::IDENTITY,
            },
        }
    }
}

/// A visual element, kept for renderers.
#[derive(Clone, Debug)]
pub struct VisualDef {
    /// Frame in the link.
    pub origin: Pose,
    /// The shape (a mesh names its resolved file).
    pub shape: ShapeSpec,
    /// RGBA colour of its material (inline, or a robot-level material
    /// it names).
    pub color: Option<[f64; 4]>,
}

/// A link of a model.
pub struct LinkDef {
    /// Its name.
    pub name: Atom,
    /// Collision geometry (`None` for a link without `<collision>`).
    pub geometry: Option<Arc<Geometry>>,
    /// Visual elements whose files exist.
    pub visuals: Vec<VisualDef>,
}

/// A model as loaded from a file: shared by every world that holds it.
pub struct ModelDef {
    /// The `<robot name>`.
    pub robot_name: String,
    /// The file it came from.
    pub file: PathBuf,
    /// The links.
    pub links: Vec<LinkDef>,
    /// The joints.
    pub joints: Vec<JointDef>,
    /// The root link (no joint's child).
    pub root: usize,
    /// Joint indices, parents before children.
    pub order: Vec<usize>,
    /// Link index by name.
    pub link_index: FxHashMap<Atom, usize>,
    /// Joint index by name.
    pub joint_index: FxHashMap<Atom, usize>,
}

impl ModelDef {
    /// Forward kinematics: every link's world pose for base pose `base` and
    /// joint values `q` (one per joint; fixed joints' entries are unused).
    pub fn forward_kinematics(&self, base: &Pose, q: &[f64]) -> Vec<Pose> {
        let mut out = vec![*base; self.links.len()];
        self.forward_kinematics_of(&mut out, q, |_| true);
        out
    }

    /// [`ModelDef::forward_kinematics`] for the links `moved` selects
    /// only, into `poses` (every link's pose, those of the others kept as
    /// they are): a subtree whose joints alone changed (an arm) costs its
    /// own links, not the model's. `moved` must hold every descendant of a
    /// link it holds, so that each link's parent is up to date before it.
    pub fn forward_kinematics_of(
        &self,
        poses: &mut [Pose],
        q: &[f64],
        moved: impl Fn(usize) -> bool,
    ) {
        for &j in &self.order {
            let jd = &self.joints[j];
            if !moved(jd.child) {
                continue;
            }
            let v = match jd.mimic {
                Some((src, mult, off)) => q.get(src).copied().unwrap_or(0.0) * mult + off,
                None => q.get(j).copied().unwrap_or(0.0),
            };
            poses[jd.child] = poses[jd.parent].compose(&jd.origin).compose(&jd.motion(v));
        }
    }
}

/// Why a URDF could not be loaded.
#[derive(Debug, Clone)]
pub enum UrdfError {
    /// The URDF file itself does not exist.
    Missing(PathBuf),
    /// Malformed XML or not a URDF: line (0 when unknown) and message.
    Syntax(u32, String),
    /// A collision mesh is missing: its URI as written and the URDF.
    MissingMesh(String, PathBuf),
    /// A collision mesh exists but cannot be read.
    BadMesh(String, String),
}

/// Resolve a mesh URI of a URDF in `dir` against package roots: each root is
/// either a folder holding packages (`ROOT/PKG/...`) or a package itself
/// (a folder named `PKG`).
pub fn resolve_uri(uri: &str, dir: &Path, packages: &[PathBuf]) -> Option<PathBuf> {
    if let Some(rest) = uri.strip_prefix("package://") {
        let (pkg, tail) = rest.split_once('/')?;
        for root in packages {
            let p = root.join(pkg).join(tail);
            if p.is_file() {
                return Some(p);
            }
            if root.file_name().and_then(|n| n.to_str()) == Some(pkg) {
                let p = root.join(tail);
                if p.is_file() {
                    return Some(p);
                }
            }
        }
        // Unresolved: report the first candidate so a message names a path.
        return packages.first().map(|r| r.join(pkg).join(tail));
    }
    let plain = uri.strip_prefix("file://").unwrap_or(uri);
    let p = Path::new(plain);
    Some(if p.is_absolute() {
        p.to_path_buf()
    } else {
        dir.join(p)
    })
}

/// Check that `text` is well-formed XML; the first fault's line and message.
fn check_xml(text: &str) -> Result<(), (u32, String)> {
    let mut p = xml::Parser::new();
    p.feed_str(text);
    let mut depth: i64 = 0;
    let mut seen = false;
    for ev in p {
        match ev {
            Ok(xml::Event::ElementStart(_)) => {
                depth += 1;
                seen = true;
            }
            Ok(xml::Event::ElementEnd(_)) => depth -= 1,
            Ok(_) => {}
            Err(e) => return Err((e.line, e.msg.to_string())),
        }
    }
    if !seen {
        return Err((0, "no XML element".to_string()));
    }
    if depth != 0 {
        let lines = text.lines().count() as u32;
        return Err((
            lines,
            "unexpected end of file (unclosed element)".to_string(),
        ));
    }
    Ok(())
}

/// The text without `<!-- ... -->` comments.
fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("<!--") {
        out.push_str(&rest[..i]);
        match rest[i + 4..].find("-->") {
            Some(j) => rest = &rest[i + 4 + j + 3..],
            None => {
                rest = "";
            }
        }
    }
    out.push_str(rest);
    out
}

/// Keep only the first `<limit>` of each joint, as ROS's urdfdom does
/// (it reads the first child element); the IAI kitchen has a joint with
/// two, which urdf-rs's serde model rejects as a duplicate field.
fn first_limits_only(text: &str, warnings: &mut Vec<String>) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("<joint") {
        out.push_str(&rest[..i]);
        let end = rest[i..].find("</joint>").map_or(rest.len(), |j| i + j);
        let block = &rest[i..end];
        let mut kept = String::with_capacity(block.len());
        let mut b = block;
        let mut seen = false;
        while let Some(k) = b.find("<limit") {
            kept.push_str(&b[..k]);
            let close = b[k..].find("/>").map_or(b.len(), |c| k + c + 2);
            if seen {
                warnings.push("a joint has a second <limit>; the first is used".to_string());
            } else {
                kept.push_str(&b[k..close]);
                seen = true;
            }
            b = &b[close..];
        }
        kept.push_str(b);
        out.push_str(&kept);
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

fn geometry_spec(
    g: &urdf_rs::Geometry,
    dir: &Path,
    packages: &[PathBuf],
) -> Result<ShapeSpec, String> {
    Ok(match g {
        urdf_rs::Geometry::Box { size } => ShapeSpec::Box(size[0], size[1], size[2]),
        urdf_rs::Geometry::Cylinder { radius, length } => ShapeSpec::Cylinder(*radius, *length),
        // A capsule is approximated by its bounding cylinder: URDF capsules
        // are rare and this world has no capsule primitive in the contract.
        urdf_rs::Geometry::Capsule { radius, length } => {
            ShapeSpec::Cylinder(*radius, *length + 2.0 * radius)
        }
        urdf_rs::Geometry::Sphere { radius } => ShapeSpec::Sphere(*radius),
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let p = resolve_uri(filename, dir, packages).ok_or_else(|| filename.clone())?;
            ShapeSpec::Mesh(
                p.display().to_string(),
                scale.map(|s| s.0).unwrap_or([1.0; 3]),
            )
        }
    })
}

/// Load a URDF file. Warnings (missing visual meshes and materials) are
/// pushed onto `warnings`.
pub fn load(
    file: &Path,
    packages: &[PathBuf],
    warnings: &mut Vec<String>,
) -> Result<ModelDef, UrdfError> {
    let text = std::fs::read_to_string(file).map_err(|_| UrdfError::Missing(file.to_path_buf()))?;
    check_xml(&text).map_err(|(l, m)| UrdfError::Syntax(l, m))?;
    // urdf-rs's serde model reads elements inside comments (the IAI kitchen
    // keeps an old `<limit>` in one, which then counts as a duplicate), so
    // comments go before it parses.
    let clean = first_limits_only(&strip_comments(&text), warnings);
    let robot =
        urdf_rs::read_from_string(&clean).map_err(|e| UrdfError::Syntax(0, e.to_string()))?;
    let dir = file.parent().unwrap_or(Path::new(".")).to_path_buf();
    let mut links = Vec::with_capacity(robot.links.len());
    let mut link_index = FxHashMap::default();
    for l in &robot.links {
        let mut parts: Vec<Part> = Vec::new();
        for c in &l.collision {
            let origin = Pose::from_xyz_rpy(c.origin.xyz.0, c.origin.rpy.0);
            let uri = match &c.geometry {
                urdf_rs::Geometry::Mesh { filename, .. } => filename.clone(),
                _ => String::new(),
            };
            let spec = geometry_spec(&c.geometry, &dir, packages)
                .map_err(|u| UrdfError::MissingMesh(u, file.to_path_buf()))?;
            match &spec {
                ShapeSpec::Mesh(p, scale) => match meshes::load(Path::new(p), *scale) {
                    Ok((m, missing)) => {
                        for f in missing {
                            warnings.push(format!("{}: material or texture {f} not found", uri));
                        }
                        parts.push(mesh_part(&m, &origin, false));
                    }
                    Err(MeshError::Missing(_)) => {
                        return Err(UrdfError::MissingMesh(uri, file.to_path_buf()))
                    }
                    Err(MeshError::Invalid(_, msg)) => return Err(UrdfError::BadMesh(uri, msg)),
                },
                other => {
                    if let Some(p) = primitive_part(other, &origin) {
                        parts.push(p);
                    }
                }
            }
        }
        let mut visuals = Vec::new();
        for v in &l.visual {
            let origin = Pose::from_xyz_rpy(v.origin.xyz.0, v.origin.rpy.0);
            // Inline, else the robot-level material of that name.
            let color = v.material.as_ref().and_then(|m| {
                m.color.as_ref().map(|c| c.rgba.0).or_else(|| {
                    robot
                        .materials
                        .iter()
                        .find(|g| g.name == m.name)
                        .and_then(|g| g.color.as_ref())
                        .map(|c| c.rgba.0)
                })
            });
            match geometry_spec(&v.geometry, &dir, packages) {
                Ok(ShapeSpec::Mesh(p, s)) if !Path::new(&p).is_file() => {
                    warnings.push(format!("visual mesh {p} of link {} not found", l.name));
                    let _ = s;
                }
                Ok(spec) => visuals.push(VisualDef {
                    origin,
                    shape: spec,
                    color,
                }),
                Err(u) => warnings.push(format!("visual mesh {u} of link {} not found", l.name)),
            }
        }
        let name = Atom::new(&l.name);
        link_index.insert(name, links.len());
        links.push(LinkDef {
            name,
            geometry: if parts.is_empty() {
                None
            } else {
                Some(Arc::new(Geometry::new(parts)))
            },
            visuals,
        });
    }
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut joint_index = FxHashMap::default();
    for j in &robot.joints {
        let parent = *link_index.get(&Atom::new(&j.parent.link)).ok_or_else(|| {
            UrdfError::Syntax(
                0,
                format!("joint {}: unknown parent link {}", j.name, j.parent.link),
            )
        })?;
        let child = *link_index.get(&Atom::new(&j.child.link)).ok_or_else(|| {
            UrdfError::Syntax(
                0,
                format!("joint {}: unknown child link {}", j.name, j.child.link),
            )
        })?;
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            _ => JointKind::Fixed,
        };
        let axis = DVec3::from(j.axis.xyz.0);
        let axis = if axis.length() > 0.0 {
            axis.normalize()
        } else {
            DVec3::X
        };
        let name = Atom::new(&j.name);
        joint_index.insert(name, joints.len());
        joints.push(JointDef {
            name,
            kind,
            parent,
            child,
            origin: Pose::from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0),
            axis,
            lower: j.limit.lower,
            upper: j.limit.upper,
            mimic: None,
        });
    }
    for (k, j) in robot.joints.iter().enumerate() {
        if let Some(mm) = &j.mimic {
            if let Some(&src) = joint_index.get(&Atom::new(&mm.joint)) {
                joints[k].mimic =
                    Some((src, mm.multiplier.unwrap_or(1.0), mm.offset.unwrap_or(0.0)));
            }
        }
    }
    // The root is the link no joint points at; order joints breadth-first
    // from it so that a parent's pose is known before its children's.
    let mut is_child = vec![false; links.len()];
    for j in &joints {
        is_child[j.child] = true;
    }
    let root = is_child.iter().position(|c| !c).unwrap_or(0);
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (k, j) in joints.iter().enumerate() {
        children[j.parent].push(k);
    }
    let mut order = Vec::with_capacity(joints.len());
    let mut queue = std::collections::VecDeque::from([root]);
    let mut seen = vec![false; links.len()];
    seen[root] = true;
    while let Some(l) = queue.pop_front() {
        for &k in &children[l] {
            let c = joints[k].child;
            if !seen[c] {
                seen[c] = true;
                order.push(k);
                queue.push_back(c);
            }
        }
    }
    Ok(ModelDef {
        robot_name: robot.name,
        file: file.to_path_buf(),
        links,
        joints,
        root,
        order,
        link_index,
        joint_index,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const ARM: &str = r#"<robot name="arm">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.05" length="0.5"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.05"/><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/><limit lower="-1.57" upper="1.57" effort="1" velocity="1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <origin xyz="0 0 0.5"/><parent link="upper"/><child link="tip"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.2" effort="1" velocity="1"/>
  </joint>
  <gazebo reference="base"><material>Gazebo/Grey</material></gazebo>
</robot>"#;

    fn write(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("envision_urdf_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join(name);
        std::fs::write(&f, text).unwrap();
        f
    }

    #[test]
    fn forward_kinematics_of_a_two_joint_arm() {
        let f = write("arm.urdf", ARM);
        let mut w = Vec::new();
        let m = load(&f, &[], &mut w).unwrap();
        assert_eq!(m.links.len(), 3);
        let q = vec![std::f64::consts::FRAC_PI_2, 0.1];
        let poses = m.forward_kinematics(&Pose::IDENTITY, &q);
        let tip = poses[m.link_index[&Atom::new("tip")]];
        // Shoulder at z=0.05 turned 90 degrees about y: the arm points along +x.
        assert!((tip.t.x - 0.6).abs() < 1e-9, "{:?}", tip.t);
        assert!((tip.t.z - 0.05).abs() < 1e-9);
    }

    #[test]
    fn broken_xml_has_a_line() {
        let f = write(
            "bad.urdf",
            "<robot name=\"x\">\n<link name=\"a\">\n</robot>\n",
        );
        match load(&f, &[], &mut Vec::new()) {
            Err(UrdfError::Syntax(l, _)) => assert!(l >= 2),
            Err(e) => panic!("{e:?}"),
            Ok(_) => panic!("loaded"),
        }
    }

    #[test]
    fn missing_collision_mesh_is_an_error() {
        let f = write(
            "mesh.urdf",
            r#"<robot name="m"><link name="a"><collision><geometry><mesh filename="package://nopkg/x.stl"/></geometry></collision></link></robot>"#,
        );
        assert!(matches!(
            load(&f, &[], &mut Vec::new()),
            Err(UrdfError::MissingMesh(..))
        ));
    }

    #[test]
    fn missing_visual_mesh_is_a_warning() {
        let f = write(
            "vis.urdf",
            r#"<robot name="m"><link name="a"><visual><geometry><mesh filename="nothere.dae"/></geometry></visual></link></robot>"#,
        );
        let mut w = Vec::new();
        assert!(load(&f, &[], &mut w).is_ok());
        assert_eq!(w.len(), 1);
    }
}
