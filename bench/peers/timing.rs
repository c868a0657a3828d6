//! What the peer harnesses' Rust sides share (`contacts/main.rs`, `derivatives/main.rs`; each
//! script copies this file beside its `main.rs`): the table entry a build script lists, the
//! timing loop Pinocchio's harnesses mirror (every state in turn is one batch, batches doubled
//! past 50 ms, then the best of 5 rounds), and the fixtures' numbers, norm-wise errors and
//! names.

use serde_json::Value;
use std::time::Instant;

/// One generated module: its name, its title and the function that times it on a fixture.
pub struct Entry {
    pub name: &'static str,
    pub title: &'static str,
    pub run: fn(&Value),
}

/// ns per call of `f` over `states` states, the best of 5 rounds of batches past 50 ms.
pub fn best_ns(states: usize, mut f: impl FnMut(usize)) -> f64 {
    let mut iters = 1u64;
    let batch = |iters: u64, f: &mut dyn FnMut(usize)| {
        let t = Instant::now();
        for _ in 0..iters {
            (0..states).for_each(&mut *f);
        }
        t.elapsed().as_secs_f64()
    };
    while batch(iters, &mut f) <= 0.05 {
        iters *= 2;
    }
    (0..5).map(|_| batch(iters, &mut f) * 1e9 / (iters as f64 * states as f64)).fold(f64::INFINITY, f64::min)
}

/// A fixture's array of numbers.
pub fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().expect("an array").iter().map(|x| x.as_f64().expect("a number")).collect()
}

/// `|x - reference| / |reference|` in the Euclidean norm (absolute when the reference is 0).
pub fn relative(x: &[f64], reference: &[f64]) -> f64 {
    let norm = |v: &mut dyn Iterator<Item = f64>| v.map(|a| a * a).sum::<f64>().sqrt();
    let n = norm(&mut reference.iter().copied());
    let d = norm(&mut x.iter().zip(reference).map(|(a, b)| a - b));
    if n > 0.0 { d / n } else { d }
}

/// Where `name` is in `names` (a fixture's names by kane's).
pub fn position(names: &[String], name: &str) -> usize {
    names.iter().position(|n| n == name).unwrap_or_else(|| panic!("`{name}` is none of the fixture's"))
}
