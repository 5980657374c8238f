//! The bodies of a world: rigid objects spawned by a KB and articulated
//! models loaded from URDF, with the state that differs between worlds.
//!
//! What never changes after loading (shapes, link trees) sits behind an
//! `Arc` shared by every copy; what a plan changes (poses, joint values,
//! attachments) is plain data copied with the world. That split is what
//! makes `world_copy/2` a few microseconds.

use crate::pose::Pose;
use crate::world::shapes::{Bbox, Geometry};
use crate::world::urdf::ModelDef;
use envision_interpreter::Atom;
use std::sync::Arc;

/// An object attached to a link moves with it: its pose is the link's pose
/// composed with `offset`.
#[derive(Clone, Copy, Debug)]
pub struct Attachment {
    /// The model holding it.
    pub model: Atom,
    /// The link index in that model.
    pub link: usize,
    /// The object's pose in the link frame.
    pub offset: Pose,
}

/// A rigid object.
#[derive(Clone)]
pub struct Object {
    /// Its name (the object reference).
    pub name: Atom,
    /// Its type (`mug`, `plate`, ...).
    pub otype: Atom,
    /// What it is made of.
    pub geometry: Arc<Geometry>,
    /// The shape term it was spawned with, kept for renderers and listings.
    pub shape: Arc<envision_interpreter::FlatTerm>,
    /// Its pose when not attached.
    pub pose: Pose,
    /// Static objects never move in simulation.
    pub is_static: bool,
    /// Mass, kilograms.
    pub mass: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
    /// RGB colour, 0..1.
    pub color: [f64; 3],
    /// Set while held by a link.
    pub attached: Option<Attachment>,
}

impl Object {
    /// A free (not static, not attached) object of 1 kg, friction 0.5,
    /// grey, spawned from no shape term: what tests and generated scenes
    /// start from, changing the fields they care about.
    pub fn new(name: Atom, otype: Atom, geometry: Arc<Geometry>, pose: Pose) -> Object {
        Object {
            name,
            otype,
            geometry,
            shape: Arc::new(envision_interpreter::FlatTerm::default()),
            pose,
            is_static: false,
            mass: 1.0,
            friction: 0.5,
            color: [0.5; 3],
            attached: None,
        }
    }
}

/// A model's state saved by [`Model::state`].
pub struct ModelState {
    def: Arc<ModelDef>,
    base: Pose,
    joints: Vec<f64>,
    links: Vec<Pose>,
}

/// An articulated model placed in a world.
#[derive(Clone)]
pub struct Model {
    /// Its name in this world.
    pub name: Atom,
    /// The loaded file (shared).
    pub def: Arc<ModelDef>,
    /// Pose of the root link.
    pub base: Pose,
    /// One value per joint (fixed and mimic joints' entries unused).
    pub joints: Vec<f64>,
    /// World pose of every link, kept up to date with `base` and `joints`
    /// (reads are far more frequent than writes).
    pub links: Vec<Pose>,
}

impl Model {
    /// A model at `base` with every joint at 0 (clamped into its limits).
    pub fn new(name: Atom, def: Arc<ModelDef>, base: Pose) -> Model {
        let joints: Vec<f64> = def
            .joints
            .iter()
            .map(|j| {
                if j.limited() {
                    0.0f64.clamp(j.lower, j.upper)
                } else {
                    0.0
                }
            })
            .collect();
        let links = def.forward_kinematics(&base, &joints);
        Model {
            name,
            def,
            base,
            joints,
            links,
        }
    }

    /// Recompute the link poses after a change of base or joints.
    pub fn update(&mut self) {
        self.links = self.def.forward_kinematics(&self.base, &self.joints);
    }

    /// [`Model::update`] after a change of the joints `changed` alone: only
    /// the links below them (and below the joints that mimic them) are
    /// recomputed, the same arithmetic from the same parents, so the poses
    /// are those `update` gives (a head turned costs the head's links, not
    /// the robot's).
    pub fn update_joints(&mut self, changed: &[usize]) {
        let def = &self.def;
        let mut dirty = vec![false; def.links.len()];
        for &j in &def.order {
            let jd = &def.joints[j];
            let moved = changed.contains(&j)
                || jd.mimic.is_some_and(|(src, _, _)| changed.contains(&src))
                || dirty[jd.parent];
            if moved {
                dirty[jd.child] = true;
            }
        }
        def.forward_kinematics_of(&mut self.links, &self.joints, |l| dirty[l]);
    }

    /// What the model is now (its file, base, joints and links), to come
    /// back to on backtracking without recomputing the links.
    pub fn state(&self) -> ModelState {
        ModelState {
            def: self.def.clone(),
            base: self.base,
            joints: self.joints.clone(),
            links: self.links.clone(),
        }
    }

    /// After a change was undone: the links of `before` when the model's
    /// file, base and joints are those of `before` again (to the bit), so
    /// its links are too; otherwise (something not undone changed the
    /// model meanwhile) the links recomputed.
    pub fn restore_links(&mut self, before: ModelState) {
        let same = Arc::ptr_eq(&self.def, &before.def)
            && self.base == before.base
            && self.joints.len() == before.joints.len()
            && self
                .joints
                .iter()
                .zip(&before.joints)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        if same {
            self.links = before.links;
        } else {
            self.update();
        }
    }

    /// The box around every link with collision geometry.
    pub fn world_box(&self) -> Bbox {
        let mut b = Bbox::EMPTY;
        for (k, l) in self.def.links.iter().enumerate() {
            if let Some(g) = &l.geometry {
                b = b.merged(&g.world_box(&self.links[k]));
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::chain::tests::kb_pr2;

    /// Undoing a change puts back the saved links only when base and
    /// joints are back where they were: then they equal a fresh forward
    /// kinematics; after a change that was not undone, they are recomputed.
    #[test]
    fn restored_links_are_those_of_the_restored_joints() {
        let def = kb_pr2();
        let mut md = Model::new(Atom::new("pr2"), def.clone(), Pose::IDENTITY);
        let moving: Vec<usize> = (0..def.joints.len())
            .filter(|&j| def.joints[j].limited())
            .take(6)
            .collect();
        assert!(moving.len() == 6);
        for keep_other in [false, true] {
            let before = md.state();
            let old = md.joints[moving[0]];
            md.joints[moving[0]] = old + 0.2;
            md.update();
            if keep_other {
                // A change nobody undoes (a non-backtrackable write).
                md.joints[moving[5]] += 0.1;
                md.update();
            }
            md.joints[moving[0]] = old;
            md.restore_links(before);
            let fresh = def.forward_kinematics(&md.base, &md.joints);
            assert_eq!(md.links, fresh, "keep_other {keep_other}");
        }
    }

    /// Recomputing the links below the changed joints gives every link the
    /// pose a full recomputation gives, to the bit, whichever joints change
    /// (mimic joints and their sources included); a change left out of the
    /// list leaves its links stale, so the check can fail.
    #[test]
    fn updating_the_changed_joints_equals_updating_all() {
        let def = kb_pr2();
        let mut rng = envision_interpreter::library::system::Rng::seeded(5);
        let mut md = Model::new(
            Atom::new("pr2"),
            def.clone(),
            Pose::from_xyz(0.4, -1.0, 0.0),
        );
        let movable: Vec<usize> = (0..def.joints.len())
            .filter(|&j| def.joints[j].limited() || def.joints[j].mimic.is_some())
            .collect();
        assert!(def.joints.iter().any(|j| j.mimic.is_some()));
        let mut stale = 0;
        for round in 0..60 {
            let changed: Vec<usize> = (0..1 + round % 4)
                .map(|_| movable[(rng.float() * movable.len() as f64) as usize % movable.len()])
                .collect();
            for &j in &changed {
                let jd = &def.joints[j];
                md.joints[j] = jd.lower + rng.float() * (jd.upper - jd.lower).min(6.0);
            }
            let mut partial = md.clone();
            partial.update_joints(&changed);
            md.update();
            assert_eq!(partial.links, md.links, "round {round}: {changed:?}");
            // Leave the last one out: its links keep their old poses.
            let j = changed[changed.len() - 1];
            md.joints[j] += 0.3;
            let mut wrong = md.clone();
            wrong.update_joints(&changed[..changed.len() - 1]);
            md.update();
            stale += usize::from(wrong.links != md.links);
        }
        assert!(stale > 25, "{stale}");
    }
}
