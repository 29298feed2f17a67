//! The multistart's tests.

use super::trail::predict;
use super::*;
use crate::format::scenario::Scenario;
use crate::objective::{Criterion, Objective};
use crate::optimize::{Options, Start};

use crate::optimize::{default_starts, starts_with_warm};
// In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// Two actuators on a short horizon: quick, and several distinct minima. Wide footprints
/// keep the RK4 step few (the paper's w = 1/200 asks for 10× the work): a multistart takes
/// 0.1 s natively, so that the browser's test runner, whose driver gives up on a page that
/// has been busy for 20 s, holds on a loaded machine.
fn small() -> Scenario {
    Scenario::from_json(
        r#"{"intervals": 8, "modes": 6, "actuators": [{"start": 0.3, "half_width": 0.1},
            {"start": 0.6, "half_width": 0.1}]}"#,
    )
    .unwrap()
}

/// Share `first` of `w` of an AP multistart over `starts`.
fn share(s: &Scenario, starts: &[Start], first: usize, w: usize, o: Options) -> MultistartRun {
    MultistartRun::new(s, Criterion::WorstCase, starts.to_vec(), first, w, o).unwrap()
}

fn one_call(s: &Scenario, starts: Vec<Start>) -> Multistart {
    let mut run = share(s, &starts, 0, 1, Options::default());
    run.run_to_end().unwrap().clone()
}

#[test]
fn shares_merged_equal_the_one_call_multistart() {
    let s = small();
    // A warm start first, as the page's workers get it.
    let warm = vec![0.1; s.intervals * s.m()];
    let starts = starts_with_warm(&s, Some(warm), true);
    assert_eq!(starts.len(), default_starts(&s).len() + 1);
    let whole = one_call(&s, starts.clone());
    assert!(whole.minima.len() > 1, "the check needs several minima");
    for w in [2, 3] {
        let parts: Vec<Multistart> = (0..w)
            .map(|first| {
                let mut run = share(&s, &starts, first, w, Options::default());
                let mut steps = 0;
                while !run.step().unwrap() {
                    steps += 1;
                    let r = run.report();
                    assert_eq!(
                        r.run % w,
                        first,
                        "report numbers the start in the whole list"
                    );
                    assert!(!r.done);
                }
                assert!(steps > 0);
                run.into_result().unwrap()
            })
            .collect();
        let best_costs: Vec<f64> = parts.iter().map(|p| p.best.cost.total).collect();
        let (merged, share) = merge_shares(parts).unwrap();
        assert!(
            (merged.best.cost.total - whole.best.cost.total).abs() <= 1e-12 * whole.best.cost.total,
            "W = {w}: {} vs {}",
            merged.best.cost.total,
            whole.best.cost.total
        );
        assert_eq!(best_costs[share], merged.best.cost.total, "W = {w}");
        assert_eq!(merged.minima.len(), whole.minima.len(), "W = {w}");
        assert_eq!(merged.runs, whole.runs, "W = {w}: runs in start order");
        assert_eq!(merged, whole, "W = {w}");
    }
}

#[test]
fn solve_equals_the_one_call_multistart_with_extra_starts_last() {
    let s = small();
    let extra = Start {
        label: "extra".into(),
        guidance: vec![-0.2; s.intervals * s.m()],
    };
    let mut starts = default_starts(&s);
    starts.push(extra.clone());
    let whole = one_call(&s, starts);
    let threaded = solve(&s, Criterion::WorstCase, &[extra], Options::default()).unwrap();
    assert_eq!(threaded, whole);
    assert_eq!(threaded.runs.last().unwrap().start, "extra");
}

#[test]
fn a_finished_share_reports_its_last_start_numbered_in_the_whole_list() {
    let s = small();
    let starts = default_starts(&s);
    let mut run =
        MultistartRun::new(&s, Criterion::WorstCase, starts, 1, 3, Options::default()).unwrap();
    let result = run.run_to_end().unwrap().clone();
    let r = run.report();
    assert!(r.done);
    assert_eq!(r.finished, 3);
    // starts 1, 4, 7 of the nine: the last is number 7, "sine 3 +"
    assert_eq!(r.run, 7);
    assert_eq!(r.label, "sine 3 +");
    let last = result.runs.last().unwrap();
    assert_eq!(
        (r.label, r.cost, r.iteration),
        (last.start.as_str(), last.cost, last.iterations)
    );
    // the positions drawn are that start's own optimum
    let own = crate::optimize::solve_from(
        &s,
        Criterion::WorstCase,
        &default_starts(&s)[7].guidance,
        Options::default(),
    )
    .unwrap();
    assert_eq!(run.trajectory(), own.trajectory);
}

/// Steps ξ0 of the paper example by 0.01 five times, re-solving from the previous optimum
/// plainly and by following the trail: the same costs, in fewer evaluations.
#[test]
fn following_a_drag_takes_fewer_evaluations() {
    let base = Scenario::default();
    let criterion = crate::optimize::criterion_for(&base, false).unwrap();
    // The best start of the documented set alone ("sine 3 +"; the whole multistart takes
    // long enough in the browser's test runner to time out its driver).
    let mut cold = MultistartRun::new(
        &base,
        criterion.clone(),
        default_starts(&base),
        7,
        9,
        Options::default(),
    )
    .unwrap();
    cold.run_to_end().unwrap();
    let first = cold.result().unwrap().clone();
    let warm = |s: &Scenario, g: &[f64]| {
        MultistartRun::new(
            s,
            criterion.clone(),
            starts_with_warm(s, Some(g.to_vec()), false),
            0,
            1,
            Options::default(),
        )
        .unwrap()
    };
    let mut plain_guidance = first.best.flat_guidance();
    let mut trail = cold.trail();
    let mut followed_guidance = plain_guidance.clone();
    let (mut plain_evaluations, mut followed_evaluations) = (0, 0);
    for k in 1..=5 {
        let mut s = base.clone();
        s.actuators[0].start = 0.5 + 0.01 * k as f64;
        let mut plain = warm(&s, &plain_guidance);
        plain.run_to_end().unwrap();
        let mut followed = warm(&s, &followed_guidance);
        assert!(
            followed.follow(trail.take().unwrap()),
            "a trail fits its own optimum"
        );
        followed.run_to_end().unwrap();
        let (a, b) = (plain.result().unwrap(), followed.result().unwrap());
        assert!(
            (a.best.cost.total - b.best.cost.total).abs() < 1e-8,
            "ξ0 = {}: {} vs {}",
            s.actuators[0].start,
            a.best.cost.total,
            b.best.cost.total
        );
        plain_evaluations += a.best.evaluations;
        // the work of the followed re-solve in fine evaluations: its coarse phase's cost
        // COARSE_TIME_FACTOR times less each
        let (_, coarse) = followed.coarse_phase();
        followed_evaluations += b.best.evaluations - coarse + coarse / COARSE_TIME_FACTOR;
        plain_guidance = a.best.flat_guidance();
        trail = followed.trail();
        followed_guidance = trail.as_ref().unwrap().guidance().to_vec();
    }
    // (58 against 227 when written; 99 without the coarse phase, and the quadratic
    // prediction from the third re-solve on)
    assert!(
        2 * followed_evaluations < plain_evaluations,
        "followed {followed_evaluations} vs plain {plain_evaluations} evaluations"
    );
    // A trail is not followed from another guidance.
    let mut other = warm(&base, &vec![0.0; plain_guidance.len()]);
    assert!(!other.follow(trail.unwrap()));
}

/// Past the middle of the paper's example, the mirror x ↦ 1 − x takes the scenario at ξ0
/// onto the one at 1 − ξ0, which the drag passed: the re-solve starts from the mirror image
/// of the optimum found there, the global one, where following its own minimum led it to
/// another (5 % higher when written).
#[test]
fn a_drag_past_the_middle_starts_from_the_mirror_image_of_the_optimum_it_passed() {
    let at = |xi: f64| {
        let mut s = Scenario::default();
        s.actuators[0].start = xi;
        s
    };
    let criterion = crate::optimize::criterion_for(&at(0.38), false).unwrap();
    let run = |s: &Scenario, starts: Vec<Start>, first: usize, stride: usize| {
        MultistartRun::new(
            s,
            criterion.clone(),
            starts,
            first,
            stride,
            Options::default(),
        )
        .unwrap()
    };
    let resolve = |s: &Scenario, trail: Trail| {
        let mut r = run(
            s,
            starts_with_warm(s, Some(trail.guidance().to_vec()), false),
            0,
            1,
        );
        assert!(r.follow(trail));
        r.run_to_end().unwrap();
        r
    };
    // A drag by 0.04 from the global optimum at 0.38 ("constant +" of the documented set).
    let mut cold = run(&at(0.38), default_starts(&at(0.38)), 1, 9);
    cold.run_to_end().unwrap();
    let mut trail = cold.trail().unwrap();
    let mut passed = f64::NAN;
    for xi in [0.42, 0.46, 0.5] {
        let r = resolve(&at(xi), trail);
        if xi == 0.46 {
            passed = r.result().unwrap().best.cost.total;
        }
        trail = r.trail().unwrap();
    }
    assert_eq!(trail.archive.len(), 4, "the optima from 0.38 to 0.5");
    let without = Trail {
        archive: Vec::new(),
        ..trail.clone()
    };
    let image = resolve(&at(0.54), trail);
    let best = &image.result().unwrap().best;
    assert!(
        (best.cost.total - passed).abs() < 1e-9 * passed,
        "V(0.54) = V(0.46) by the mirror: {} vs {passed}",
        best.cost.total
    );
    // The mirror image is already the optimum: a few iterations and at most one bounded line
    // search that cannot resolve a decrease (8 evaluations natively, 16 in wasm).
    let bound = 2 * crate::optimize::run::LINE_SEARCH_EVALUATIONS;
    assert!(
        best.evaluations <= bound,
        "{} evaluations",
        best.evaluations
    );
    let followed = resolve(&at(0.54), without)
        .result()
        .unwrap()
        .best
        .cost
        .total;
    assert!(
        followed > 1.01 * passed,
        "without the image the re-solve keeps to its own minimum: {followed} vs {passed}"
    );
}

/// The prediction is the polynomial through the trail's optima along the edit: exact for
/// an optimum quadratic in the edited number, steps of any size; a step back lands on the
/// optimum found there; an edit of another field, or one too long, predicts nothing.
#[test]
fn a_trail_predicts_the_optimum_along_the_edit() {
    // θ = (ξ0, w): the drag moves ξ0; p(ξ0) = (ξ0², 1 − ξ0, 3).
    let p = |x: f64| vec![x * x, 1.0 - x, 3.0];
    let at = |x: f64| vec![x, 2.0];
    let history = vec![(p(0.47), at(0.47)), (p(0.44), at(0.44))];
    let got = predict(&p(0.5), &at(0.5), &history, &at(0.52)).unwrap();
    for (g, w) in got.iter().zip(p(0.52)) {
        assert!((g - w).abs() < 1e-12, "{got:?} vs {:?}", p(0.52));
    }
    // back to 0.47: p(0.47) itself (the points at 0.5 and 0.47 span the step)
    let back = predict(&p(0.5), &at(0.5), &history, &at(0.47)).unwrap();
    assert!(back.iter().zip(p(0.47)).all(|(g, w)| (g - w).abs() < 1e-12));
    // another field edited: no earlier optimum on that line
    assert_eq!(predict(&p(0.5), &at(0.5), &history, &[0.5, 2.5]), None);
    // a step more than MAX_EXTRAPOLATION times the span of the optima (0.06)
    assert_eq!(predict(&p(0.5), &at(0.5), &history, &at(0.75)), None);
    assert!(predict(&p(0.5), &at(0.5), &history, &at(0.7)).is_some());
    // a history whose older point is off the line: linear from the two on it
    let bent = vec![(p(0.47), at(0.47)), (p(0.44), vec![0.44, 2.1])];
    let lin = predict(&p(0.5), &at(0.5), &bent, &at(0.52)).unwrap();
    let want: Vec<f64> = p(0.5)
        .iter()
        .zip(p(0.47))
        .map(|(a, b)| a + (a - b) * 2.0 / 3.0)
        .collect();
    assert!(lin.iter().zip(&want).all(|(g, w)| (g - w).abs() < 1e-12));
}

/// A followed re-solve starts on the splitting at a quarter of its steps, where the
/// objective is the splitting: not for RK4 (few long intervals) nor for 2D.
#[test]
fn the_coarse_phase_is_the_splitting_at_a_quarter_of_the_steps() {
    let paper = Scenario::default();
    let objective = Objective::new(&paper, Criterion::WorstCase).unwrap();
    let coarse = coarse_in_time(&paper, &objective).unwrap().unwrap();
    let (_, n_sub) = crate::sweep::plan::TimeScheme::for_scenario(&paper);
    assert_eq!(n_sub, 8);
    let g = default_starts(&paper)[1].guidance.clone();
    let (mut fine, mut coarse) = (objective, coarse);
    let (f, c) = (fine.evaluate(&g).unwrap(), coarse.evaluate(&g).unwrap());
    let mut two = Objective::with_time_scheme(
        &paper,
        Criterion::WorstCase,
        crate::sweep::plan::TimeScheme::for_scenario(&paper).0,
        2,
    )
    .unwrap();
    assert_eq!(c.objective, two.evaluate(&g).unwrap().objective, "2 steps");
    let rel = (c.objective - f.objective).abs() / f.objective;
    assert!(rel > 0.0 && rel < 1e-5, "its time error {rel}");
    // A single long interval takes RK4 (the splitting would need far more steps), the
    // square its dense splitting: neither has a coarse phase.
    for few in [
        Scenario::from_json(r#"{"intervals": 1, "modes": 6}"#).unwrap(),
        Scenario::from_json(r#"{"dimension": 2, "modes": 4, "intervals": 10}"#).unwrap(),
    ] {
        let o = Objective::new(&few, Criterion::WorstCase).unwrap();
        assert!(coarse_in_time(&few, &o).unwrap().is_none());
    }
    // Eight long intervals are the splitting's at many steps (the plan by tolerance), with
    // a coarse phase at a quarter of them.
    let eight = mirrored();
    let (scheme, n_sub) = crate::sweep::plan::TimeScheme::for_scenario(&eight);
    assert_eq!(
        scheme,
        crate::sweep::plan::TimeScheme::Paper(crate::sweep::paper::Scheme::Splitting)
    );
    let o = Objective::new(&eight, Criterion::WorstCase).unwrap();
    let c = coarse_in_time(&eight, &o).unwrap().expect("a coarse phase");
    let quarter = Objective::with_time_scheme(
        &eight,
        Criterion::WorstCase,
        scheme,
        n_sub / COARSE_TIME_FACTOR,
    )
    .unwrap();
    assert_eq!(c.time_scheme(), quarter.time_scheme());
    assert!(
        c.time_scheme().1 < n_sub / 2,
        "{:?} of {n_sub}",
        c.time_scheme()
    );
}

/// The paper's actuator (ξ0 = 0.5, its own mirror image) on a short horizon.
fn mirrored() -> Scenario {
    Scenario::from_json(r#"{"intervals": 8, "modes": 6}"#).unwrap()
}

fn every_start() -> Options {
    Options {
        symmetry: false,
        ..Options::default()
    }
}

#[test]
fn an_image_start_gets_the_mirrored_solution_of_the_start_run() {
    let s = mirrored();
    let starts = default_starts(&s);
    let solve = |options: Options| {
        let mut run = share(&s, &starts, 0, 1, options);
        run.run_to_end().unwrap();
        (run.result().unwrap().clone(), run.solutions)
    };
    let (mapped, mapped_solutions) = solve(Options::default());
    let (all, all_solutions) = solve(every_start());
    assert_eq!(mapped.runs.len(), all.runs.len());
    let images: Vec<&RunSummary> = mapped
        .runs
        .iter()
        .filter(|r| r.image_of.is_some())
        .collect();
    assert_eq!(images.len(), 4, "the four ∓ starts");
    assert!(all.runs.iter().all(|r| r.image_of.is_none()));
    // The same minima, at the costs running every start finds.
    assert_eq!(mapped.minima.len(), all.minima.len());
    for (a, b) in mapped.minima.iter().zip(&all.minima) {
        assert!((a.cost.total - b.cost.total).abs() <= 1e-9 * b.cost.total);
    }
    assert_eq!(
        mapped.best.image_of, None,
        "the best is a start that was run"
    );
    let mut objective = Objective::new(&s, Criterion::WorstCase).unwrap();
    for (k, r) in mapped.runs.iter().enumerate() {
        let Some(of) = &r.image_of else { continue };
        let image = &mapped_solutions[k];
        let original = mapped_solutions.iter().find(|m| &m.start == of).unwrap();
        assert_eq!(image.image_of.as_ref(), Some(of));
        assert_eq!((image.iterations, image.evaluations), (0, 1));
        for (a, b) in image.trajectory.iter().zip(&original.trajectory) {
            assert!((a[0] - (1.0 - b[0])).abs() < 1e-14);
        }
        // the cost stated is the image's own, to round-off
        let own = objective.evaluate(&image.flat_guidance()).unwrap().total;
        assert!(
            (own - image.cost.total).abs() <= 1e-13 * own,
            "{own} vs {}",
            image.cost.total
        );
        // and the run it stands for, when done, ends where the image is
        let real = &all_solutions[k];
        assert!((real.cost.total - image.cost.total).abs() <= 1e-9 * real.cost.total);
        let gap = real
            .trajectory
            .iter()
            .zip(&image.trajectory)
            .map(|(a, b)| (a[0] - b[0]).abs())
            .fold(0.0, f64::max);
        assert!(gap < 1e-4, "start {k}: trajectories {gap} apart");
    }
}

#[test]
fn shares_of_orbits_merged_equal_the_one_call_multistart() {
    let s = mirrored();
    let starts = default_starts(&s);
    let whole = one_call(&s, starts.clone());
    let shares = |w: usize, options: Options| -> Multistart {
        let parts = (0..w)
            .map(|first| {
                let mut run = share(&s, &starts, first, w, options);
                run.run_to_end().unwrap().clone()
            })
            .collect();
        merge(parts).unwrap()
    };
    // 5 orbits: shares of 3 and 2 orbits, or of 2, 2 and 1
    for w in [2, 3] {
        assert_eq!(shares(w, Options::default()), whole, "W = {w}");
    }
    // More shares than orbits: each runs its own starts, as without symmetry.
    let mut run = share(&s, &starts, 0, 1, every_start());
    let all = run.run_to_end().unwrap().clone();
    assert_eq!(shares(6, Options::default()), all);
}

/// In 2D every AP run is continued with smoothing; its phases advance one iteration a step
/// like the run itself (a caller keeps reporting and can stop between them), to the
/// solution the unstepped [`crate::optimize::solve_from`] gives.
#[test]
fn the_smoothing_continuation_advances_one_iteration_a_step() {
    let s = Scenario::from_json(
        r#"{"dimension": 2, "modes": 3, "intervals": 4, "advection": [0.3, 0.1],
            "actuators": [{"start": [0.3, 0.6]}]}"#,
    )
    .unwrap();
    let starts = default_starts(&s);
    let mut run = share(&s, &starts, 1, 13, every_start());
    let (mut steps, mut last) = (0, 0);
    while !run.step().unwrap() {
        steps += 1;
        let r = run.report();
        assert!(
            r.iteration >= last,
            "iterations {last} then {}",
            r.iteration
        );
        last = r.iteration;
    }
    let sol = run.result().unwrap().best.clone();
    assert!(
        sol.smoothed || sol.crossing || sol.iterations > last,
        "the continuation ran"
    );
    assert!(
        steps >= sol.iterations,
        "{steps} steps for {} iterations",
        sol.iterations
    );
    let once =
        crate::optimize::solve_from(&s, Criterion::WorstCase, &starts[1].guidance, every_start())
            .unwrap();
    assert_eq!(sol.cost, once.cost);
    assert_eq!(
        (sol.iterations, sol.evaluations),
        (once.iterations, once.evaluations)
    );
}

#[test]
fn an_empty_share_is_refused() {
    let s = small();
    let one = starts_with_warm(&s, Some(vec![0.0; s.intervals * s.m()]), false);
    assert_eq!(one.len(), 1);
    assert!(MultistartRun::new(&s, Criterion::WorstCase, one, 1, 2, Options::default()).is_err());
}

#[test]
fn costs_that_tie_rank_in_start_order_and_others_by_cost() {
    let s = small();
    let base = one_call(&s, default_starts(&s)).best;
    let c = base.cost.total;
    let with = |label: &str, cost: f64| {
        let mut sol = base.clone();
        sol.start = label.into();
        sol.cost.total = cost;
        sol
    };
    // "a" is 1e-13 above "b": a tie, so the earlier start ranks first, in gather and in the
    // merge of two shares alike.
    let tied = gather(vec![with("a", c * (1.0 + 1e-13)), with("b", c)]).unwrap();
    assert_eq!(tied.best.start, "a");
    assert_eq!(tied.minima.len(), 1, "the same minimum");
    let shares = [with("a", c * (1.0 + 1e-13)), with("b", c)]
        .into_iter()
        .map(|sol| gather(vec![sol]).unwrap())
        .collect();
    assert_eq!(merge(shares).unwrap().best.start, "a");
    // 1e-9 above: not a tie, the lower cost ranks first.
    let apart = gather(vec![with("a", c * (1.0 + 1e-9)), with("b", c)]).unwrap();
    assert_eq!(apart.best.start, "b");
    // A tie does not pull a cost from further off forward: "c" is 2 ties above "a".
    let chain = gather(vec![
        with("c", c * (1.0 + 2.0 * COST_TIE)),
        with("a", c * (1.0 + 0.9 * COST_TIE)),
        with("b", c),
    ])
    .unwrap();
    assert_eq!(chain.best.start, "a");
}
