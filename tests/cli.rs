//! Integration tests of the `diffusion-guidance` binary: every subcommand on small, fast
//! scenarios, bad input, the solve → simulate round trip, and the sweep's symmetry in ξ0 and
//! V(P1) ≤ V(AP). Nothing here is timed.
#![cfg(not(target_arch = "wasm32"))]

#[path = "common/cli.rs"]
mod cli;
use cli::*;

use std::io::Write;
use std::process::Stdio;

use serde_json::Value;

/// A small scenario: solves in a fraction of a second.
const SMALL: &str = r#"{"modes": 6, "intervals": 10}"#;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn help_lists_every_subcommand() {
    let o = ok(&["--help"]);
    let text = stdout(&o);
    for sub in ["solve", "compare", "sweep", "simulate", "figures", "bench"] {
        assert!(text.contains(sub), "{text}");
    }
    ok(&["sweep", "--help"]);
}

#[test]
fn bad_input_gives_one_line_and_status_2() {
    let d = dir("bad");
    let missing = d.join("missing.json");
    let missing = missing.to_str().unwrap();
    let malformed = write(&d, "malformed.json", "{\"modes\": ");
    let invalid = write(&d, "invalid.json", r#"{"actuators": [{"half_width": 0}]}"#);
    let unknown = write(&d, "unknown.json", r#"{"colour": 1}"#);
    for sub in ["solve", "compare", "sweep", "simulate", "figures", "bench"] {
        bad(&[sub, missing], &[missing, "no such file"]);
        bad(&[sub, &malformed], &[&malformed, "not valid JSON"]);
    }
    for sub in ["solve", "compare", "sweep", "figures", "bench"] {
        bad(
            &[sub, &invalid],
            &[
                &invalid,
                "actuators[0].half_width",
                "got 0",
                "allowed: a number in [0.0001, 0.5]",
            ],
        );
        bad(&[sub, &unknown], &["colour: unknown field"]);
    }
    // A field error inside a result file names the path through `scenario`.
    let result = write(
        &d,
        "result.json",
        r#"{"scenario": {"modes": 0}, "cost": {"total": 1}}"#,
    );
    bad(&["solve", &result], &["scenario.modes", "[1, 64]"]);
    // P1 needs an initial condition.
    bad(&["solve", "--known-ic"], &["initial_condition"]);
    // A scenario is not a result: simulate needs guidance.
    let small = write(&d, "small.json", SMALL);
    bad(&["simulate", &small], &["guidance", "missing"]);
    // Options.
    bad(&["sweep", "--xi0", "0.9:0.1:0.1"], &["--xi0", "STOP"]);
    bad(
        &["sweep", "--aic2", "1,-1"],
        &["--aic2", "got -1; allowed: a number in (0, 1e6]"],
    );
    bad(
        &["sweep", "--xi0", "0.5,3"],
        &["actuators[0].start", "got 3"],
    );
    bad(&["solve", "--frobnicate"], &["--frobnicate"]);
    bad(&["simulate", &small, "--grid", "1"], &["--grid"]);
    bad(
        &[
            "solve",
            &small,
            "--out",
            d.join("no/such/dir/r.json").to_str().unwrap(),
        ],
        &["does not exist"],
    );
    let two = write(&d, "two.json", r#"{"actuators": [{}, {}]}"#);
    bad(&["sweep", &two], &["exactly 1"]);
}

#[test]
fn solve_writes_a_complete_result_that_simulate_and_solve_accept() {
    let d = dir("roundtrip");
    let small = write(&d, "small.json", SMALL);
    let result = d.join("result.json");
    let o = ok(&["solve", &small, "--out", result.to_str().unwrap()]);
    let summary = stdout(&o);
    for w in ["cost", "λ_max", "eigen-gap", "iterations", "minima", "time"] {
        assert!(summary.contains(w), "{summary}");
    }
    let r = json(&result);
    let (k, m, n) = (10, 1, 6);
    assert_eq!(r["scenario"]["modes"], 6);
    assert_eq!(r["scenario"]["diffusivity"], 0.01, "defaults filled in");
    assert_eq!(r["scenario"]["actuators"][0]["half_width"], 0.005);
    assert_eq!(r["problem"], "AP");
    let c = &r["cost"];
    let (total, pde, mobility) = (
        c["total"].as_f64().unwrap(),
        c["pde"].as_f64().unwrap(),
        c["mobility"].as_f64().unwrap(),
    );
    // The mobility part by hand: the paper's J_m = Σ_k γ p_k² Δt (q = q_f = 0, p piecewise
    // constant); the PDE part is checked against the closed loop's cost below.
    let gamma = r["scenario"]["actuators"][0]["guidance_weight"]
        .as_f64()
        .unwrap();
    let dt = r["scenario"]["horizon"].as_f64().unwrap() / k as f64;
    let by_hand: f64 = r["guidance"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| gamma * row[0].as_f64().unwrap().powi(2) * dt)
        .sum();
    assert!(
        rel(mobility, by_hand) < 1e-12,
        "J_m {mobility} vs Σ γ p² Δt {by_hand}"
    );
    assert!(rel(total, pde + mobility) < 1e-12);
    assert!(r["lambda_max"].as_f64().unwrap() > 0.0);
    assert!(r["eigen_gap"].as_f64().unwrap() >= 0.0);
    assert_eq!(r["guidance"].as_array().unwrap().len(), k);
    assert_eq!(r["guidance"][0].as_array().unwrap().len(), m);
    assert_eq!(r["trajectory"].as_array().unwrap().len(), k + 1);
    assert_eq!(r["trajectory"][0][0], 0.5);
    assert_eq!(r["worst_case_ic"].as_array().unwrap().len(), n);
    assert_eq!(r["worst_case_profile"].as_array().unwrap().len(), 101);
    assert!(r["iterations"].as_u64().unwrap() > 0);
    assert!(r["evaluations"].as_u64().unwrap() > 0);
    assert!(r["termination"].is_string());
    assert!(!r["minima"].as_array().unwrap().is_empty());

    // The result is a scenario input: solving it again gives the same scenario and cost.
    let again = d.join("again.json");
    ok(&[
        "solve",
        result.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    let a = json(&again);
    assert_eq!(a["scenario"], r["scenario"]);
    assert!(rel(a["cost"]["total"].as_f64().unwrap(), total) < 1e-12);

    // simulate: the closed-loop cost is the Riccati prediction, the PDE part of the cost.
    let sim = d.join("sim.json");
    let o = ok(&[
        "simulate",
        result.to_str().unwrap(),
        "--out",
        sim.to_str().unwrap(),
    ]);
    assert!(stdout(&o).contains("closed loop of AP"));
    let s = json(&sim);
    let j = s["cost"].as_f64().unwrap();
    assert!(rel(j, pde) < 1e-5, "{j} vs {pde}");
    assert!(rel(s["predicted_cost"].as_f64().unwrap(), pde) < 1e-9);
    assert!(
        (s["norms"][0].as_f64().unwrap() - 1.0).abs() < 1e-9,
        "‖a_IC v‖ = 1"
    );
    let steps = s["times"].as_array().unwrap().len();
    assert_eq!(s["field"].as_array().unwrap().len(), k + 1);
    assert_eq!(s["grid"].as_array().unwrap().len(), 51);

    // CSV on standard output: a header, one row per time step.
    let o = ok(&["simulate", result.to_str().unwrap(), "--grid", "11"]);
    let csv = stdout(&o);
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("t,norm,u1,xi1,z(0),z(0.1),"), "{header}");
    assert_eq!(header.split(',').count(), 4 + 11);
    assert_eq!(lines.clone().count(), steps);
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(last.len(), 15);
    assert!((last[0] - 1.0).abs() < 1e-12, "ends at t_f");
    assert!(stderr(&o).contains("closed loop"));
}

#[test]
fn solve_reads_standard_input_and_solves_p1() {
    let mut child = bin()
        .args(["solve", "-", "--known-ic", "--out", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(
            br#"{"modes": 6, "intervals": 10, "initial_condition": {"coefficients": [1, 0, 0.5, 0, 0, 0]}}"#,
        )
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let r: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["problem"], "P1");
    assert!(stderr(&o).contains("P1"), "the summary goes to stderr");
    // V(P1) for a nonzero z0 is positive.
    assert!(r["cost"]["total"].as_f64().unwrap() > 0.0);
}

#[test]
fn compare_writes_both_costs_and_the_gap() {
    let d = dir("compare");
    let small = write(
        &d,
        "small.json",
        r#"{"modes": 6, "intervals": 10, "actuators": [{"start": 0.3}]}"#,
    );
    let out = d.join("compare.json");
    let o = ok(&["compare", &small, "--out", out.to_str().unwrap()]);
    assert!(stdout(&o).contains("gap V(AP) − V(P1)"));
    let c = json(&out);
    let (ap, p1) = (c["v_ap"].as_f64().unwrap(), c["v_p1"].as_f64().unwrap());
    // V(AP) is what `solve` gives on the same scenario.
    let alone = d.join("ap.json");
    ok(&["solve", &small, "--out", alone.to_str().unwrap()]);
    let v_alone = json(&alone)["cost"]["total"].as_f64().unwrap();
    assert!(
        rel(ap, v_alone) < 1e-12,
        "compare's V(AP) {ap}, solve's {v_alone}"
    );
    // `compare` starts P1 at AP's optimum too, so V(P1) ≤ V(AP) holds there by construction.
    // Proposition 1 as an outcome: `solve` on P1's half (its own starts only) ends at or
    // below V(AP) as well, at the minimum `compare` found, from the start that won there.
    let p1_scenario = write(&d, "p1.json", &c["p1"]["scenario"].to_string());
    let own = d.join("own.json");
    ok(&[
        "solve",
        &p1_scenario,
        "--known-ic",
        "--out",
        own.to_str().unwrap(),
    ]);
    let own = json(&own);
    assert_eq!(own["problem"], "P1");
    let v_own = own["cost"]["total"].as_f64().unwrap();
    assert!(
        v_own <= ap * (1.0 + 1e-9),
        "P1 from its own starts {v_own} > V(AP) {ap}"
    );
    assert!(
        rel(p1, v_own) < 1e-9,
        "compare's V(P1) {p1}, P1 alone {v_own}"
    );
    assert_ne!(c["p1"]["start"], "AP optimum", "{}", c["p1"]["runs"]);
    assert_eq!(c["p1"]["start"], own["start"]);
    let gap = c["gap"].as_f64().unwrap();
    assert!(
        (gap - (v_alone - v_own)).abs() <= 1e-9 * v_alone,
        "gap {gap} vs {v_alone} − {v_own}"
    );
    assert_eq!(c["ap"]["cost"]["total"], c["v_ap"]);
    assert_eq!(c["p1"]["problem"], "P1");
    // P1's scenario carries AP's worst-case initial condition, so its half simulates.
    assert_eq!(
        c["p1"]["scenario"]["initial_condition"]["coefficients"],
        c["ap"]["worst_case_ic"]
    );
    let o = ok(&[
        "simulate",
        out.to_str().unwrap(),
        "--which",
        "p1",
        "--grid",
        "5",
    ]);
    assert!(stderr(&o).contains("closed loop of P1"));
    // And a compare result is a scenario input.
    ok(&["solve", out.to_str().unwrap()]);
}

#[test]
fn sweep_is_symmetric_in_xi0_and_agrees_with_compare() {
    let d = dir("sweep");
    let small = write(&d, "small.json", SMALL);
    let out = d.join("sweep.csv");
    let o = ok(&[
        "sweep",
        &small,
        "--xi0",
        "0.3:0.7:0.4",
        "--aic2",
        "1,10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(stderr(&o).contains("4/4"), "progress: {}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "xi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    let xi: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(xi, [(0.3, 1.0), (0.7, 1.0), (0.3, 10.0), (0.7, 10.0)]);
    // V(AP) and the parked cost are symmetric to 1e-6. So is V(P1) at a_IC² = 1; at
    // a_IC² = 10 AP's optimum sits at a near-double λ_max (relative eigen-gap ~6e-5 on this
    // scenario), so its eigenvector v, the initial condition a_IC·v given to P1, is
    // ill-determined and V(P1) is symmetric only to ~1e-4.
    for pair in rows.chunks(2) {
        let (a, b) = (&pair[0], &pair[1]);
        for col in 2..=4 {
            let tol = if col == 3 && a[1] == 10.0 { 1e-3 } else { 1e-6 };
            assert!(
                rel(a[col], b[col]) < tol,
                "column {col}: {} at ξ0 = 0.3 vs {} at 0.7",
                a[col],
                b[col]
            );
        }
    }
    // The sweep's single-threaded multistarts give what `compare` gives.
    let at = write(
        &d,
        "at.json",
        r#"{"modes": 6, "intervals": 10, "actuators": [{"start": 0.3}]}"#,
    );
    let c = d.join("compare.json");
    ok(&["compare", &at, "--out", c.to_str().unwrap()]);
    let c = json(&c);
    assert_eq!(c["v_ap"].as_f64().unwrap(), rows[0][2]);
    assert_eq!(c["v_p1"].as_f64().unwrap(), rows[0][3]);
    // One point at a time (multithreaded multistarts) gives the same values.
    let o = ok(&[
        "sweep", &small, "--xi0", "0.3", "--aic2", "10", "--jobs", "1",
    ]);
    let row: Vec<f64> = stdout(&o)
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(row[..6], rows[2][..6]);
    // Mobility pays on this scenario: the optimum is well below parking (which is one of the
    // nine starts, so "no worse" would hold by construction).
    for r in &rows {
        assert!(
            r[2] < 0.8 * r[4],
            "ξ0 = {}, a_IC² = {}: V(AP) {} vs parked {}",
            r[0],
            r[1],
            r[2],
            r[4]
        );
    }
}

#[test]
fn figures_draws_three_svgs_and_the_sweep() {
    let d = dir("figures");
    let small = write(&d, "small.json", SMALL);
    let out = d.join("figs");
    ok(&[
        "figures",
        &small,
        "--out-dir",
        out.to_str().unwrap(),
        "--xi0",
        "0.3:0.7:0.2",
        "--aic2",
        "1,10",
    ]);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6);
    // The CSV is the `sweep` command's (one point at a time, with its own threads).
    let o = ok(&["sweep", &small, "--xi0", "0.3:0.7:0.2", "--aic2", "1,10"]);
    let rows = |text: &str| -> Vec<Vec<f64>> {
        text.lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (fig_rows, sweep_rows) = (rows(&csv), rows(&stdout(&o)));
    for (a, b) in fig_rows.iter().zip(&sweep_rows) {
        assert_eq!(a[..6], b[..6], "figures' sweep.csv vs sweep");
    }
    // Fig. 1 plots those numbers: its top panel's four curves (V(AP), V(P1) for a_IC² = 1,
    // then 10) and its bottom panel's two gaps V(AP) − V(P1) are one affine map each of
    // (ξ0, value) to pixels, to the SVG's 0.01 px rounding.
    let fig1 = series(&std::fs::read_to_string(out.join("fig1.svg")).unwrap());
    assert_eq!(fig1.len(), 6, "six curves");
    let of = |aic2: f64, f: &dyn Fn(&Vec<f64>) -> f64| -> Vec<(f64, f64)> {
        fig_rows
            .iter()
            .filter(|r| r[1] == aic2)
            .map(|r| (r[0], f(r)))
            .collect()
    };
    let top: Vec<Vec<(f64, f64)>> = vec![
        of(1.0, &|r| r[2]),
        of(1.0, &|r| r[3]),
        of(10.0, &|r| r[2]),
        of(10.0, &|r| r[3]),
    ];
    assert_plotted("Fig. 1, top", &top, &fig1[..4]);
    let gaps = vec![of(1.0, &|r| r[2] - r[3]), of(10.0, &|r| r[2] - r[3])];
    assert_plotted("Fig. 1, gap", &gaps, &fig1[4..]);

    // Fig. 2 plots the closed loops of `compare` at ξ0 = 0.5 (the default `--at`), as
    // `simulate` writes them: per a_IC², AP's then P1's ‖Z(t)‖ (left) and ξ(t) (right).
    let fig2 = series(&std::fs::read_to_string(out.join("fig2.svg")).unwrap());
    assert_eq!(fig2.len(), 8);
    let (mut norms, mut positions, mut controls) = (Vec::new(), Vec::new(), Vec::new());
    for aic2 in [1, 10] {
        let point = write(
            &d,
            &format!("at{aic2}.json"),
            &format!(r#"{{"modes": 6, "intervals": 10, "ic_norm_squared": {aic2}}}"#),
        );
        let c = d.join(format!("compare{aic2}.json"));
        ok(&["compare", &point, "--out", c.to_str().unwrap()]);
        for which in ["ap", "p1"] {
            let o = ok(&[
                "simulate",
                c.to_str().unwrap(),
                "--which",
                which,
                "--grid",
                "2",
            ]);
            let table = rows(&stdout(&o));
            norms.push(table.iter().map(|r| (r[0], r[1])).collect::<Vec<_>>());
            positions.push(table.iter().map(|r| (r[0], r[3])).collect::<Vec<_>>());
            controls.push(table.iter().map(|r| (r[0], r[2])).collect::<Vec<_>>());
        }
    }
    let left: Vec<_> = fig2.iter().step_by(2).cloned().collect();
    let right: Vec<_> = fig2.iter().skip(1).step_by(2).cloned().collect();
    assert_plotted("Fig. 2, ‖Z(t)‖", &norms, &left);
    assert_plotted("Fig. 2, ξ(t)", &positions, &right);
    // Fig. 3 draws AP's closed loop at the first a_IC² (1): over the heat map, ξ(t) against t
    // (a white stroke under a black one), and beside it u(t) against t.
    let fig3 = series(&std::fs::read_to_string(out.join("fig3.svg")).unwrap());
    assert_eq!(fig3.len(), 3, "the path twice and the control");
    let path: Vec<(f64, f64)> = positions[0].iter().map(|&(t, x)| (x, t)).collect();
    assert_plotted("Fig. 3, ξ(t)", &[path.clone(), path], &fig3[..2]);
    let control: Vec<(f64, f64)> = controls[0].iter().map(|&(t, u)| (u, t)).collect();
    assert_plotted("Fig. 3, u(t)", &[control], &fig3[2..]);
    for (name, want) in [
        ("fig1.svg", "Fig. 1"),
        ("fig2.svg", "Fig. 2"),
        ("fig3.svg", "Fig. 3"),
    ] {
        let svg = std::fs::read_to_string(out.join(name)).unwrap();
        assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains(want), "{name}");
        assert!(svg.contains("a_IC² = 1"), "{name}: legend or title");
        assert!(!svg.contains("NaN"), "{name}");
    }
    // Redrawing from the CSV needs no sweep.
    let again = d.join("again");
    ok(&[
        "figures",
        &small,
        "--out-dir",
        again.to_str().unwrap(),
        "--from-csv",
        out.join("sweep.csv").to_str().unwrap(),
        "--aic2",
        "1",
    ]);
    assert_eq!(
        std::fs::read_to_string(again.join("fig1.svg")).unwrap(),
        std::fs::read_to_string(out.join("fig1.svg")).unwrap()
    );
    assert!(!again.join("sweep.csv").exists());
    let garbage = write(&d, "garbage.csv", "a,b\n1,2\n");
    bad(
        &[
            "figures",
            &small,
            "--out-dir",
            again.to_str().unwrap(),
            "--from-csv",
            &garbage,
        ],
        &["garbage.csv", "header"],
    );
}

#[test]
fn bench_reports_both_methods() {
    let d = dir("bench");
    let small = write(&d, "small.json", SMALL);
    let out = d.join("bench.json");
    let o = ok(&[
        "bench",
        &small,
        "--max-iterations",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    let text = stdout(&o);
    for w in [
        "paper's method",
        "ours (L-BFGS)",
        "speed ratio",
        "constant +",
    ] {
        assert!(text.contains(w), "{text}");
    }
    let b = json(&out);
    assert_eq!(b["paper"]["iterations"], 3);
    assert_eq!(b["paper"]["termination"], "max_iterations");
    assert!(b["ours"]["cost"].as_f64().unwrap() > 0.0);
}

/// The data series of a figure: each clipped `<path d="M x,y L x,y …">` (legend samples are
/// not clipped), in document order.
fn series(svg: &str) -> Vec<Vec<(f64, f64)>> {
    let doc = roxmltree::Document::parse(svg).expect("the figure is XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("path") && n.attribute("clip-path").is_some())
        .map(|n| path_points(n.attribute("d").unwrap()))
        .collect()
}

/// That the curves `drawn` are the data `want` under one affine map per axis (fitted by least
/// squares over all the points of the panel), to 0.02 px.
fn assert_plotted(what: &str, want: &[Vec<(f64, f64)>], drawn: &[Vec<(f64, f64)>]) {
    assert_eq!(want.len(), drawn.len(), "{what}: curves");
    let mut pairs = Vec::new();
    for (w, d) in want.iter().zip(drawn) {
        assert_eq!(w.len(), d.len(), "{what}: points of a curve");
        pairs.extend(w.iter().zip(d));
    }
    type Pair<'a> = (&'a (f64, f64), &'a (f64, f64));
    let fit = |f: &dyn Fn(&Pair) -> (f64, f64)| -> f64 {
        let pts: Vec<(f64, f64)> = pairs.iter().map(f).collect();
        let n = pts.len() as f64;
        let (mx, my) = (
            pts.iter().map(|p| p.0).sum::<f64>() / n,
            pts.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        assert!(sxx > 0.0, "{what}: the data do not vary");
        let a = sxy / sxx;
        assert!(a.abs() > 1e-9, "{what}: a flat map");
        pts.iter()
            .map(|p| (my + a * (p.0 - mx) - p.1).abs())
            .fold(0.0, f64::max)
    };
    let rx = fit(&|(w, d)| (w.0, d.0));
    let ry = fit(&|(w, d)| (w.1, d.1));
    assert!(
        rx <= 0.02 && ry <= 0.02,
        "{what}: the curves are {rx} px (x), {ry} px (y) off the data's affine image"
    );
}
