//! The command line on 2D and advection scenarios: `solve` writes guidance rows of m·d numbers
//! and the top eigenspace, `simulate` writes z on an x × y grid per time step with the closed
//! loop equal to its Riccati prediction, `compare`'s P1 wins from its own starts, `sweep`'s rows are
//! `solve` and `compare` at their points and mirror each other in still water, and a 1D field in a 2D scenario is refused with exit status 2.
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
    assert!(v["certificate"]["multiplicity"].as_u64().unwrap() >= 1);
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

/// The 2D scenario with the actuator's start at (x, y), and `extra` top-level fields.
fn at(x: f64, y: f64, advection: &str) -> String {
    format!(
        r#"{{"dimension": 2, "modes": 2, "intervals": 3, "advection": {advection},
            "actuators": [{{"start": [{x}, {y}], "half_width": 0.15}}]}}"#
    )
}

fn rows_of(csv: &str) -> Vec<Vec<f64>> {
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "xi0,yi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds"
    );
    lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

#[test]
fn compare_and_sweep_take_2d_scenarios() {
    let d = dir("compare");
    let s = d.join("s.json");
    std::fs::write(&s, SMALL_2D).unwrap();
    let out = d.join("c.json");
    ok(&[
        "compare",
        s.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let c: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let (v_ap, v_p1) = (c["v_ap"].as_f64().unwrap(), c["v_p1"].as_f64().unwrap());
    // V(P1) ≤ V(AP) would hold by construction from the "AP optimum" start; P1 solved from
    // its own starts alone ends at the same minimum, from the start that won in `compare`.
    let p1_scenario = d.join("p1.json");
    std::fs::write(&p1_scenario, c["p1"]["scenario"].to_string()).unwrap();
    let own = d.join("own.json");
    ok(&[
        "solve",
        p1_scenario.to_str().unwrap(),
        "--known-ic",
        "--out",
        own.to_str().unwrap(),
    ]);
    let own: Value = serde_json::from_str(&std::fs::read_to_string(&own).unwrap()).unwrap();
    let v_own = own["cost"]["total"].as_f64().unwrap();
    assert_ne!(c["p1"]["start"], "AP optimum", "{}", c["p1"]["runs"]);
    assert_eq!(c["p1"]["start"], own["start"]);
    assert!(
        rel(v_own, v_p1) < 1e-9,
        "P1 alone {v_own}, in compare {v_p1}"
    );
    assert!(
        v_own < v_ap,
        "P1 from its own starts {v_own} vs V(AP) {v_ap}"
    );

    // The sweep's rows are `solve` (V(AP)) and `compare` (V(P1)) at their points.
    let o = ok(&[
        "sweep",
        s.to_str().unwrap(),
        "--xi0",
        "0.3,0.7",
        "--aic2",
        "1",
    ]);
    let rows = rows_of(&String::from_utf8_lossy(&o.stdout));
    assert_eq!(rows.len(), 4);
    let starts: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(starts, vec![(0.3, 0.3), (0.7, 0.3), (0.3, 0.7), (0.7, 0.7)]);
    for (i, r) in rows.iter().enumerate() {
        let point = d.join(format!("point{i}.json"));
        std::fs::write(&point, at(r[0], r[1], "[0.4, 0.1]")).unwrap();
        let res = d.join(format!("point{i}.out.json"));
        if i == 0 {
            ok(&[
                "compare",
                point.to_str().unwrap(),
                "--out",
                res.to_str().unwrap(),
            ]);
            let c: Value = serde_json::from_str(&std::fs::read_to_string(&res).unwrap()).unwrap();
            assert!(
                rel(c["v_ap"].as_f64().unwrap(), r[3]) < 1e-9,
                "{c} vs {r:?}"
            );
            assert!(
                rel(c["v_p1"].as_f64().unwrap(), r[4]) < 1e-9,
                "{c} vs {r:?}"
            );
        } else {
            ok(&[
                "solve",
                point.to_str().unwrap(),
                "--out",
                res.to_str().unwrap(),
            ]);
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&res).unwrap()).unwrap();
            let v_ap = v["cost"]["total"].as_f64().unwrap();
            assert!(
                rel(v_ap, r[3]) < 1e-9,
                "row {r:?}: solve gives V(AP) {v_ap}"
            );
        }
    }
    // The flow [0.4, 0.1] breaks the mirrors: the corners differ.
    assert!(rel(rows[0][3], rows[1][3]) > 1e-3, "{rows:?}");

    // In still water the four starts are images of each other under the square's mirrors,
    // so every row has the same V(AP) and parked cost (V(P1) only up to the worst case's
    // eigenvector, which a near-double λ_max leaves ill-determined).
    let still = d.join("still.json");
    std::fs::write(&still, at(0.3, 0.3, "[0, 0]")).unwrap();
    let o = ok(&[
        "sweep",
        still.to_str().unwrap(),
        "--xi0",
        "0.3,0.7",
        "--aic2",
        "1",
    ]);
    let rows = rows_of(&String::from_utf8_lossy(&o.stdout));
    for r in &rows[1..] {
        for col in [3, 5] {
            assert!(
                rel(r[col], rows[0][col]) < 1e-9,
                "column {col}: {r:?} vs the mirror image {:?}",
                rows[0]
            );
        }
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
