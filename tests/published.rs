//! The numbers the README publishes (docs/published.json lists them, scripts/published.mjs
//! writes them from the binary) against what the library computes now, each within the
//! digits it is written to; the Fig. 1 table against docs/sweep.csv; and two of
//! docs/sweep.csv's rows against a fresh solve of their points. A change that moves a
//! published number fails here until `node scripts/published.mjs` is run.
#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::analysis;
use diffusion_guidance::format::grid::{point_scenario, Point};
use diffusion_guidance::io::csv::{parse_sweep, SweepRow};
use diffusion_guidance::optimize::{self, Options};
use diffusion_guidance::{Criterion, Scenario};
use regex::Regex;
use serde_json::Value;

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn spec() -> Value {
    serde_json::from_str(&read("docs/published.json")).unwrap()
}

/// What the library computes for a published key.
fn compute(key: &str) -> f64 {
    let paper = Scenario::default();
    match key {
        "paper.v_ap" => {
            optimize::solve(&paper, Criterion::WorstCase, &[], Options::default())
                .unwrap()
                .best
                .cost
                .total
        }
        "paper.v_p1" => {
            analysis::compare(&paper, Options::default())
                .unwrap()
                .1
                .best
                .cost
                .total
        }
        other => panic!("docs/published.json names {other}, which this test does not compute"),
    }
}

#[test]
fn each_published_number_is_what_the_library_computes_within_its_digits() {
    let spec = spec();
    for n in spec["numbers"].as_array().unwrap() {
        let (key, file) = (n["key"].as_str().unwrap(), n["file"].as_str().unwrap());
        let digits = n["digits"].as_u64().unwrap() as i32;
        let re = Regex::new(n["pattern"].as_str().unwrap()).unwrap();
        let text = read(file);
        let caps = re
            .captures(&text)
            .unwrap_or_else(|| panic!("{file}: the pattern of {key} is not found"));
        let shown: f64 = caps[1].parse().unwrap();
        let now = compute(key);
        let half_unit = 0.5 * 10f64.powi(-digits);
        assert!(
            (shown - now).abs() <= half_unit * (1.0 + 1e-6),
            "{file} publishes {key} = {shown}; the library gives {now:.12} (run node scripts/published.mjs)"
        );
    }
    for t in spec["timings"].as_array().unwrap() {
        let re = Regex::new(t["pattern"].as_str().unwrap()).unwrap();
        assert!(
            re.is_match(&read(t["file"].as_str().unwrap())),
            "{}",
            t["key"]
        );
    }
}

#[test]
fn the_fig1_table_is_docs_sweep_csv_and_its_rows_are_what_a_solve_gives() {
    let spec = spec();
    let t = &spec["sweep_table"];
    let digits = t["digits_after_point"].as_u64().unwrap() as i32;
    let rows = parse_sweep(&read(t["csv"].as_str().unwrap())).unwrap();
    let text = read(t["file"].as_str().unwrap());
    let table: Vec<Vec<f64>> = text
        .lines()
        .skip_while(|l| !l.starts_with("| ξ0 | V(AP)"))
        .skip(2)
        .take_while(|l| l.starts_with("| "))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().parse().unwrap())
                .collect()
        })
        .collect();
    let aic2 = [1.0, 10.0];
    assert_eq!(table.len() * aic2.len(), rows.len(), "a table row per ξ0");
    let half_unit = 0.5 * 10f64.powi(-digits) * (1.0 + 1e-9);
    for line in &table {
        for (k, &a) in aic2.iter().enumerate() {
            let r = rows
                .iter()
                .find(|r| r.xi0 == line[0] && r.aic2 == a)
                .unwrap_or_else(|| panic!("no CSV row at ξ0 = {}, a_IC² = {a}", line[0]));
            for (j, v) in [r.v_ap, r.v_p1, r.v_stationary].into_iter().enumerate() {
                let shown = line[1 + 3 * k + j];
                assert!(
                    (shown - v).abs() <= half_unit,
                    "ξ0 = {}: {shown} vs the CSV's {v}",
                    line[0]
                );
            }
        }
    }
    // two points solved afresh, as `figures` solved them: the same numbers
    let paper = Scenario::default();
    for (xi0, aic2) in [(0.5, 1.0), (0.3, 10.0)] {
        let p = Point {
            xi0,
            yi0: None,
            aic2,
        };
        let s = point_scenario(&paper, &p).unwrap();
        let now = SweepRow::solve(&p, &s, Options::default(), false).unwrap();
        let saved = rows
            .iter()
            .find(|r| r.xi0 == xi0 && r.aic2 == aic2)
            .unwrap();
        for (what, a, b) in [
            ("V(AP)", now.v_ap, saved.v_ap),
            ("V(P1)", now.v_p1, saved.v_p1),
            ("parked", now.v_stationary, saved.v_stationary),
        ] {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs(),
                "docs/sweep.csv at ξ0 = {xi0}, a_IC² = {aic2}: {what} {b} saved, {a} now (run node scripts/published.mjs)"
            );
        }
    }
}
