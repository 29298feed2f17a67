//! The CLI for scripting (issue 28, item 3): `--set PATH=VALUE` on every command, `solve
//! --tolerance / --max-iterations / --warm-start`, `simulate` of AP's guidance on a known z0,
//! and `sweep --grid` over any fields and teams. Each checked against what the same scenario
//! written out by hand gives. Nothing here is timed.
#![cfg(not(target_arch = "wasm32"))]

#[path = "common/cli.rs"]
mod cli;
use cli::*;

/// A small scenario: solves in a fraction of a second.
const SMALL: &str = r#"{"modes": 6, "intervals": 10}"#;

fn cost(path: &std::path::Path) -> f64 {
    json(path)["cost"]["total"].as_f64().unwrap()
}

#[test]
fn set_edits_the_scenario_as_writing_it_out_would() {
    let d = dir("script-set");
    let by_hand = write(
        &d,
        "hand.json",
        r#"{"modes": 6, "intervals": 10, "actuators": [{}, {"start": 0.7}]}"#,
    );
    let small = write(&d, "small.json", SMALL);
    let (a, b) = (d.join("a.json"), d.join("b.json"));
    ok(&["solve", &by_hand, "--out", a.to_str().unwrap()]);
    ok(&[
        "solve",
        &small,
        "--set",
        "actuators[1].start=0.7",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert_eq!(json(&a)["scenario"], json(&b)["scenario"]);
    assert_eq!(cost(&a), cost(&b));
    // the edited field's own error, and the assignment's
    bad(
        &["solve", &small, "--set", "modes=0"],
        &["modes: got 0; allowed: a whole number in [1, 64]"],
    );
    bad(
        &["compare", &small, "--set", "modes"],
        &["--set modes: got no '='"],
    );
    bad(
        &["sweep", &small, "--set", "actuators[5].start=0.1"],
        &["--set actuators[5].start: got [5] of a list of 1"],
    );
    bad(
        &["solve", "--set", "actuators[0].xi0=0.3"],
        &["actuators[0].xi0: unknown field (did you mean start?)"],
    );
}

#[test]
fn solve_takes_a_stopping_rule_and_a_warm_start() {
    let d = dir("script-solve");
    let small = write(&d, "small.json", SMALL);
    let (first, loose, warm) = (
        d.join("first.json"),
        d.join("loose.json"),
        d.join("warm.json"),
    );
    ok(&["solve", &small, "--out", first.to_str().unwrap()]);
    ok(&[
        "solve",
        &small,
        "--tolerance",
        "1e-4",
        "--max-iterations",
        "3",
        "--out",
        loose.to_str().unwrap(),
    ]);
    let capped = json(&loose);
    for run in capped["runs"].as_array().unwrap() {
        assert!(run["iterations"].as_u64().unwrap() <= 3, "{run}");
    }
    assert!(cost(&loose) >= cost(&first));
    ok(&[
        "solve",
        &small,
        "--warm-start",
        first.to_str().unwrap(),
        "--out",
        warm.to_str().unwrap(),
    ]);
    let w = json(&warm);
    let from_warm = w["runs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["start"] == "warm start")
        .expect("a run from the warm start");
    assert!((from_warm["cost"].as_f64().unwrap() - cost(&first)).abs() <= 1e-9 * cost(&first));
    assert!(
        from_warm["iterations"].as_u64().unwrap() < 10,
        "{from_warm}"
    );
    bad(
        &["solve", "--tolerance", "1"],
        &["--tolerance: got 1e0; allowed: a relative cost change in [1e-15, 1e-4]"],
    );
    bad(
        &["solve", "--max-iterations", "0"],
        &["--max-iterations: got 0; allowed: a whole number in [1, 100000]"],
    );
    bad(
        &["solve", "--warm-start", first.to_str().unwrap()],
        &[
            "--warm-start",
            "its guidance is for AP, K = 10",
            "allowed: a result of the same problem and shape (AP, K = 100",
        ],
    );
}

#[test]
fn simulate_runs_ap_guidance_on_a_known_initial_condition() {
    let d = dir("script-simulate");
    let small = write(&d, "small.json", SMALL);
    let ap = d.join("ap.json");
    ok(&["solve", &small, "--out", ap.to_str().unwrap()]);
    let worst = stderr(&ok(&["simulate", ap.to_str().unwrap()]));
    assert!(worst.contains("z0 = AP's worst case"), "{worst}");
    let z0 = "initial_condition.coefficients=[1,0,0,0,0,0]";
    let known = stderr(&ok(&["simulate", ap.to_str().unwrap(), "--set", z0]));
    assert!(
        known.contains("z0 = the scenario's initial_condition"),
        "{known}"
    );
    // its cost is Z0ᵀ S_N(0) Z0 under AP's guidance, at most V(AP)'s PDE part (the worst case)
    let j = |text: &str| -> f64 {
        let at = text.find("J = ").unwrap() + 4;
        text[at..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let pde = json(&ap)["cost"]["pde"].as_f64().unwrap();
    assert!(
        j(&known) < j(&worst) && (j(&worst) - pde).abs() < 1e-5 * pde,
        "{known} {worst}"
    );
    bad(
        &[
            "simulate",
            ap.to_str().unwrap(),
            "--set",
            "initial_condition.coefficients=[1,0]",
        ],
        &["scenario.initial_condition.coefficients: got 2 values; allowed: a list of exactly 6"],
    );
}

#[test]
fn a_sweep_over_fields_gives_each_points_own_solve() {
    let d = dir("script-grid");
    let small = write(&d, "small.json", SMALL);
    let o = ok(&[
        "sweep",
        &small,
        "--grid",
        "actuators[0].start=0.3,0.7",
        "--grid",
        "ic_norm_squared=1,2",
        "--jobs",
        "2",
    ]);
    let text = stdout(&o);
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("actuators[0].start,ic_norm_squared,v_ap,v_p1,v_stationary,iterations,seconds")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let points: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(points, [(0.3, 1.0), (0.3, 2.0), (0.7, 1.0), (0.7, 2.0)]);
    // the mirror: ξ0 = 0.3 and 0.7 cost the same; and each row is its own scenario's solve
    for (a, b) in [(0, 2), (1, 3)] {
        assert!((rows[a][2] - rows[b][2]).abs() < 1e-8 * rows[a][2]);
    }
    let one = d.join("one.json");
    ok(&[
        "solve",
        &small,
        "--set",
        "actuators[0].start=0.7",
        "--set",
        "ic_norm_squared=2",
        "--out",
        one.to_str().unwrap(),
    ]);
    assert!((rows[3][2] - cost(&one)).abs() <= 1e-12 * cost(&one));
    assert!(
        rows.iter().all(|r| r[3] <= r[2] * (1.0 + 1e-9)),
        "V(P1) ≤ V(AP)"
    );
    bad(
        &["sweep", &small, "--grid", "modes=0,6"],
        &["grid point modes = 0: modes: got 0; allowed: a whole number in [1, 64]"],
    );
    bad(
        &["sweep", "--grid", "modes=3", "--xi0", "0.3"],
        &["cannot be used with"],
    );
}
