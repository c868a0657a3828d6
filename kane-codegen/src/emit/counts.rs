//! Operation counts of emitted code, printed in each generated file's header.

use std::collections::BTreeMap;
use std::fmt;
use std::ops::AddAssign;

/// Arithmetic operations one call of a generated function performs (straight-line part only;
/// the numeric solve of the `Linear` form is counted separately as `solve n`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub adds: usize,
    /// Multiplications.
    pub muls: usize,
    /// Divisions.
    pub divs: usize,
    /// Negations (sign flips; free on most targets).
    pub negs: usize,
    /// Elementary function calls by name (`sin`, `cos`, `sqrt`, ...).
    pub calls: BTreeMap<&'static str, usize>,
}

impl OpCounts {
    /// Adds + muls + divs + calls: the floating-point operations that cost time.
    pub fn total(&self) -> usize {
        self.adds + self.muls + self.divs + self.calls.values().sum::<usize>()
    }
}

impl AddAssign<&OpCounts> for OpCounts {
    fn add_assign(&mut self, o: &OpCounts) {
        self.adds += o.adds;
        self.muls += o.muls;
        self.divs += o.divs;
        self.negs += o.negs;
        for (k, v) in &o.calls {
            *self.calls.entry(k).or_default() += v;
        }
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} adds, {} muls, {} divs", self.adds, self.muls, self.divs)?;
        for (k, v) in &self.calls {
            write!(f, ", {v} {k}")?;
        }
        write!(f, " ({} total)", self.total())
    }
}
