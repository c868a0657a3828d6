//! What a hybrid simulation refuses or stops on, each case named.

use crate::model::EvalError;
use std::fmt;
use std::string::String;
use std::vec::Vec;

/// Why a [`Family`](super::Family) could not be built or a hybrid run failed.
#[derive(Clone, Debug, PartialEq)]
pub enum HybridError {
    /// Two members of a family are not the same robot: their `what` (coordinates, inputs,
    /// speeds) differ.
    NotTheSameRobot {
        /// The member that differs from the free model.
        set: &'static str,
        /// What differs.
        what: &'static str,
    },
    /// Two sets have the same name, or two the same contacts.
    DuplicateSet {
        /// The second set's name.
        set: &'static str,
    },
    /// A contact is not a frame of the free model's forward kinematics.
    UnknownFrame {
        /// The set naming it.
        set: &'static str,
        /// The contact's frame.
        contact: &'static str,
    },
    /// A contact is not a point contact (3 force components): only those are handled.
    NotAPointContact {
        /// The set.
        set: &'static str,
        /// The contact.
        contact: &'static str,
        /// Its number of force components.
        size: usize,
    },
    /// A set's parameter is neither one of its anchors nor a parameter of the free model.
    UnknownParameter {
        /// The set.
        set: &'static str,
        /// The parameter.
        name: &'static str,
    },
    /// A list has the wrong length.
    Size {
        /// What (`q0`, `u0`, `params`, a set's `contacts`, ...).
        what: &'static str,
        /// The length needed.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A number of the run is not finite, or out of its range.
    Invalid {
        /// Which (`q0[3]`, `event_tol`, ...).
        what: String,
        /// Why.
        why: &'static str,
    },
    /// No set of the family has this name.
    UnknownSet {
        /// The name asked for.
        name: String,
    },
    /// An event asks for a set of contacts the family was not given.
    NoContactSet {
        /// When.
        t: f64,
        /// The contacts the motion would be held by.
        contacts: Vec<&'static str>,
    },
    /// A foot not in the starting set is at or below the ground.
    StartsBelowGround {
        /// The contact.
        contact: &'static str,
        /// Its height.
        height: f64,
    },
    /// More events than the run's `max_events`: a motion chattering between sets.
    TooManyEvents {
        /// When the bound was passed.
        t: f64,
        /// The events by then.
        events: usize,
    },
    /// A generated function failed.
    Eval {
        /// When.
        t: f64,
        /// The set evaluated.
        set: &'static str,
        /// Its error.
        error: EvalError,
    },
    /// The integrator stopped (step collapsed, step bound, a step below time's resolution).
    Step {
        /// Where.
        t: f64,
        /// What the integrator said.
        why: String,
    },
}

impl fmt::Display for HybridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HybridError::NotTheSameRobot { set, what } => {
                write!(f, "set `{set}` is not the free model's robot: its {what} differ")
            }
            HybridError::DuplicateSet { set } => write!(f, "set `{set}` repeats another set's name or contacts"),
            HybridError::UnknownFrame { set, contact } => {
                write!(f, "contact `{contact}` of set `{set}` is not a frame of the free model")
            }
            HybridError::NotAPointContact { set, contact, size } => write!(
                f,
                "contact `{contact}` of set `{set}` has {size} force components; only point contacts (3) are handled"
            ),
            HybridError::UnknownParameter { set, name } => write!(
                f,
                "parameter `{name}` of set `{set}` is neither an anchor of its contacts nor a parameter of the free model"
            ),
            HybridError::Size { what, expected, found } => write!(f, "`{what}` has length {found}, {expected} needed"),
            HybridError::Invalid { what, why } => write!(f, "`{what}` {why}"),
            HybridError::UnknownSet { name } => write!(f, "the family has no set named `{name}`"),
            HybridError::NoContactSet { t, contacts } => write!(
                f,
                "at t = {t} the robot is held by [{}], a contact set the family was not given",
                contacts.join(", ")
            ),
            HybridError::StartsBelowGround { contact, height } => {
                write!(f, "contact `{contact}` starts at height {height}, not above the ground, and not held")
            }
            HybridError::TooManyEvents { t, events } => {
                write!(f, "{events} events by t = {t}, more than the run's max_events: the contacts chatter")
            }
            HybridError::Eval { t, set, error } => write!(f, "at t = {t} in set `{set}`: {error}"),
            HybridError::Step { t, why } => write!(f, "the integration stopped at t = {t}: {why}"),
        }
    }
}

impl std::error::Error for HybridError {}
