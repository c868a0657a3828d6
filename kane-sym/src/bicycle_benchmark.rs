//! The benchmark bicycle's published parameters (Meijaard, Papadopoulos, Ruina and Schwab
//! 2007, Table 1): numbers, not the model, so they are here without the CAS too (`kane`
//! built without its `cas` feature simulates the committed bicycle with them). The model is
//! [`crate::models::whipple_bicycle`] (with the `cas` feature).

/// The benchmark's parameters (its Table 1) as exact decimals `(name, numerator, denominator)`;
/// the head angle `lambda = pi/10` is irrational and is passed as a number.
pub const BENCHMARK_PARAMETERS: &[(&str, i64, i64)] = &[
    ("w", 102, 100),
    ("c", 8, 100),
    ("g", 981, 100),
    ("rR", 3, 10),
    ("mR", 2, 1),
    ("IRxx", 603, 10000),
    ("IRyy", 12, 100),
    ("xB", 3, 10),
    ("zB", -9, 10),
    ("mB", 85, 1),
    ("IBxx", 92, 10),
    ("IByy", 11, 1),
    ("IBzz", 28, 10),
    ("IBxz", 24, 10),
    ("xH", 9, 10),
    ("zH", -7, 10),
    ("mH", 4, 1),
    ("IHxx", 5892, 100000),
    ("IHyy", 6, 100),
    ("IHzz", 708, 100000),
    ("IHxz", -756, 100000),
    ("rF", 35, 100),
    ("mF", 3, 1),
    ("IFxx", 1405, 10000),
    ("IFyy", 28, 100),
];
