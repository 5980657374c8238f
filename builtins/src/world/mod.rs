//! The world database: objects, articulated models and the worlds that hold
//! them.
//!
//! A [`World`] is a value: the objects and models it holds, their poses,
//! joint values and attachments. It is copy-on-write at two levels: the
//! list of objects (and of models) is one `Arc`, and each object (each
//! model's state) is another, so `Clone` (what `world_copy/2` and every
//! timeline snapshot do) is two reference-count increments, and the first
//! write after a copy copies the list of pointers and the one object or
//! model it changes, never the others, the link trees or the shapes.
//! Writes go through [`World::object_mut`], [`World::model_mut`] and the
//! other `&mut self` methods, which do the copying (`Arc::make_mut`).
//! An engine keeps its worlds in a [`snapshots::WorldState`] (`m.ext`),
//! names them with `'$world'(N)` handles, and has one current world that
//! the predicates without a `W` argument use. The world frame is
//! right-handed with z up; gravity is -z.

pub mod meshes;
pub mod objects;
pub mod shapes;
pub mod snapshots;
pub mod urdf;

use crate::pose::Pose;
use envision_interpreter::Atom;
use objects::{Model, Object};
use shapes::{Bbox, Geometry};
use std::sync::Arc;

/// A world: everything that is somewhere.
///
/// The fields are public to read (`w.objects[i].pose`, `w.models.iter()`);
/// to change a world use the `&mut self` methods, which copy only what is
/// shared with another world.
#[derive(Clone, Default)]
pub struct World {
    /// Rigid objects, in spawn order (shared between copies until written).
    pub objects: Arc<Vec<Arc<Object>>>,
    /// Articulated models, in load order (shared between copies until
    /// written).
    pub models: Arc<Vec<Arc<Model>>>,
}

/// What an object reference names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// A spawned object.
    Object(usize),
    /// A whole model (by its name).
    Model(usize),
    /// One link of a model: `link(Model, Link)`.
    Link(usize, usize),
}

/// Something with collision geometry: a spawned object or a link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum BodyId {
    /// A spawned object.
    Object(usize),
    /// A link (model index, link index).
    Link(usize, usize),
}

impl World {
    /// A world of these objects and models.
    pub fn from_parts(objects: Vec<Object>, models: Vec<Model>) -> World {
        World {
            objects: Arc::new(objects.into_iter().map(Arc::new).collect()),
            models: Arc::new(models.into_iter().map(Arc::new).collect()),
        }
    }

    /// Object `i`, to change it: copied first if another world shares it.
    pub fn object_mut(&mut self, i: usize) -> &mut Object {
        Arc::make_mut(&mut Arc::make_mut(&mut self.objects)[i])
    }

    /// Model `k`'s state, to change it: copied first if another world
    /// shares it (the link tree, `def`, stays shared).
    pub fn model_mut(&mut self, k: usize) -> &mut Model {
        Arc::make_mut(&mut Arc::make_mut(&mut self.models)[k])
    }

    /// Add an object at the end.
    pub fn push_object(&mut self, o: Object) {
        Arc::make_mut(&mut self.objects).push(Arc::new(o));
    }

    /// Add a model at the end.
    pub fn push_model(&mut self, md: Model) {
        Arc::make_mut(&mut self.models).push(Arc::new(md));
    }

    /// Take object `i` out (later objects move down one index).
    pub fn remove_object(&mut self, i: usize) {
        Arc::make_mut(&mut self.objects).remove(i);
    }

    /// Do two worlds share object `i` (no copy made since)? For tests and
    /// benchmarks of the copy-on-write.
    pub fn shares_object(&self, other: &World, i: usize) -> bool {
        match (self.objects.get(i), other.objects.get(i)) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }

    /// Do two worlds share model `k`'s state?
    pub fn shares_model(&self, other: &World, k: usize) -> bool {
        match (self.models.get(k), other.models.get(k)) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }

    /// The object called `name`.
    pub fn find_object(&self, name: Atom) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }

    /// The model called `name`.
    pub fn find_model(&self, name: Atom) -> Option<usize> {
        self.models.iter().position(|o| o.name == name)
    }

    /// Is the name taken by an object or a model?
    pub fn name_taken(&self, name: Atom) -> bool {
        self.find_object(name).is_some() || self.find_model(name).is_some()
    }

    /// An object's world pose (an attached one follows its link).
    pub fn object_pose(&self, i: usize) -> Pose {
        let o = &self.objects[i];
        // An undo can restore an attachment to a model that was removed
        // or replaced since: then the object is where it was last put.
        o.attached
            .and_then(|a| {
                let m = self.find_model(a.model)?;
                Some(self.models[m].links.get(a.link)?.compose(&a.offset))
            })
            .unwrap_or(o.pose)
    }

    /// Move an object. An attached one stays attached: its offset in the
    /// link frame changes instead.
    pub fn set_object_pose(&mut self, i: usize, p: Pose) {
        let link_pose = self.objects[i].attached.and_then(|a| {
            let m = self.find_model(a.model)?;
            self.models[m].links.get(a.link).copied()
        });
        let o = self.object_mut(i);
        match (&mut o.attached, link_pose) {
            (Some(a), Some(lp)) => a.offset = lp.inverse().compose(&p),
            _ => o.pose = p,
        }
    }

    /// The pose of any target (a model's is its base).
    pub fn target_pose(&self, t: Target) -> Pose {
        match t {
            Target::Object(i) => self.object_pose(i),
            Target::Model(m) => self.models[m].base,
            Target::Link(m, l) => self.models[m].links[l],
        }
    }

    /// A body's pose.
    pub fn body_pose(&self, b: BodyId) -> Pose {
        match b {
            BodyId::Object(i) => self.object_pose(i),
            BodyId::Link(m, l) => self.models[m].links[l],
        }
    }

    /// A body's geometry.
    pub fn body_geometry(&self, b: BodyId) -> Option<&Arc<Geometry>> {
        match b {
            BodyId::Object(i) => Some(&self.objects[i].geometry),
            BodyId::Link(m, l) => self.models[m].def.links[l].geometry.as_ref(),
        }
    }

    /// The model a body belongs to (links only).
    pub fn body_model(&self, b: BodyId) -> Option<usize> {
        match b {
            BodyId::Object(_) => None,
            BodyId::Link(m, _) => Some(m),
        }
    }

    /// Every body with geometry: objects first, then links.
    pub fn bodies(&self) -> Vec<BodyId> {
        let links: usize = self.models.iter().map(|md| md.def.links.len()).sum();
        let mut v: Vec<BodyId> = Vec::with_capacity(self.objects.len() + links);
        v.extend((0..self.objects.len()).map(BodyId::Object));
        for (m, md) in self.models.iter().enumerate() {
            for (l, ld) in md.def.links.iter().enumerate() {
                if ld.geometry.is_some() {
                    v.push(BodyId::Link(m, l));
                }
            }
        }
        v
    }

    /// The bodies a target is made of.
    pub fn target_bodies(&self, t: Target) -> Vec<BodyId> {
        match t {
            Target::Object(i) => vec![BodyId::Object(i)],
            Target::Link(m, l) => vec![BodyId::Link(m, l)],
            Target::Model(m) => self.models[m]
                .def
                .links
                .iter()
                .enumerate()
                .filter(|(_, l)| l.geometry.is_some())
                .map(|(l, _)| BodyId::Link(m, l))
                .collect(),
        }
    }

    /// A body's axis-aligned world box.
    pub fn body_box(&self, b: BodyId) -> Bbox {
        match self.body_geometry(b) {
            Some(g) => g.world_box(&self.body_pose(b)),
            None => Bbox::EMPTY,
        }
    }

    /// A target's axis-aligned world box (empty for a geometry-less link).
    pub fn target_box(&self, t: Target) -> Bbox {
        match t {
            Target::Model(m) => self.models[m].world_box(),
            Target::Object(i) => self.body_box(BodyId::Object(i)),
            Target::Link(m, l) => self.body_box(BodyId::Link(m, l)),
        }
    }

    /// Objects attached to model `m` (by name) lose their attachment when
    /// the model goes: they stay where they were.
    pub fn remove_model(&mut self, m: usize) {
        let name = self.models[m].name;
        for i in 0..self.objects.len() {
            if self.objects[i].attached.map(|a| a.model) == Some(name) {
                let p = self.object_pose(i);
                let o = self.object_mut(i);
                o.attached = None;
                o.pose = p;
            }
        }
        Arc::make_mut(&mut self.models).remove(m);
    }
}
