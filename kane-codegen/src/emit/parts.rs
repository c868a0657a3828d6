//! The layout of a body computed by parts: which statements each part holds, and where in
//! the array the temporaries one part hands to a later one (or to the roots) are kept.
//!
//! A body past [`super::expr::MAX_IN_ONE`] temporaries is cut into functions of [`PART`]
//! statements each ([`super::function`]). A temporary read only where it is defined stays a
//! local of its part; one read later goes through the array. The array holds only those, and
//! a slot is given again once the last part that reads its temporary has loaded it: the
//! array is the size of the most temporaries handed across one boundary, not of the body
//! (talos' `u_dot` hands 3,314 of its 5,330 temporaries on, but far fewer at once), so it
//! stays in the first-level cache and its zeroing at each call is short.

/// The most statements of a large body computed in one function.
pub(crate) const PART: usize = 250;

/// Where each temporary of a body by parts lives.
pub(crate) struct Layout {
    /// The array slot of each temporary handed on (`None`: a local of its part).
    pub slot: Vec<Option<usize>>,
    /// The array's length.
    pub n_slots: usize,
}

/// The part statement `k` is in.
pub(crate) fn part_of(statement: usize) -> usize {
    statement / PART
}

/// The layout of a body of `n_temps` temporaries whose statement `k` defines `defines[k]`
/// and reads `reads[k]`; `reads` has one entry more, the roots' (read after every part).
pub(crate) fn layout(n_temps: usize, defines: &[Vec<usize>], reads: &[Vec<usize>]) -> Layout {
    let n_statements = defines.len();
    let mut defined_in = vec![0; n_temps];
    for (k, temps) in defines.iter().enumerate() {
        temps.iter().for_each(|&t| defined_in[t] = part_of(k));
    }
    // The last part that loads each temporary handed on (the roots count as a part after all).
    let mut last_read: Vec<Option<usize>> = vec![None; n_temps];
    for (k, temps) in reads.iter().enumerate() {
        let part = if k == n_statements { usize::MAX } else { part_of(k) };
        for &t in temps {
            if part > defined_in[t] {
                last_read[t] = Some(last_read[t].map_or(part, |p: usize| p.max(part)));
            }
        }
    }
    // Part by part: the slots whose last reader has loaded them are free again before the
    // part stores its own (its loads come first, its stores last).
    let mut slot = vec![None; n_temps];
    let (mut free, mut n_slots): (Vec<usize>, usize) = (Vec::new(), 0);
    let mut freed_after: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    let n_parts = n_statements.div_ceil(PART);
    for part in 0..n_parts {
        if let Some(slots) = freed_after.remove(&part) {
            free.extend(slots);
        }
        for temps in &defines[part * PART..((part + 1) * PART).min(n_statements)] {
            for &t in temps {
                let Some(last) = last_read[t] else { continue };
                let s = free.pop().unwrap_or_else(|| {
                    n_slots += 1;
                    n_slots - 1
                });
                slot[t] = Some(s);
                freed_after.entry(last).or_default().push(s);
            }
        }
    }
    Layout { slot, n_slots }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Statements that each define temporary `k` and read the given earlier ones.
    fn chain(reads: Vec<Vec<usize>>, roots: Vec<usize>) -> Layout {
        let n = reads.len();
        let defines: Vec<Vec<usize>> = (0..n).map(|k| vec![k]).collect();
        let mut reads = reads;
        reads.push(roots);
        layout(n, &defines, &reads)
    }

    #[test]
    fn locals_stay_local_and_slots_are_given_again() {
        // Three parts. Temporary 0 is read in part 1 only, temporary PART (part 1's first) in
        // part 2 only: both go through the array, in the one slot, 0's freed when part 1 has
        // loaded it. Temporary 1 is read in its own part: a local. The root, defined in the
        // last part, is read after every part: in the slot part 2 freed by loading PART.
        let mut reads = vec![vec![]; 3 * PART];
        reads[1] = vec![0];
        reads[PART + 1] = vec![0];
        reads[2 * PART + 1] = vec![PART];
        let l = chain(reads, vec![2 * PART + 1]);
        assert_eq!(l.slot[0], Some(0));
        assert_eq!(l.slot[1], None);
        assert_eq!(l.slot[PART], Some(0), "the slot 0 held, free once part 1 loaded 0");
        assert_eq!(l.slot[2 * PART + 1], Some(0));
        assert_eq!(l.n_slots, 1);
    }

    #[test]
    fn a_temporary_the_roots_read_keeps_its_slot_to_the_end() {
        let mut reads = vec![vec![]; 3 * PART];
        reads[PART] = vec![1];
        reads[2 * PART] = vec![PART + 1];
        let l = chain(reads, vec![0]);
        // 0 is read by the roots: its slot is never given again; 1 and PART + 1 share one.
        assert_eq!(l.slot[0], Some(0));
        assert_eq!(l.slot[1], Some(1));
        assert_eq!(l.slot[PART + 1], Some(1));
        assert_eq!(l.n_slots, 2);
    }
}
