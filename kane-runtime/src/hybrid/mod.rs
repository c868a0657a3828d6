//! Hybrid simulation: one robot under contact sets that change during the motion.
//!
//! A [`Family`] holds one robot generated several times: once free (its flight phase, with
//! the frames' forward kinematics and the mass matrix) and once per named contact set (each
//! module held by its point contacts, with `contact_forces` and the plastic `impact`). The
//! ground is the plane `z = 0` of the world. [`simulate_hybrid`] integrates the active set's
//! equations and switches sets at two kinds of event:
//!
//! - **touchdown**: a foot not in the set reaches the ground, its height (the world `z` of its
//!   frame's origin, from the free module's forward kinematics) crossing zero going down. The
//!   foot is anchored where it is, the set that adds it becomes active, and the speeds jump
//!   by that set's plastic impact `u+ = C (C^T M C)^{-1} C^T M u-` (the generated `impact`);
//!   the kinetic energy `u^T M u / 2` before and after is reported ([`Event`]).
//! - **lift-off**: a stance foot's normal contact force (the `z` component of its force from
//!   the set's `contact_forces`) crosses zero going down; the set without that foot becomes
//!   active, the speeds unchanged (they satisfy the smaller set's constraints already).
//!
//! Both are sign changes, from positive to non-positive, of one event function per contact
//! (its height in swing, its normal force in stance), sampled at the end of every step of at
//! most [`HybridRun::event_gap`]. A sign change is located by bisection on the step
//! ([`events`]): the state at a trial time is the integrator's own solution from the step's
//! start (one shortened step for RK4, an adaptive advance for Dormand–Prince), so the event
//! time is found to the bracket width [`HybridRun::event_tol`] plus what the integrator's
//! error in the state moves the event function by; contacts that cross within one `event_tol`
//! of the located time switch together (a symmetric landing is one event, not four). A
//! stance foot that already pulls the ground when its set becomes active lifts off at once
//! (an event of zero width): a foot's lift-off can unload another's. An event that asks for a
//! set of contacts the family lacks stops the run with [`HybridError::NoContactSet`]. The
//! controller is called at every stage, the inputs zeroed before each call.
//!
//! The state is full order in every set (`q`, and `u` in the free module's speed order, each
//! set's order mapped by name), so switching moves nothing but the speeds at an impact. With
//! every step starting, and every sample recorded, projected onto the active set's
//! constraints ([`crate::project`]), stance feet stay where they landed to round-off.
//!
//! Only point contacts on the ground plane are handled; a set's other parameters than its
//! anchors (`<FOOT>_x`, `_y`, `_z`) are taken by name from the free module's.
//!
//! ```
//! use kane_runtime::hybrid::{ContactSet, Family, FreeModel, HybridRun, simulate_hybrid};
//! use kane_runtime::Method;
//! # use kane_runtime::hybrid::doc_ball as ball;
//! // A point mass dropped from 1 m (`ball::Free`) lands on its one contact (`ball::Held`):
//! // touchdown after sqrt(2 / g) s, the plastic impact takes all its kinetic energy.
//! let family = Family::new(
//!     FreeModel::new("flight", ball::Free, &["P"]).unwrap(),
//!     vec![ContactSet::new("held", ball::Held, &["P"], &[3]).unwrap()],
//! )
//! .unwrap();
//! let run = HybridRun {
//!     q0: vec![0.0, 0.0, 1.0],
//!     u0: vec![0.0; 3],
//!     t_end: 1.0,
//!     samples: 11,
//!     method: Method::Rk4 { dt: 1e-3 },
//!     event_gap: 1e-3,
//!     ..HybridRun::new("flight")
//! };
//! let rec = simulate_hybrid(&family, &run, &|_, _, _, _| {}).unwrap();
//! let landing = &rec.events[0];
//! assert_eq!(landing.touchdown, ["P"]);
//! assert!((landing.t - (2.0 / 9.81f64).sqrt()).abs() < 1e-9);
//! assert!((landing.kinetic_after - 0.0).abs() < 1e-12 && landing.energy_lost() > 4.9);
//! assert_eq!(rec.set_names[*rec.set.last().unwrap()], "held");
//! ```

mod error;
pub mod events;
mod family;
mod phase;
mod run;
mod switch;

#[doc(hidden)]
pub mod doc_ball;

pub use error::HybridError;
pub use events::{Event, locate_bracket};
pub use family::{ContactSet, Family, FreeModel};
pub use run::{Control, HybridRecord, HybridRun, MAX_EVENTS, simulate_hybrid};

#[cfg(test)]
mod tests;
