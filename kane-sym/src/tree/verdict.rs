//! One verdict per robot: the checks every form runs before it derives anything.
//!
//! The dense form ([`Tree::system`]) and the recursive one ([`Tree::derive`]) must accept
//! and refuse the same trees (and URDF files) with the same error, naming the link or joint
//! at fault. So neither decides on its own: both call [`Tree::check`] first, which checks
//! - each inertial element's mass (never negative), and each moving rigid body's mass and
//!   inertia, its links welded by fixed joints merged ([`super::mass::unphysical`]: an inertia
//!   without mass, one that is not positive semi-definite or breaks the triangle inequality);
//! - that every movable joint carries mass, and that a fixed base has one at least;
//! - the mass matrix itself, evaluated in `f64` at a few pseudo-random configurations (the
//!   same in every run): its entries and gravity's must be finite and at most `sqrt(f64::MAX)`
//!   (1.3e154: the generated solve multiplies two entries, so a mass of `1e308` overflows it),
//!   its diagonal at least `sqrt(f64::MIN_POSITIVE)` (a mass of `1e-170` underflows it),
//!   and it must be regular at one of them at least. A
//!   matrix singular at *every* sample is singular everywhere (a link whose centre of mass is
//!   on its joint's axis with no inertia about it, a massless link between collinear joints, a
//!   massless floating base), up to the chance that every sample hits a special configuration,
//!   which generic values make negligible. The error names the motion that moves no mass and
//!   the joint it is found at.
//!
//! The mass matrix is the recursive form's (composite inertias), computed in `f64` at each
//! sample by the same spatial algebra the generated code is built with (`spatial.rs`, over
//! [`Real`](super::spatial::Real)); it equals the dense form's `Q` (the tests check this on
//! every committed robot). (What is a URDF file's own, `<mimic>` and Coulomb friction, the
//! importer refuses before the tree is built; names and depths are checked as the tree is.)

use super::ltdl::{TreeMatrix, factor};
use super::model::{JointType, Tree};
use super::recursive::mass_and_gravity;
use super::spatial::Real;
use crate::error::{KaneError, Result};
use kane_codegen::{Var, VarKind};

/// Samples of the configuration; the mass matrix must be singular at every one to be refused.
const SAMPLES: usize = 3;

/// The largest magnitude an entry of the mass matrix or of gravity's forces may have at a
/// sample: `sqrt(f64::MAX)` (1.3e154), since the generated solve multiplies two entries (and
/// the bias squares speeds) where one this large would overflow to infinity.
const LARGEST: f64 = 1.340_780_792_994_259_7e154;

/// The smallest a nonzero diagonal entry of the mass matrix may be: `sqrt(f64::MIN_POSITIVE)`
/// (1.5e-154), since the generated solve multiplies two entries (a closed form's determinant)
/// where smaller ones would underflow to zero.
const SMALLEST: f64 = 1.491_668_146_240_041_3e-154;

impl Tree {
    /// Refuse the tree, naming the link or joint, if any form would: every check of the
    /// module's documentation, in order. `Ok` means [`Tree::system`] and [`Tree::derive`]
    /// accept it.
    pub fn check(&self) -> Result<()> {
        self.check_inertials()?;
        self.check_moves_mass()?;
        if !self.floating && self.movable().next().is_none() {
            return Err(self.error(
                format!("robot `{}`", self.title),
                "has no movable joint: on a fixed base nothing moves (import it with a floating base)",
            ));
        }
        let bodies = self.bodies();
        self.check_bodies(&bodies)?;
        self.check_mass_matrix(bodies)
    }

    /// No inertial element has a negative mass. (The rest of what makes an inertia a body's
    /// is checked on the rigid bodies the fixed joints weld together: a dummy link's inertia
    /// of `1e-6` on every entry, common in files from elsewhere, is no body's, but welded to a
    /// trunk it changes the trunk's by a hair.)
    fn check_inertials(&self) -> Result<()> {
        for link in &self.links {
            if let Some(m) = link.inertial.as_ref().map(|i| i.mass.approx).filter(|m| *m < 0.0) {
                return Err(self.error(format!("link `{}`", link.name), format!("the mass {m} is negative")));
            }
        }
        Ok(())
    }

    /// Every movable joint must carry mass: a link with nothing massive at or beyond it would
    /// make the mass matrix singular.
    fn check_moves_mass(&self) -> Result<()> {
        let massive = |l: usize| self.links[l].inertial.as_ref().is_some_and(|i| i.mass.approx > 0.0);
        // Joints in reverse order: each subtree is summed before its parent.
        let mut carries: Vec<bool> = (0..self.links.len()).map(massive).collect();
        for j in self.joints.iter().rev() {
            carries[j.parent] |= carries[j.child];
        }
        for joint in &self.joints {
            if joint.kind != JointType::Fixed && !carries[joint.child] {
                return Err(self.error(
                    format!("joint `{}`", joint.name),
                    format!(
                        "moves nothing massive: link `{}` and every link beyond it have no mass (the mass matrix would be singular)",
                        self.links[joint.child].name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Every moving rigid body (links welded by fixed joints, merged) has a body's mass and
    /// inertia ([`super::mass::unphysical`]), named by its links.
    fn check_bodies(&self, bodies: &super::bodies::Bodies) -> Result<()> {
        let floating = self.floating;
        let mut g = kane_codegen::Graph::new();
        let mut values = vec![];
        for props in bodies.mass.iter().skip(usize::from(!floating)) {
            let [r0, r1, r2] = &props.inertia;
            let atoms = [&props.mass, &r0[0], &r0[1], &r0[2], &r1[1], &r1[2], &r2[2]];
            let ids = atoms.map(|a| a.node(&mut g)).into_iter().collect::<Result<Vec<_>>>()?;
            let v = g.eval(&ids, &|_| f64::NAN);
            values.push((v[0], [v[1], v[2], v[3], v[4], v[5], v[6]]));
        }
        let scale = values.iter().flat_map(|(_, i)| [i[0], i[3], i[5]]).fold(0.0, |a: f64, b| a.max(b.abs()));
        for (k, (m, inertia)) in values.into_iter().enumerate() {
            let b = k + usize::from(!floating);
            let Some(why) = super::mass::unphysical(m, inertia, scale) else { continue };
            let links: Vec<String> = bodies.links.iter().filter(|l| l.1 == b).map(|l| format!("`{}`", l.0)).collect();
            let at = match links.as_slice() {
                [one] => format!("link {one}"),
                [first, rest @ ..] => format!("link {first} (with {}, welded to it)", rest.join(", ")),
                [] => "a body without links".into(),
            };
            return Err(self.error(at, why));
        }
        Ok(())
    }

    /// The mass matrix and gravity finite at every sample, and the mass matrix regular at one.
    fn check_mass_matrix(&self, bodies: super::bodies::Bodies) -> Result<()> {
        let floating = self.floating;
        let quaternions = bodies.unit_norm();
        let tree = mass_and_gravity(bodies)?;
        let (n, speeds, nq) = (tree.n, &tree.speeds, tree.nq);
        let mut first = None;
        for sample in 0..SAMPLES {
            // Coordinates in ±1.5 rad or m, each unit quaternion made unit, speeds and inputs
            // generic.
            let q: Vec<f64> = (0..nq)
                .map(|index| crate::regularity::generic_value(Var { kind: VarKind::Coordinate, index }, sample))
                .collect();
            let q = normalized(q, &quaternions);
            let value = |v: Var| match v.kind {
                VarKind::Coordinate => q[v.index],
                _ => crate::regularity::generic_value(v, sample),
            };
            let (mass, gravity) = tree.at(&value)?;
            if let Some(v) = mass.kept().iter().find(|v| !(v.abs() <= LARGEST)) {
                return Err(self.overflow("the mass matrix", *v));
            }
            if let Some(v) = gravity.iter().find(|v| !(v.abs() <= LARGEST)) {
                return Err(self.overflow("gravity's generalized forces", *v));
            }
            // A zero diagonal is a speed that moves no mass: the singular case below.
            if let Some(k) = (0..n).find(|&k| mass.get(k, k) > 0.0 && mass.get(k, k) < SMALLEST) {
                return Err(self.underflow(k, mass.get(k, k), floating));
            }
            let mut factors = mass.clone();
            factor(&mut Real, &mut factors);
            match singular(&mass, &factors) {
                None => return Ok(()),
                Some(k) => {
                    first.get_or_insert((factors, k));
                }
            }
        }
        // Singular at every sample: the motion that moves no mass, from the factors.
        let (factors, k) = first.expect("set at sample 0");
        let null = null_motion(&factors, k);
        let lead = null.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).map_or(0, |(k, _)| k);
        let at = self.speed_place(lead, floating);
        let problem = format!(
            "the mass matrix is singular at every configuration: the motion `{}` moves no mass (a link whose \
             centre of mass lies on its joint's axis with no inertia about it, a massless link between \
             collinear joints, or a massless floating base)",
            crate::regularity::combination(&null, speeds)
        );
        Err(self.error(at, problem))
    }

    /// `joint \`name\`` for speed `k` of the recursive form's order (a free base's six first).
    fn speed_place(&self, k: usize, floating: bool) -> String {
        let base = if floating { 6 } else { 0 };
        if k < base {
            return format!("the floating base (link `{}`)", self.links[0].name);
        }
        let mut j = self.movable().flat_map(|j| std::iter::repeat_n(j, self.joints[j].kind.speeds()));
        let j = j.nth(k - base).expect("each movable joint's speeds");
        format!("joint `{}`", self.joints[j].name)
    }

    /// The error for a mass matrix or gravity beyond [`LARGEST`], naming the link with the
    /// largest inertial value.
    fn overflow(&self, what: &str, value: f64) -> KaneError {
        let largest = |l: &super::model::Link| {
            l.inertial
                .as_ref()
                .map_or(0.0, |i| std::iter::once(&i.mass).chain(&i.inertia).map(|v| v.approx.abs()).fold(0.0, f64::max))
        };
        let link = self.links.iter().max_by(|a, b| largest(a).total_cmp(&largest(b)));
        let link = link.expect("a robot has links");
        let problem = format!(
            "{what} overflows f64 in the generated code: it reaches {value:e}, beyond sqrt(f64::MAX) = 1.3e154, and \
             the solve multiplies two such entries (the largest inertial value is this link's {:e})",
            largest(link)
        );
        self.error(format!("link `{}`", link.name), problem)
    }

    /// The error for a diagonal entry of the mass matrix below [`SMALLEST`], at speed `k`.
    fn underflow(&self, k: usize, value: f64, floating: bool) -> KaneError {
        let problem = format!(
            "its entry of the mass matrix is {value:e}, below sqrt(f64::MIN_POSITIVE) = 1.5e-154: the \
             generated solve multiplies two such entries, which would underflow to zero (masses and \
             inertias this small need other units)"
        );
        self.error(self.speed_place(k, floating), problem)
    }
}

/// The coordinates `q` with each group of `groups` (a unit quaternion's four) divided by its
/// norm: what `regularity::generic_value_on` gives one by one, for every coordinate
/// at once (a fan of a thousand ball joints has a thousand groups).
fn normalized(mut q: Vec<f64>, groups: &[Vec<usize>]) -> Vec<f64> {
    for group in groups {
        let norm = group.iter().map(|&i| q[i] * q[i]).sum::<f64>().sqrt();
        group.iter().for_each(|&i| q[i] /= norm);
    }
    q
}

/// The first speed (from the leaves) whose pivot vanishes, if the symmetric positive
/// semi-definite `m` (with the sparsity of a tree) is singular: `factors` are its tree
/// `L^T D L` factorization, the one the generated `u'` solves with ([`factor`]), and every
/// pivot must be above `RELATIVE_PIVOT` of its diagonal entry. The ratio is the pivot of the
/// unit-diagonal scaled matrix, which `regularity` tests against the same bound. (A vanishing
/// pivot makes the ones after it, nearer the root, not finite; the first in elimination order
/// is the one named.)
fn singular(m: &TreeMatrix<f64>, factors: &TreeMatrix<f64>) -> Option<usize> {
    (0..m.len()).rev().find(|&k| !(factors.get(k, k) > crate::regularity::RELATIVE_PIVOT * m.get(k, k)))
}

/// The motion that moves no mass where speed `k`'s pivot vanishes first: `x` with `L x = e_k`
/// (`L` the unit factor, entries at each speed's ancestors), so `M x = L^T D e_k`, which is
/// zero as `D_k` is. `x` is zero but at `k` and the speeds below it, whose rows of `L` were
/// eliminated before `k` and are finite; scaled to a largest entry of 1.
fn null_motion(factors: &TreeMatrix<f64>, k: usize) -> Vec<f64> {
    let n = factors.len();
    let mut x = vec![0.0; n];
    x[k] = 1.0;
    for i in k + 1..n {
        let mut sum = 0.0;
        let mut j = factors.parent(i);
        while let Some(jj) = j.filter(|&jj| jj >= k) {
            sum += factors.get(i, jj) * x[jj];
            j = factors.parent(jj);
        }
        x[i] = -sum;
    }
    let largest = x.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    x.iter().map(|v| v / largest).collect()
}
