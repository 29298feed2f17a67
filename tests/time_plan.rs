//! The time plan (`sweep::plan`, issue 27 item 4): the steps it chooses hold the cost of a
//! solve's optimum within the time tolerance, checked against RK4 at many more steps (a
//! scheme and step the plan did not choose), and the choice is made once per model, not again
//! when only the starts change.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::analysis::accuracy::error_estimate;
use diffusion_guidance::optimize::{self, Options};
use diffusion_guidance::sweep::plan::{
    self, plan_key, plans_computed, rk4_steps_per_interval, time_tolerance, TimeScheme,
};
use diffusion_guidance::{Criterion, Objective, Scenario};

fn scenario(json: &str) -> Scenario {
    diffusion_guidance::validate(json).expect("valid")
}

/// Solves `json` (AP, multistart) and checks its optimum's cost on the plan's steps against
/// RK4 at 8 times its stable step count, which itself moves by under a tenth of the tolerance
/// from 4 times: the actual error and the reported error bar are both within
/// [`time_tolerance`].
fn meets_the_tolerance_at_its_optimum(json: &str) {
    let s = scenario(json);
    let tol = time_tolerance(&s);
    let (scheme, n_sub) = TimeScheme::for_scenario(&s);
    let best = optimize::solve(&s, Criterion::WorstCase, &[], Options::default())
        .expect("solves")
        .best;
    let p = best.flat_guidance();
    let cost = Objective::new(&s, Criterion::WorstCase)
        .unwrap()
        .evaluate(&p)
        .unwrap()
        .total;
    let rk4 = |factor: usize| {
        Objective::with_steps_per_interval(
            &s,
            Criterion::WorstCase,
            factor * rk4_steps_per_interval(&s),
        )
        .unwrap()
        .evaluate(&p)
        .unwrap()
        .total
    };
    let (coarse, fine) = (rk4(4), rk4(8));
    let settled = (coarse - fine).abs() / fine;
    let error = (cost - fine).abs() / fine;
    let bar = error_estimate(&s, &Criterion::WorstCase, &p).unwrap().time / cost;
    println!(
        "{json}: {scheme:?} at {n_sub} steps per interval, time error {error:.2e} (bar \
         {bar:.2e}) of the tolerance {tol:e}; RK4 at 4× and 8× its {} steps agree to {settled:.1e}",
        rk4_steps_per_interval(&s)
    );
    assert!(
        settled <= 0.1 * tol,
        "{json}: the reference moves {settled:e}"
    );
    assert!(error <= tol, "{json}: error {error:e} above {tol:e}");
    assert!(bar <= tol, "{json}: error bar {bar:e} above {tol:e}");
}

#[test]
fn the_plans_steps_meet_the_1d_tolerance_at_the_page_presets_optima() {
    for json in [
        "{}",
        r#"{"ic_norm_squared": 10}"#,
        r#"{"actuators": [{"start": 0.1}]}"#,
        r#"{"actuators": [{"start": 0.25}, {"start": 0.75}]}"#,
        r#"{"modes": 10, "intervals": 50, "actuators": [
            {"start": 0.2, "steering": 2, "guidance_weight": 0.05}, {"control_weight": 0.2},
            {"start": 0.8, "control_weight": 0.4, "steering": 0.5, "guidance_weight": 0.2}]}"#,
        // few long intervals: the estimate's coarse level is raised to 8 steps
        r#"{"intervals": 8, "modes": 6}"#,
    ] {
        meets_the_tolerance_at_its_optimum(json);
    }
}

#[test]
fn the_plans_steps_meet_the_2d_tolerance_at_the_page_presets_optima() {
    for json in [
        r#"{"dimension": 2, "modes": 3, "intervals": 10,
            "actuators": [{"start": [0.3, 0.3], "half_width": 0.05}]}"#,
        r#"{"dimension": 2, "modes": 3, "intervals": 10, "advection": [0.5, 0],
            "actuators": [{"start": [0.5, 0.25], "half_width": 0.05},
                          {"start": [0.5, 0.75], "half_width": 0.05}]}"#,
        r#"{"dimension": 2, "modes": 3, "intervals": 10, "advection": [2, 0],
            "actuators": [{"half_width": 0.05}]}"#,
        // raised to 6 modes per axis
        r#"{"dimension": 2, "modes": 6, "intervals": 10,
            "actuators": [{"start": [0.3, 0.3], "half_width": 0.05}]}"#,
        r#"{"dimension": 2, "modes": 6, "intervals": 10, "advection": [2, 0],
            "actuators": [{"half_width": 0.05}]}"#,
    ] {
        meets_the_tolerance_at_its_optimum(json);
    }
}

/// A re-solve with other starts (a drag moves only a start), or other mobility weights,
/// takes the plan already made: the key is the same, and the plan is not computed again, by
/// `Objective::new` either. Other modes are another model, with a plan of its own.
#[test]
fn a_re_solve_with_other_starts_takes_the_plan_made_once() {
    // horizon 0.93: a model no other test plans
    let s = scenario(
        r#"{"dimension": 2, "modes": 4, "intervals": 12, "horizon": 0.93, "advection": [0.4, 0.1],
            "actuators": [{"start": [0.3, 0.5], "half_width": 0.1},
                          {"start": [0.7, 0.5], "half_width": 0.1}]}"#,
    );
    let before = plans_computed();
    let plan = TimeScheme::for_scenario(&s);
    assert_eq!(
        plans_computed(),
        before + 1,
        "the first solve computes the plan"
    );

    let mut dragged = s.clone();
    for (i, start) in [[0.35, 0.55], [0.62, 0.41]].iter().enumerate() {
        dragged.set_start(i, start);
    }
    dragged.actuators[1].guidance_weight = 0.4;
    dragged.actuators_y[0].target = 0.2;
    assert_ne!(dragged, s);
    assert_eq!(plan_key(&dragged), plan_key(&s));
    assert_eq!(TimeScheme::for_scenario(&dragged), plan);
    let objective = Objective::new(&dragged, Criterion::WorstCase).unwrap();
    assert_eq!(objective.time_scheme(), plan);
    assert_eq!(plans_computed(), before + 1, "found, not computed again");

    let mut other = s.clone();
    other.modes = 5;
    assert_ne!(plan_key(&other), plan_key(&s));
    TimeScheme::for_scenario(&other);
    assert_eq!(plans_computed(), before + 2, "another model, another plan");
}

/// A model and its mirror images (the flow reversed) and its swap on the square have equal
/// costs, and so one plan: else their costs would differ by their time errors.
#[test]
fn a_model_and_its_mirror_images_share_one_plan() {
    let s = scenario(
        r#"{"dimension": 2, "modes": 4, "intervals": 6, "advection": [0.3, -0.2],
            "actuators": [{"start": [0.3, 0.6], "half_width": 0.1}]}"#,
    );
    let mut mirrored = s.clone();
    mirrored.advection = -s.advection;
    mirrored.set_start(0, &[0.7, 0.6]);
    let mut swapped = s.clone();
    (swapped.advection, swapped.advection_y) = (s.advection_y, s.advection);
    swapped.set_start(0, &[0.6, 0.3]);
    for image in [&mirrored, &swapped] {
        assert_eq!(plan_key(image), plan_key(&s));
        assert_eq!(
            TimeScheme::for_scenario(image),
            TimeScheme::for_scenario(&s)
        );
    }
    let mut other = s.clone();
    other.advection = 0.5;
    assert_ne!(
        plan_key(&other),
        plan_key(&s),
        "another flow is another model"
    );
}

/// The splitting is the plan's scheme unless RK4 needs fewer steps than a ratio of the
/// splitting's: on a single long interval the splitting would need more than
/// `MAX_SPLITTING_STEPS`, and RK4 is chosen, at least at its stable step; the paper example
/// keeps the splitting at 8 steps.
#[test]
fn rk4_is_chosen_only_where_the_splitting_needs_far_more_steps() {
    use diffusion_guidance::sweep::paper::Scheme;
    let long = scenario(r#"{"intervals": 1, "modes": 6}"#);
    let (scheme, n_sub) = TimeScheme::for_scenario(&long);
    assert_eq!(scheme, TimeScheme::Paper(Scheme::Rk4));
    assert!(n_sub >= rk4_steps_per_interval(&long));
    let split = plan::estimate::splitting_steps(&plan_key(&long));
    assert!(
        split.is_none_or(|n| n > plan::SPLITTING_STEP_RATIO * n_sub),
        "the splitting would take {split:?}"
    );
    let paper = scenario("{}");
    assert_eq!(
        TimeScheme::for_scenario(&paper),
        (TimeScheme::Paper(Scheme::Splitting), 8)
    );
}
