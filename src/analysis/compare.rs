//! The paper's experiment (Section IV-A) and one point of its Fig. 1: AP, then P1 at AP's
//! worst-case initial condition, and the cost of staying parked.

use serde::Serialize;

use crate::analysis::stationary::{parked_at_start, Parked};
use crate::error::Result;
use crate::format::scenario::Scenario;
use crate::objective::Criterion;
use crate::optimize::multistart::{solve, Multistart, MultistartRun, StepReport};
use crate::optimize::{default_starts, Options, Problem, Start};

/// P1's criterion after AP, z0 = a_IC·v (AP's worst case), and its extra start, AP's optimum.
fn p1_after(ap: &Multistart) -> (Criterion, Start) {
    (
        Criterion::Known(ap.best.worst_case_ic.clone()),
        Start {
            label: "AP optimum".into(),
            guidance: ap.best.flat_guidance(),
        },
    )
}

/// The paper's experiment (Section IV-A): solve AP, then P1 at AP's worst-case initial
/// condition a_IC·v, started from the default starts and (last) from AP's optimum, each
/// multistart on every core ([`solve`]). Returns (AP, P1); V(P1) ≤ V(AP) holds because P1
/// starts at AP's guidance, where its cost equals V(AP), and only descends.
pub fn compare(s: &Scenario, options: Options) -> Result<(Multistart, Multistart)> {
    let ap = solve(s, Criterion::WorstCase, &[], options)?;
    let (criterion, warm) = p1_after(&ap);
    let p1 = solve(s, criterion, &[warm], options)?;
    Ok((ap, p1))
}

/// One point of Fig. 1: [`compare`]'s AP and P1, and the cost of parking every actuator at its
/// start (AP criterion).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// AP from the default starts.
    pub ap: Multistart,
    /// P1 at AP's worst-case z0.
    pub p1: Multistart,
    /// Parked at ξ(0).
    pub parked: Parked,
}

/// [`compare`] and the parked cost on the calling thread, one L-BFGS iteration per
/// [`SweepPoint::step`], so that a caller can slice it and abandon it. The starts and their
/// order are [`compare`]'s, and every run is deterministic, so the result equals
/// [`sweep_point`]'s threaded one.
pub struct SweepPoint {
    scenario: Scenario,
    options: Options,
    /// AP's result once AP is done.
    ap: Option<Multistart>,
    run: Option<MultistartRun>,
    result: Option<Comparison>,
}

impl SweepPoint {
    /// Prepares the point for a scenario.
    pub fn new(s: &Scenario, options: Options) -> Result<SweepPoint> {
        let run = MultistartRun::new(s, Criterion::WorstCase, default_starts(s), 0, 1, options)?;
        Ok(SweepPoint {
            scenario: s.clone(),
            options,
            ap: None,
            run: Some(run),
            result: None,
        })
    }

    /// One step of the running multistart; after AP's, P1's starts; after P1's, the parked
    /// cost. Returns whether the point is done.
    pub fn step(&mut self) -> Result<bool> {
        let Some(run) = self.run.as_mut() else {
            return Ok(true);
        };
        if !run.step()? {
            return Ok(false);
        }
        let done = self
            .run
            .take()
            .and_then(MultistartRun::into_result)
            .expect("the run is done");
        match self.ap.take() {
            None => {
                let (criterion, warm) = p1_after(&done);
                let mut starts = default_starts(&self.scenario);
                starts.push(warm);
                self.run = Some(MultistartRun::new(
                    &self.scenario,
                    criterion,
                    starts,
                    0,
                    1,
                    self.options,
                )?);
                self.ap = Some(done);
                Ok(false)
            }
            Some(ap) => {
                let parked = parked_at_start(&self.scenario, Criterion::WorstCase)?;
                self.result = Some(Comparison {
                    ap,
                    p1: done,
                    parked,
                });
                Ok(true)
            }
        }
    }

    /// Which multistart is running (P1 once done).
    pub fn problem(&self) -> Problem {
        if self.ap.is_some() || self.result.is_some() {
            Problem::P1
        } else {
            Problem::AP
        }
    }

    /// The running multistart's progress (`None` once done).
    pub fn report(&self) -> Option<StepReport<'_>> {
        self.run.as_ref().map(MultistartRun::report)
    }

    /// The point once done.
    pub fn result(&self) -> Option<&Comparison> {
        self.result.as_ref()
    }

    /// Steps until done.
    pub fn run_to_end(mut self) -> Result<Comparison> {
        while !self.step()? {}
        Ok(self.result.expect("done"))
    }
}

/// One point of Fig. 1 (the CLI's `sweep`, the page's sweep and its AP/P1 panel): with
/// `threaded`, [`compare`] with each multistart on every core, else [`SweepPoint`] on the
/// calling thread. Both give the same numbers.
pub fn sweep_point(s: &Scenario, options: Options, threaded: bool) -> Result<Comparison> {
    if !threaded {
        return SweepPoint::new(s, options)?.run_to_end();
    }
    let (ap, p1) = compare(s, options)?;
    let parked = parked_at_start(s, Criterion::WorstCase)?;
    Ok(Comparison { ap, p1, parked })
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_stepped_point_equals_compare_and_p1_wins_from_its_own_starts() {
        let s = Scenario::from_json(r#"{"intervals": 8, "modes": 6}"#).unwrap();
        let mut point = SweepPoint::new(&s, Options::default()).unwrap();
        let mut phases = vec![point.problem()];
        while !point.step().unwrap() {
            if phases.last() != Some(&point.problem()) {
                phases.push(point.problem());
            }
        }
        assert_eq!(phases, [Problem::AP, Problem::P1]);
        let stepped = point.result().unwrap().clone();
        let (ap, p1) = compare(&s, Options::default()).unwrap();
        assert_eq!(stepped.ap, ap);
        assert_eq!(stepped.p1, p1);
        assert_eq!(p1.runs.last().unwrap().start, "AP optimum");
        // V(P1) ≤ V(AP) would hold by construction from the "AP optimum" start (its run
        // starts at V(AP) and only descends). What says something: one of P1's own starts
        // wins, the same one that wins P1 run from its own starts alone, and it ends below
        // V(AP) without AP's guidance.
        let own = solve(
            &s,
            Criterion::Known(ap.best.worst_case_ic.clone()),
            &[],
            Options::default(),
        )
        .unwrap();
        assert_ne!(p1.best.start, "AP optimum", "runs {:?}", p1.runs);
        assert_eq!(p1.best.start, own.best.start, "runs {:?}", p1.runs);
        assert!((p1.best.cost.total - own.best.cost.total).abs() <= 1e-12 * own.best.cost.total);
        assert!(
            own.best.cost.total < ap.best.cost.total,
            "P1 from its own starts {} against V(AP) {}",
            own.best.cost.total,
            ap.best.cost.total
        );
        let parked = parked_at_start(&s, Criterion::WorstCase).unwrap();
        assert_eq!(stepped.parked, parked);
        #[cfg(not(target_arch = "wasm32"))]
        assert_eq!(sweep_point(&s, Options::default(), true).unwrap(), stepped);
    }
}
