//! The command line on 2D and advection scenarios: `solve` writes guidance rows of m·d numbers
//! and the top eigenspace, `simulate` writes z on an x × y grid per time step with the closed
//! loop equal to its Riccati prediction, `compare` keeps V(P1) ≤ V(AP), `sweep` runs over a grid
//! of 2D starts, and a 1D field in a 2D scenario is refused with exit status 2.
#![cfg(not(target_arch = "wasm32"))]

#[path = "common/cli.rs"]
mod cli;
use cli::*;

use serde_json::Value;

const SMALL_2D: &str = r#"{"dimension": 2, "modes": 2, "intervals": 3, "advection": [0.4, 0.1],
    "actuators": [{"start": [0.3, 0.5], "half_width": 0.15}]}"#;

#[test]
fn solve_then_simulate_a_2d_scenario() {
    let d = dir("solve");
    let s = d.join("s.json");
    std::fs::write(&s, SMALL_2D).unwrap();
    let r = d.join("r.json");
    ok(&["solve", s.to_str().unwrap(), "--out", r.to_str().unwrap()]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&r).unwrap()).unwrap();
    assert_eq!(v["guidance"].as_array().unwrap().len(), 3);
    assert_eq!(v["guidance"][0].as_array().unwrap().len(), 2);
    assert_eq!(v["trajectory"][0], serde_json::json!([0.3, 0.5]));
    assert!(v["top_eigenspace"]["multiplicity"].as_u64().unwrap() >= 1);
    assert_eq!(v["scenario"]["dimension"], 2);
    let csv = d.join("sim.csv");
    let o = ok(&[
        "simulate",
        r.to_str().unwrap(),
        "--grid",
        "4",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("t,norm,u1,xi1x,xi1y,z(0;0),z(0.333333;0)"),
        "{header}"
    );
    assert_eq!(header.split(',').count(), 5 + 16);
    let summary = String::from_utf8_lossy(&o.stdout).into_owned();
    let rel: f64 = summary
        .split("relative difference ")
        .nth(1)
        .and_then(|t| t.split(')').next())
        .and_then(|t| t.parse().ok())
        .expect("the summary states the relative difference");
    assert!(rel < 1e-5, "{summary}");
}

#[test]
fn compare_and_sweep_take_2d_scenarios() {
    let d = dir("compare");
    let s = d.join("s.json");
    std::fs::write(&s, SMALL_2D).unwrap();
    let o = ok(&["compare", s.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let num = |key: &str| -> f64 {
        text.split(key)
            .nth(1)
            .and_then(|t| t.split_whitespace().next())
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("{key} in {text}"))
    };
    assert!(num("V(P1) = ") <= num("V(AP) = ") * (1.0 + 1e-12));
    let o = ok(&[
        "sweep",
        s.to_str().unwrap(),
        "--xi0",
        "0.3,0.7",
        "--aic2",
        "1",
    ]);
    let csv = String::from_utf8_lossy(&o.stdout).into_owned();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "xi0,yi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    let starts: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(starts, vec![(0.3, 0.3), (0.7, 0.3), (0.3, 0.7), (0.7, 0.7)]);
    for r in &rows {
        assert!(r[4] <= r[3] * (1.0 + 1e-12), "V(P1) > V(AP) at {r:?}");
    }
}

#[test]
fn a_1d_start_in_a_2d_scenario_is_refused_naming_the_field() {
    let d = dir("bad");
    let s = d.join("s.json");
    std::fs::write(&s, r#"{"dimension": 2, "actuators": [{"start": 0.4}]}"#).unwrap();
    let o = run(&["solve", s.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        e.contains("actuators[0].start: got 0.4; allowed: a list [x, y]"),
        "{e}"
    );
}
