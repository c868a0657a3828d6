//! The switches of a hybrid run: a step checked for events, the crossing bisected, the
//! contacts that cross changed (a touchdown's anchor and plastic impact, a lift-off), the
//! event recorded.

use super::HybridError;
use super::events::{Event, crossed, locate_bracket, switching};
use super::phase::{Context, Phase, Stepper};
use super::run::HybridRecord;
use std::vec;
use std::vec::Vec;

impl Context<'_> {
    /// One step `[ta, tb]` with its events: integrate; where an event function changed sign,
    /// bisect, apply the switch at the located time and return it (the caller goes on from
    /// there); else return `tb`. `at_start` holds the event functions at `ta` when the last
    /// step ended there in the same set (it is left holding them at `tb`, or empty after a
    /// switch), so each step evaluates them once.
    pub(super) fn step(
        &self,
        stepper: &mut Stepper,
        phase: &mut Phase,
        (ta, tb): (f64, f64),
        x: &mut [f64],
        at_start: &mut Option<Vec<f64>>,
        rec: &mut HybridRecord,
    ) -> Result<f64, HybridError> {
        let mut scratch = vec![0.0; 3 * self.family.contacts.len()];
        let (xa, at_a) = (x.to_vec(), stepper.clone());
        let ga = match at_start.take() {
            Some(g) => g,
            None => self.events(phase, ta, x, &mut scratch)?,
        };
        rec.rhs_calls += self.advance(stepper, phase.set, &phase.params, (ta, tb), x)?;
        let gb = self.events(phase, tb, x, &mut scratch)?;
        if !crossed(&ga, &gb) {
            *at_start = Some(gb);
            return Ok(tb);
        }
        let (mut x_hi, mut g_hi, mut g_lo) = (x.to_vec(), gb, ga.clone());
        let (lo, hi) = locate_bracket(ta, tb, self.run.event_tol, |tau| {
            let (mut y, mut s) = (xa.clone(), at_a.clone());
            rec.rhs_calls += self.advance(&mut s, phase.set, &phase.params, (ta, tau), &mut y)?;
            let g = self.events(phase, tau, &y, &mut scratch)?;
            if crossed(&ga, &g) {
                (x_hi, g_hi) = (y, g);
                return Ok(true);
            }
            g_lo = g;
            Ok(false)
        })?;
        x.copy_from_slice(&x_hi);
        let changed = switching(&ga, (lo, &g_lo), (hi, &g_hi), self.run.event_tol);
        let held = &self.family.members[phase.set].contacts;
        let (lifted, touched): (Vec<usize>, Vec<usize>) = changed.into_iter().partition(|c| held.contains(c));
        self.switch(phase, hi, x, (&touched, &lifted), hi - lo, rec)?;
        self.release_pulling_feet(phase, hi, x, rec)?;
        Ok(hi)
    }

    /// Stance feet that pull the ground as a set starts (the run's start set too) lift off at
    /// once (a zero-width event).
    pub(super) fn release_pulling_feet(
        &self,
        phase: &mut Phase,
        t: f64,
        x: &mut [f64],
        rec: &mut HybridRecord,
    ) -> Result<(), HybridError> {
        let mut scratch = vec![0.0; 3 * self.family.contacts.len()];
        loop {
            let g = self.events(phase, t, x, &mut scratch)?;
            let pulling: Vec<usize> =
                self.family.members[phase.set].contacts.iter().copied().filter(|&c| g[c] < 0.0).collect();
            if pulling.is_empty() {
                return Ok(());
            }
            self.switch(phase, t, x, (&[], &pulling), 0.0, rec)?;
        }
    }

    /// Switch to the set held by the active set's contacts less `lifted`, plus `touched`
    /// (anchored where they are, the speeds through the new set's plastic impact); record the
    /// event.
    #[allow(clippy::too_many_arguments)]
    fn switch(
        &self,
        phase: &mut Phase,
        t: f64,
        x: &mut [f64],
        (touched, lifted): (&[usize], &[usize]),
        bracket: f64,
        rec: &mut HybridRecord,
    ) -> Result<(), HybridError> {
        let (family, nq) = (self.family, self.nq);
        let from = phase.set;
        let mut held: Vec<usize> =
            family.members[from].contacts.iter().copied().filter(|c| !lifted.contains(c)).collect();
        held.extend_from_slice(touched);
        let names = |cs: &[usize]| cs.iter().map(|&c| family.contacts[c]).collect::<Vec<_>>();
        let to = family.set_with(&held).ok_or_else(|| HybridError::NoContactSet { t, contacts: names(&held) })?;
        let mut origins = vec![[0.0; 3]; family.contacts.len()];
        family.contact_origins(t, &x[..nq], &self.run.params, &mut origins).map_err(|e| self.eval_error(t, from, e))?;
        for &c in touched {
            phase.anchors[c] = origins[c];
        }
        phase.enter(family, self.run, to);
        let (q, u_before) = (x[..nq].to_vec(), x[nq..].to_vec());
        let energy =
            |u: &[f64]| family.kinetic_energy(t, &q, u, &self.run.params).map_err(|e| self.eval_error(t, 0, e));
        let kinetic_before = energy(&u_before)?;
        if !touched.is_empty() {
            let perm = &family.members[to].perm;
            let mut um = vec![0.0; u_before.len()];
            for (i, &j) in perm.iter().enumerate() {
                um[j] = u_before[i];
            }
            let mut out = vec![0.0; um.len()];
            family.impact(to, t, &q, &um, &phase.params, &mut out).map_err(|e| self.eval_error(t, to, e))?;
            for (i, &j) in perm.iter().enumerate() {
                x[nq + i] = out[j];
            }
        }
        let u_after = x[nq..].to_vec();
        let kinetic_after = energy(&u_after)?;
        rec.events.push(Event {
            t,
            bracket,
            touchdown: names(touched),
            liftoff: names(lifted),
            from: family.members[from].name,
            to: family.members[to].name,
            q,
            u_before,
            u_after,
            kinetic_before,
            kinetic_after,
        });
        if rec.events.len() > self.run.max_events {
            return Err(HybridError::TooManyEvents { t, events: rec.events.len() });
        }
        Ok(())
    }
}
