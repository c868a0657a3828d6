//! The tree forms of the pendulum on a cart against Pinocchio's ABA, side by side in one run
//! (`bench/peers/chain_tree.sh` builds this in a throwaway crate under `target/peers/`).
//!
//! usage: chain_tree <pinocchio_chain> <n> ...
//!
//! For each n: runs `<pinocchio_chain> n` (ABA's ns per call and its accelerations, printed as
//! absolute-angle running sums), then times each form's generated `u_dot` at the same state,
//! timed as `pinocchio_chain.cpp` times ABA (iterations doubled past 50 ms, then the best of 5
//! batches), and prints one Markdown row: per form its ns, ABA / form, its operation count,
//! derive + emit seconds, module bytes and the largest relative difference of its u' to ABA's.

use std::time::Instant;

/// One generated module of `chains.rs`.
pub struct Entry {
    pub form: &'static str,
    pub n: usize,
    /// `u_dot`'s operation count (adds + muls + divs + calls), from `Generated::counts`.
    pub ops: usize,
    pub derive_seconds: f64,
    pub emit_seconds: f64,
    /// The module's source, in bytes.
    pub bytes: usize,
    pub closed_form: bool,
    /// `(ns per call, u')` at relative angles and rates `q`, `u`, zero efforts.
    pub run: fn(&[f64], &[f64]) -> (f64, Vec<f64>),
}

fn best_ns(mut f: impl FnMut()) -> f64 {
    let mut iters = 1u64;
    loop {
        let t = Instant::now();
        (0..iters).for_each(|_| f());
        if t.elapsed().as_secs_f64() > 0.05 {
            break;
        }
        iters *= 2;
    }
    (0..5)
        .map(|_| {
            let t = Instant::now();
            (0..iters).for_each(|_| f());
            t.elapsed().as_secs_f64() * 1e9 / iters as f64
        })
        .fold(f64::INFINITY, f64::min)
}

macro_rules! run {
    ($form:ident :: $module:ident) => {{
        fn run(q: &[f64], u: &[f64]) -> (f64, Vec<f64>) {
            use crate::chains::$form::$module as m;
            // The tree's numbers are folded in: nothing to pass but the state.
            const _: () = assert!(m::NP == 0 && m::NQ == m::NU);
            let q: [f64; m::NQ] = q.try_into().expect("n + 1 coordinates");
            let u: [f64; m::NU] = u.try_into().expect("n + 1 speeds");
            let (p, w) = ([0.0; m::NP], [0.0; m::NW]);
            let mut out = [0.0; m::NU];
            let ns = crate::best_ns(|| {
                use std::hint::black_box;
                m::u_dot(0.0, black_box(&q), black_box(&u), black_box(&p), black_box(&w), black_box(&mut out)).unwrap();
                black_box(&out);
            });
            m::u_dot(0.0, &q, &u, &p, &w, &mut out).unwrap();
            (ns, out.to_vec())
        }
        run as fn(&[f64], &[f64]) -> (f64, Vec<f64>)
    }};
}

mod chains {
    use super::*;
    include!(concat!(env!("OUT_DIR"), "/chains.rs"));
}

/// `pinocchio_chain.cpp`'s state, computed with the same operations: absolute angles
/// `0.3 + 0.17 i` and rates `0.5 - 0.11 i`, mapped to the relative ones its ABA (and the tree)
/// takes.
fn state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut q, mut v) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    let (mut qa_prev, mut ua_prev) = (0.0, 0.0);
    for i in 0..=n {
        let (qa, ua) = (0.3 + 0.17 * i as f64, 0.5 - 0.11 * i as f64);
        q[i] = if i == 0 { qa } else { qa - if i == 1 { 0.0 } else { qa_prev } };
        v[i] = if i == 0 { ua } else { ua - if i == 1 { 0.0 } else { ua_prev } };
        (qa_prev, ua_prev) = (qa, ua);
    }
    (q, v)
}

/// Relative accelerations to `pinocchio_chain`'s printed ones: the cart's, then the absolute
/// angles' (running sums from the first link on), summed in the same order.
fn absolute(a: &[f64]) -> Vec<f64> {
    let mut out = a.to_vec();
    for i in 2..out.len() {
        out[i] = out[i - 1] + a[i];
    }
    out
}

/// `compare.py`'s measure: the largest absolute difference over `max(1, max |reference|)`.
fn rel(x: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(x.len(), reference.len());
    let scale = reference.iter().fold(1.0f64, |s, r| s.max(r.abs()));
    x.iter().zip(reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some((pinocchio, ns)) = args.split_at_checked(2).map(|(a, ns)| (&a[1], ns)) else {
        eprintln!("usage: chain_tree <pinocchio_chain> <n> ...");
        std::process::exit(2);
    };
    let mut header = String::from("| n | ABA [ns] |");
    let mut rule = String::from("|---|---|");
    for f in chains::FORMS {
        header += &format!(" {f} [ns] | ABA / {f} | {f} ops | {f} derive+emit [s] | {f} bytes | {f} max rel. diff |");
        rule += "---|---|---|---|---|---|";
    }
    println!("{header}\n{rule}");
    // CHAIN_DUMP=<file>: every u' as computed ("aba <n> <absolute u'>", "<form> <n> <relative u'>"),
    // for chain_reference.py's check against a high-precision solution.
    let mut dump = std::env::var_os("CHAIN_DUMP").map(|p| std::fs::File::create(p).expect("CHAIN_DUMP"));
    let mut record = |label: &str, n: usize, x: &[f64]| {
        if let Some(f) = dump.as_mut() {
            use std::io::Write;
            let numbers: Vec<String> = x.iter().map(|v| format!("{v:e}")).collect();
            writeln!(f, "{label} {n} {}", numbers.join(" ")).expect("CHAIN_DUMP");
        }
    };
    let mut worst = 0.0f64;
    for n in ns {
        let n: usize = n.parse().unwrap_or_else(|_| panic!("`{n}` is not a chain length"));
        let output = std::process::Command::new(pinocchio).arg(n.to_string()).output().expect("run pinocchio_chain");
        assert!(output.status.success(), "pinocchio_chain {n} failed: {}", String::from_utf8_lossy(&output.stderr));
        let numbers: Vec<f64> = String::from_utf8(output.stdout)
            .expect("UTF-8")
            .split_whitespace()
            .map(|x| x.parse().expect("a number from pinocchio_chain"))
            .collect();
        let (aba_ns, aba) = (numbers[0], &numbers[1..]);
        assert_eq!(aba.len(), n + 1, "pinocchio_chain {n}: n + 1 accelerations");
        record("aba", n, aba);
        let (q, u) = state(n);
        let mut row = format!("| {n} | {aba_ns:.1} |");
        for f in chains::FORMS {
            let Some(e) = chains::ENTRIES.iter().find(|e| e.form == *f && e.n == n) else {
                row += " — | — | — | — | — | — |";
                continue;
            };
            let (ns, a) = (e.run)(&q, &u);
            record(f, n, &a);
            let d = rel(&absolute(&a), aba);
            // The same check in the tree's own (relative) coordinates: ABA's sums differenced.
            let aba_relative: Vec<f64> = (0..=n).map(|i| if i <= 1 { aba[i] } else { aba[i] - aba[i - 1] }).collect();
            let d = d.max(rel(&a, &aba_relative));
            worst = worst.max(d);
            let form_note = if e.closed_form { " (closed)" } else { "" };
            row += &format!(
                " {ns:.1} | {:.2} | {}{form_note} | {:.3} | {} | {d:.1e} |",
                aba_ns / ns,
                e.ops,
                e.derive_seconds + e.emit_seconds,
                e.bytes
            );
        }
        println!("{row}");
    }
    // Rounding grows with the condition of the relative-angle mass matrix (1.5e9 at n = 40,
    // where the L^T D L forms differ from ABA by some 1e-11; chain_reference.py separates the
    // sides); a different model differs by 1e-3 or more. compare.py's bound.
    if worst > 1e-9 {
        eprintln!("WARNING: kane's u' and ABA's differ by {worst:.1e}: the models differ");
        std::process::exit(1);
    }
}
