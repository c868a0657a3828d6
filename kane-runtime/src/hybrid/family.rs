//! One robot's family of modules: the free one and its named contact sets, checked to be the
//! same robot, with each set's speeds and parameters mapped onto the family's by name.

use super::HybridError;
use crate::model::{EvalError, Model};
use crate::support::{fixed, fixed_mut};
use crate::typed::{ContactForces, ForwardKinematics, Impact, MassMatrix, Precision};
use std::boxed::Box;
use std::vec;
use std::vec::Vec;

/// What the runtime asks of the free module, on slices (its typed traits, sizes erased).
trait FreeFunctions {
    fn model(&self) -> &dyn Model;
    /// Each frame's origin in the world, `[x, y, z]` per frame of `frames`.
    fn origins(&self, t: f64, q: &[f64], p: &[f64], frames: &[usize], out: &mut [[f64; 3]]) -> Result<(), EvalError>;
    /// `u^T M u / 2`, `u` in the free module's speed order.
    fn kinetic_energy(&self, t: f64, q: &[f64], u: &[f64], p: &[f64]) -> Result<f64, EvalError>;
}

/// The free module at its own sizes.
struct TypedFree<M, const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NF: usize>(M);

impl<M, const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NF: usize> FreeFunctions
    for TypedFree<M, NQ, NU, NP, NW, NF>
where
    M: Model + ForwardKinematics<NQ, NU, NP, NW, NF> + MassMatrix<NQ, NU, NP, NW> + Precision<Real = f64>,
{
    fn model(&self) -> &dyn Model {
        &self.0
    }

    fn origins(&self, t: f64, q: &[f64], p: &[f64], frames: &[usize], out: &mut [[f64; 3]]) -> Result<(), EvalError> {
        let mut poses = [[0.0; 12]; NF];
        self.0.forward_kinematics_into(t, fixed(q, "q")?, fixed(p, "p")?, &mut poses)?;
        for (o, &f) in out.iter_mut().zip(frames) {
            o.copy_from_slice(&poses[f][..3]);
        }
        Ok(())
    }

    fn kinetic_energy(&self, t: f64, q: &[f64], u: &[f64], p: &[f64]) -> Result<f64, EvalError> {
        let mut m = [[0.0; NU]; NU];
        self.0.mass_matrix_into(t, fixed(q, "q")?, fixed(p, "p")?, &mut m)?;
        let u: &[f64; NU] = fixed(u, "u")?;
        let quadratic: f64 = (0..NU).map(|i| u[i] * (0..NU).map(|j| m[i][j] * u[j]).sum::<f64>()).sum();
        Ok(0.5 * quadratic)
    }
}

/// What the runtime asks of a contact set's module beyond [`Model`].
trait SetFunctions {
    fn model(&self) -> &dyn Model;
    fn contact_forces(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        p: &[f64],
        w: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError>;
    fn impact(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], out: &mut [f64]) -> Result<(), EvalError>;
}

/// A contact set's module at its own sizes.
struct TypedSet<M, const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NC: usize>(M);

impl<M, const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NC: usize> SetFunctions
    for TypedSet<M, NQ, NU, NP, NW, NC>
where
    M: Model + ContactForces<NQ, NU, NP, NW, NC> + Impact<NQ, NU, NP, NW, NC> + Precision<Real = f64>,
{
    fn model(&self) -> &dyn Model {
        &self.0
    }

    fn contact_forces(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        p: &[f64],
        w: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        let (q, u, p, w) = (fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed(w, "w")?);
        self.0.contact_forces_into(t, q, u, p, w, fixed_mut(out, "out")?)
    }

    fn impact(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        self.0.impact_into(t, fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed_mut(out, "out")?)
    }
}

/// The robot free of the ground: its flight phase, and the kinematics and mass matrix every
/// set's events and energies are computed with.
pub struct FreeModel {
    name: &'static str,
    frames: &'static [&'static str],
    functions: Box<dyn FreeFunctions>,
}

impl FreeModel {
    /// The free module `model` (its `Model` impl, forward kinematics and mass matrix), named
    /// `name` as a set, and its `FRAMES`.
    ///
    /// # Errors
    /// [`HybridError::Size`] when `frames` is not one name per frame of the kinematics.
    pub fn new<M, const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NF: usize>(
        name: &'static str,
        model: M,
        frames: &'static [&'static str],
    ) -> Result<Self, HybridError>
    where
        M: Model + ForwardKinematics<NQ, NU, NP, NW, NF> + MassMatrix<NQ, NU, NP, NW> + Precision<Real = f64> + 'static,
    {
        if frames.len() != NF {
            return Err(HybridError::Size { what: "frames", expected: NF, found: frames.len() });
        }
        Ok(FreeModel { name, frames, functions: Box::new(TypedFree::<M, NQ, NU, NP, NW, NF>(model)) })
    }
}

/// A robot held by named point contacts on the ground: a module generated for the set
/// (`kane derive --urdf .. --floating --contacts FL_FOOT,HR_FOOT --contact-set NAME`).
pub struct ContactSet {
    name: &'static str,
    contacts: &'static [&'static str],
    functions: Box<dyn SetFunctions>,
}

impl ContactSet {
    /// The set `name` of `model`, held by `contacts` (its `CONTACTS`) whose forces have
    /// `sizes` components each (its `CONTACT_SIZES`).
    ///
    /// # Errors
    /// [`HybridError::Size`] when the lists disagree with each other or with the module's
    /// number of force components; [`HybridError::NotAPointContact`] for a 6-D contact.
    pub fn new<M, const NQ: usize, const NU: usize, const NP: usize, const NW: usize, const NC: usize>(
        name: &'static str,
        model: M,
        contacts: &'static [&'static str],
        sizes: &'static [usize],
    ) -> Result<Self, HybridError>
    where
        M: Model + ContactForces<NQ, NU, NP, NW, NC> + Impact<NQ, NU, NP, NW, NC> + Precision<Real = f64> + 'static,
    {
        if sizes.len() != contacts.len() {
            return Err(HybridError::Size { what: "sizes", expected: contacts.len(), found: sizes.len() });
        }
        if let Some(k) = sizes.iter().position(|&s| s != 3) {
            return Err(HybridError::NotAPointContact { set: name, contact: contacts[k], size: sizes[k] });
        }
        if 3 * contacts.len() != NC {
            return Err(HybridError::Size {
                what: "contacts (3 force components each)",
                expected: NC,
                found: 3 * contacts.len(),
            });
        }
        Ok(ContactSet { name, contacts, functions: Box::new(TypedSet::<M, NQ, NU, NP, NW, NC>(model)) })
    }
}

/// Where a set's parameter comes from.
#[derive(Clone, Copy, Debug)]
pub(super) enum Source {
    /// The free model's parameter of this index.
    Shared(usize),
    /// Coordinate `axis` (0, 1, 2: x, y, z) of the anchor of the family's contact `contact`.
    Anchor { contact: usize, axis: usize },
}

/// One set of the family, resolved against the free model.
pub(super) struct Member {
    pub(super) name: &'static str,
    /// The family's contacts (indices) that hold this set, in the module's order.
    pub(super) contacts: Vec<usize>,
    /// `perm[i]`: the position in this module's `u` of the family's speed `i`.
    pub(super) perm: Vec<usize>,
    pub(super) params: Vec<Source>,
    functions: Option<Box<dyn SetFunctions>>,
}

/// A robot's free module and its contact sets, the same robot in each (coordinates, inputs
/// and speeds by name), with every contact a frame of the free module.
pub struct Family {
    free: FreeModel,
    /// Member 0 is the free model; then the sets in the order given.
    pub(super) members: Vec<Member>,
    /// Every contact of any set, in order of first appearance.
    pub(super) contacts: Vec<&'static str>,
    /// Each contact's frame in the free model's kinematics.
    frame_of: Vec<usize>,
}

impl Family {
    /// The family of `free` and `sets`.
    ///
    /// # Errors
    /// [`HybridError::NotTheSameRobot`], [`HybridError::DuplicateSet`],
    /// [`HybridError::UnknownFrame`], [`HybridError::UnknownParameter`].
    pub fn new(free: FreeModel, sets: Vec<ContactSet>) -> Result<Self, HybridError> {
        let fm = free.functions.model();
        let n_params = fm.parameters().len();
        let identity = (0..fm.nu()).collect();
        let flight = Member {
            name: free.name,
            contacts: vec![],
            perm: identity,
            params: (0..n_params).map(Source::Shared).collect(),
            functions: None,
        };
        let mut family = Family { members: vec![flight], contacts: vec![], frame_of: vec![], free };
        for set in sets {
            let member = family.resolve(set)?;
            let same = |m: &Member| m.name == member.name || sorted(&m.contacts) == sorted(&member.contacts);
            if family.members.iter().any(same) {
                return Err(HybridError::DuplicateSet { set: member.name });
            }
            family.members.push(member);
        }
        Ok(family)
    }

    /// `set` checked against the free model, its contacts added to the family's.
    fn resolve(&mut self, set: ContactSet) -> Result<Member, HybridError> {
        let (fm, m) = (self.free.functions.model(), set.functions.model());
        let differ = |what| HybridError::NotTheSameRobot { set: set.name, what };
        if m.coordinates() != fm.coordinates() {
            return Err(differ("coordinates"));
        }
        if m.inputs() != fm.inputs() {
            return Err(differ("inputs"));
        }
        let perm: Option<Vec<usize>> = fm.speeds().iter().map(|s| m.speeds().iter().position(|t| t == s)).collect();
        let perm = perm.filter(|_| m.nu() == fm.nu()).ok_or(differ("speeds"))?;
        let mut contacts = Vec::new();
        for &c in set.contacts {
            let frame = self.free.frames.iter().position(|f| *f == c);
            let frame = frame.ok_or(HybridError::UnknownFrame { set: set.name, contact: c })?;
            let k = self.contacts.iter().position(|x| *x == c).unwrap_or_else(|| {
                self.contacts.push(c);
                self.frame_of.push(frame);
                self.contacts.len() - 1
            });
            contacts.push(k);
        }
        let params = m
            .parameters()
            .iter()
            .map(|&name| self.source(set.name, set.contacts, &contacts, name))
            .collect::<Result<_, _>>()?;
        Ok(Member { name: set.name, contacts, perm, params, functions: Some(set.functions) })
    }

    /// Where a set's parameter `name` comes from: `<contact>_x|_y|_z` of one of its contacts,
    /// else the free model's parameter of that name.
    fn source(
        &self,
        set: &'static str,
        names: &[&str],
        ids: &[usize],
        name: &'static str,
    ) -> Result<Source, HybridError> {
        for (c, &k) in names.iter().zip(ids) {
            let axis = name.strip_prefix(c).and_then(|rest| ["_x", "_y", "_z"].iter().position(|a| *a == rest));
            if let Some(axis) = axis {
                return Ok(Source::Anchor { contact: k, axis });
            }
        }
        let free = self.free.functions.model().parameters();
        free.iter().position(|p| *p == name).map(Source::Shared).ok_or(HybridError::UnknownParameter { set, name })
    }

    /// The free model (member 0's module).
    pub fn free_model(&self) -> &dyn Model {
        self.free.functions.model()
    }

    /// The sets' names, the free model's first: what [`HybridRecord::set`](super::HybridRecord)
    /// indexes.
    pub fn set_names(&self) -> Vec<&'static str> {
        self.members.iter().map(|m| m.name).collect()
    }

    /// Every contact of the family, in order of first appearance among the sets.
    pub fn contacts(&self) -> &[&'static str] {
        &self.contacts
    }

    /// The index of the set named `name`.
    pub fn set_index(&self, name: &str) -> Option<usize> {
        self.members.iter().position(|m| m.name == name)
    }

    /// The index of the set held by exactly `contacts` (family indices, any order).
    pub(super) fn set_with(&self, contacts: &[usize]) -> Option<usize> {
        let want = sorted(contacts);
        self.members.iter().position(|m| sorted(&m.contacts) == want)
    }

    /// Member `k`'s module.
    pub(super) fn model(&self, k: usize) -> &dyn Model {
        match &self.members[k].functions {
            Some(f) => f.model(),
            None => self.free.functions.model(),
        }
    }

    /// Member `k`'s contact forces (3 per contact, world axes); nothing for the free model.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn contact_forces(
        &self,
        k: usize,
        t: f64,
        q: &[f64],
        u: &[f64],
        p: &[f64],
        w: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        match &self.members[k].functions {
            Some(f) => f.contact_forces(t, q, u, p, w, out),
            None => Ok(()),
        }
    }

    /// Member `k`'s plastic impact (speeds in its own order); the free model's is no change.
    pub(super) fn impact(
        &self,
        k: usize,
        t: f64,
        q: &[f64],
        u: &[f64],
        p: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        match &self.members[k].functions {
            Some(f) => f.impact(t, q, u, p, out),
            None => {
                out.copy_from_slice(u);
                Ok(())
            }
        }
    }

    /// The world positions of every family contact's frame origin.
    pub(super) fn contact_origins(&self, t: f64, q: &[f64], p: &[f64], out: &mut [[f64; 3]]) -> Result<(), EvalError> {
        self.free.functions.origins(t, q, p, &self.frame_of, out)
    }

    /// `u^T M u / 2` at `u` in the family's (the free model's) speed order.
    pub fn kinetic_energy(&self, t: f64, q: &[f64], u: &[f64], p: &[f64]) -> Result<f64, EvalError> {
        self.free.functions.kinetic_energy(t, q, u, p)
    }
}

fn sorted(v: &[usize]) -> Vec<usize> {
    let mut v = v.to_vec();
    v.sort_unstable();
    v
}
