//! Grasps: where the gripper's tool frame goes to hold an object, by
//! object type, as the paper's side, front and top grasps.
//!
//! A KB declares them in Prolog (`kb/grasps.pl`: `grasp(Type, Name,
//! GraspPose, PreGraspOffset)`), so that a KB can add a type. `GraspPose`
//! is the tool frame (the PR2's `?_gripper_tool_frame`: x is the approach
//! direction, the fingers close along y) in the object's *grasp frame*:
//! the object's own frame turned about its z axis so that its x axis
//! points away from the robot. "front" then means approaching from the
//! robot's side of the object, as CRAM's `:front` grasp does for an object
//! in front of the robot. A body of revolution (a cylinder or a sphere
//! about the object's z axis: a cup, a plate, a bowl) has no faces, so the
//! grasp frame turns by exactly the robot's bearing; any other body (a
//! box, a mesh) keeps its faces: the turn is the quarter turn of its own
//! frame nearest to that bearing, so a front grasp of a milk carton meets
//! the face the robot sees best. The pre-grasp is the grasp moved back
//! along the approach (the tool frame's -x) by `PreGraspOffset` metres.
//!
//! A type the KB declares no grasp for gets grasps derived from its shape
//! ([`derived`]), as PyCRAM reaches for an object with no grasp table at
//! all: a KB that loads a robot without `kb/grasps.pl` still reaches.

use crate::pose::Pose;
use crate::world::shapes::Geometry;
use crate::world::World;
use envision_interpreter::Atom;
use rapier3d::glamx::{DQuat, DVec3};
use rapier3d::parry::shape::ShapeType;
use std::f64::consts::FRAC_PI_2;

/// One grasp of a type: its name and the tool frame in the grasp frame.
#[derive(Clone, Debug)]
pub struct Grasp {
    /// `front`, `left_side`, `right_side`, `top`, or a KB's own name.
    pub name: Atom,
    /// The tool frame in the object's grasp frame.
    pub pose: Pose,
    /// How far back along the approach the pre-grasp is, metres.
    pub pre_offset: f64,
}

impl Grasp {
    /// The pre-grasp tool frame in the grasp frame.
    pub fn pre_pose(&self) -> Pose {
        self.pose
            .compose(&Pose::from_xyz(-self.pre_offset, 0.0, 0.0))
    }
}

/// How wide the gripper opens, metres: the PR2's parallel gripper (its
/// `l_gripper_joint` opens the pads about 9 cm apart). A derived side
/// grasp needs the object narrower than this.
pub const GRIPPER_OPENING: f64 = 0.09;

/// How far back the pre-grasp of a derived grasp is, metres (as every
/// grasp of `kb/grasps.pl`).
pub const DERIVED_PRE_OFFSET: f64 = 0.1;

/// How far below the top a derived top grasp holds, metres (at most half
/// the height).
pub const TOP_GRASP_DEPTH: f64 = 0.02;

/// Grasps derived from a geometry where the KB declares none for its type:
/// a single cylinder standing on z, or a single box, narrower than
/// [`GRIPPER_OPENING`] across (a box: along both of its horizontal axes,
/// since the grasp frame may turn by a quarter) gets `front`, `left_side`
/// and `right_side` at mid-height (horizontal fingers, as the cup's in
/// `kb/grasps.pl`); anything gets `top`, from straight above, the pads
/// [`TOP_GRASP_DEPTH`] below its top. All on the object's vertical axis
/// (its frame's origin), pre-grasps [`DERIVED_PRE_OFFSET`] back.
pub fn derived(g: &Geometry) -> Vec<Grasp> {
    let b = &g.local_box;
    if b.is_empty() {
        return Vec::new();
    }
    let mid = (b.min.z + b.max.z) / 2.0;
    let mut out = Vec::new();
    let narrow = match g.parts.as_slice() {
        [p] => {
            let (dx, dy) = (b.max.x - b.min.x, b.max.y - b.min.y);
            let upright = (p.local.q * DVec3::Y).z.abs() > 1.0 - 1e-6;
            match p.shape.shape_type() {
                ShapeType::Cylinder => upright && dx < GRIPPER_OPENING,
                ShapeType::Cuboid => dx < GRIPPER_OPENING && dy < GRIPPER_OPENING,
                _ => false,
            }
        }
        _ => false,
    };
    let grasp = |name: &str, t: DVec3, q: DQuat| Grasp {
        name: Atom::new(name),
        pose: Pose::new(t, q),
        pre_offset: DERIVED_PRE_OFFSET,
    };
    if narrow {
        let at = DVec3::new(0.0, 0.0, mid);
        out.push(grasp("front", at, DQuat::IDENTITY));
        out.push(grasp("left_side", at, DQuat::from_rotation_z(-FRAC_PI_2)));
        out.push(grasp("right_side", at, DQuat::from_rotation_z(FRAC_PI_2)));
    }
    let depth = TOP_GRASP_DEPTH.min((b.max.z - b.min.z) / 2.0);
    // Tool x (the approach) straight down: a quarter turn about y.
    out.push(grasp(
        "top",
        DVec3::new(0.0, 0.0, b.max.z - depth),
        DQuat::from_rotation_y(FRAC_PI_2),
    ));
    out
}

/// Is the geometry a body of revolution about its frame's z axis (one
/// centred ball, or one centred cylinder standing on z)? Then every
/// azimuth is alike and the grasp frame follows the robot exactly.
pub fn is_round(g: &Geometry) -> bool {
    let [p] = g.parts.as_slice() else {
        return false;
    };
    if p.local.t.truncate().length() > 1e-6 {
        return false;
    }
    match p.shape.shape_type() {
        ShapeType::Ball => true,
        // parry's cylinder axis is its local y.
        ShapeType::Cylinder => (p.local.q * DVec3::Y).z.abs() > 1.0 - 1e-6,
        _ => false,
    }
}

/// The grasp frame of object `i` for a robot standing at `from` (world
/// frame; only the direction from the robot to the object matters).
pub fn grasp_frame(w: &World, i: usize, from: DVec3) -> Pose {
    let op = w.object_pose(i);
    // The bearing from the robot to the object, in the object's own frame
    // (its xy plane).
    let d = op.q.conjugate() * (op.t - from);
    let mut a = if d.x.abs() + d.y.abs() < 1e-9 {
        0.0
    } else {
        d.y.atan2(d.x)
    };
    if !is_round(&w.objects[i].geometry) {
        a = (a / FRAC_PI_2).round() * FRAC_PI_2;
    }
    Pose::new(op.t, op.q * DQuat::from_rotation_z(a))
}

/// The world poses of a grasp and its pre-grasp in a grasp frame.
pub fn world_grasp(frame: &Pose, g: &Grasp) -> (Pose, Pose) {
    (frame.compose(&g.pose), frame.compose(&g.pre_pose()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::objects::Object;
    use crate::world::shapes::{primitive_part, ShapeSpec};
    use std::sync::Arc;

    fn world_with(spec: ShapeSpec, pose: Pose) -> World {
        let mut w = World::default();
        let part = primitive_part(&spec, &Pose::IDENTITY).unwrap();
        w.push_object(Object::new(
            Atom::new("o"),
            Atom::new("t"),
            Arc::new(Geometry::new(vec![part])),
            pose,
        ));
        w
    }

    #[test]
    fn round_objects_face_the_robot() {
        let w = world_with(
            ShapeSpec::Cylinder(0.04, 0.1),
            Pose::from_xyz(1.0, 1.0, 0.8),
        );
        let f = grasp_frame(&w, 0, DVec3::new(0.0, 0.0, 0.0));
        // x points from the robot to the cup: (1, 1)/sqrt(2), level.
        let x = f.q * DVec3::X;
        assert!((x.x - x.y).abs() < 1e-9 && x.z.abs() < 1e-9 && x.x > 0.0);
        assert!((f.q * DVec3::Z).z > 1.0 - 1e-9);
    }

    #[test]
    fn boxes_keep_their_faces() {
        let w = world_with(
            ShapeSpec::Box(0.07, 0.07, 0.2),
            Pose::from_xyz_rpy([1.0, 0.3, 0.8], [0.0, 0.0, 0.2]),
        );
        let f = grasp_frame(&w, 0, DVec3::ZERO);
        // The bearing is atan2(0.3, 1) = 0.29 rad: the box's own +x face
        // (yaw 0.2) is the nearest, so the frame is the box's.
        assert!(f.angle_to(&w.objects[0].pose) < 1e-9);
        // Seen from the +y side, the frame turns a quarter: x = box's -y.
        let f = grasp_frame(&w, 0, DVec3::new(1.0, 3.0, 0.0));
        let x = f.q * DVec3::X;
        let box_y = w.objects[0].pose.q * DVec3::Y;
        assert!((x + box_y).length() < 1e-9);
    }

    fn geometry(spec: ShapeSpec) -> Geometry {
        Geometry::new(vec![primitive_part(&spec, &Pose::IDENTITY).unwrap()])
    }

    fn names(gs: &[Grasp]) -> Vec<&str> {
        gs.iter().map(|g| g.name.name()).collect()
    }

    #[test]
    fn narrow_cylinders_and_boxes_get_side_grasps_anything_a_top_one() {
        let cup = derived(&geometry(ShapeSpec::Cylinder(0.04, 0.1)));
        assert_eq!(names(&cup), ["front", "left_side", "right_side", "top"]);
        // At mid-height on the axis; the top grasp 2 cm below the rim,
        // approaching straight down.
        assert!(cup[0].pose.t.length() < 1e-6);
        assert!((cup[3].pose.t - DVec3::new(0.0, 0.0, 0.03)).length() < 1e-6);
        assert!((cup[3].pose.q * DVec3::X - DVec3::NEG_Z).length() < 1e-9);
        let milk = derived(&geometry(ShapeSpec::Box(0.07, 0.07, 0.2)));
        assert_eq!(names(&milk), ["front", "left_side", "right_side", "top"]);
        // Too wide one way: a box can be turned a quarter to face the
        // robot, so both horizontal sides must fit.
        let cereal = derived(&geometry(ShapeSpec::Box(0.06, 0.19, 0.29)));
        assert_eq!(names(&cereal), ["top"]);
        let plate = derived(&geometry(ShapeSpec::Cylinder(0.12, 0.02)));
        assert_eq!(names(&plate), ["top"]);
        // Thin: the top grasp holds at half the height, not above it.
        assert!((plate[0].pose.t.z - 0.0).abs() < 1e-6);
        let ball = derived(&geometry(ShapeSpec::Sphere(0.03)));
        assert_eq!(names(&ball), ["top"]);
    }

    #[test]
    fn pre_grasp_is_behind_along_the_approach() {
        let g = Grasp {
            name: Atom::new("top"),
            // Approach straight down: tool x = world -z.
            pose: Pose::new(
                DVec3::new(0.0, 0.0, 0.05),
                DQuat::from_rotation_y(FRAC_PI_2),
            ),
            pre_offset: 0.1,
        };
        let (gp, pp) = world_grasp(&Pose::from_xyz(0.0, 0.0, 1.0), &g);
        assert!((gp.t - DVec3::new(0.0, 0.0, 1.05)).length() < 1e-9);
        assert!((pp.t - DVec3::new(0.0, 0.0, 1.15)).length() < 1e-9);
    }
}
