//! The result files' schema (`schema --results`, `io::result_schema`) against the files the CLI
//! writes: every field of a `solve` result (1D AP, 1D P1, 2D AP), of a `compare` result and of
//! a sweep's CSV is in the schema, and every field the schema says every file has is in each.
//! And every result carries its provenance: this build's version, commit and time scheme.
#![cfg(not(target_arch = "wasm32"))]

#[path = "common/cli.rs"]
mod cli;
use cli::*;

use std::collections::BTreeSet;

use serde_json::Value;

/// The field paths of `v` as the schema writes them (`minima[].cost.total`), not descending
/// into `scenario` (the scenario schema's) or into lists of numbers.
fn paths(v: &Value, prefix: &str, out: &mut BTreeSet<String>) {
    if let Value::Object(o) = v {
        for (k, x) in o {
            let p = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            out.insert(p.clone());
            if k == "scenario" {
                continue;
            }
            match x {
                Value::Object(_) => paths(x, &p, out),
                Value::Array(a) if a.iter().any(Value::is_object) => {
                    for e in a {
                        paths(e, &format!("{p}[]"), out);
                    }
                }
                _ => {}
            }
        }
    }
}

fn schema() -> Value {
    serde_json::from_str(&stdout(&ok(&["schema", "--results"]))).unwrap()
}

fn fields(schema: &Value, part: &str) -> (BTreeSet<String>, BTreeSet<String>) {
    let list = schema[part].as_array().unwrap();
    let all = list
        .iter()
        .map(|f| f["path"].as_str().unwrap().to_string())
        .collect();
    let always = list
        .iter()
        .filter(|f| f["always"] == true)
        .map(|f| f["path"].as_str().unwrap().to_string())
        .collect();
    (all, always)
}

fn check(file: &Value, all: &BTreeSet<String>, always: &BTreeSet<String>, what: &str) {
    let mut have = BTreeSet::new();
    paths(file, "", &mut have);
    let unknown: Vec<&String> = have.difference(all).collect();
    assert!(
        unknown.is_empty(),
        "{what}: fields not in the schema: {unknown:?}"
    );
    let missing: Vec<&String> = always.difference(&have).collect();
    assert!(
        missing.is_empty(),
        "{what}: fields the schema promises, missing: {missing:?}"
    );
}

#[test]
fn every_field_of_every_result_file_is_in_the_schema_and_back() {
    let d = dir("result-schema");
    let s = schema();
    let (solve_all, solve_always) = fields(&s, "solve");
    let cases = [
        ("ap", r#"{"modes": 6, "intervals": 10}"#, false),
        (
            "p1",
            r#"{"modes": 6, "intervals": 10, "initial_condition": {"coefficients": [1, 0, 0, 0, 0, 0]}}"#,
            true,
        ),
        (
            "ap2d",
            r#"{"dimension": 2, "modes": 2, "intervals": 4, "actuators": [{"start": [0.3, 0.4]}]}"#,
            false,
        ),
    ];
    for (name, text, known) in cases {
        let input = write(&d, &format!("{name}.json"), text);
        let out = d.join(format!("{name}.out.json"));
        let mut args = vec!["solve", input.as_str(), "--out", out.to_str().unwrap()];
        if known {
            args.push("--known-ic");
        }
        ok(&args);
        let file = json(&out);
        check(&file, &solve_all, &solve_always, name);
        assert_eq!(
            file["certificate"].is_object(),
            !known,
            "{name}: AP has a certificate"
        );
    }
    let (cmp_all, cmp_always) = fields(&s, "compare");
    let (half_all, half_always) = fields(&s, "compare_halves");
    let input = write(&d, "cmp.json", r#"{"modes": 6, "intervals": 10}"#);
    let out = d.join("cmp.out.json");
    ok(&["compare", &input, "--out", out.to_str().unwrap()]);
    let file = json(&out);
    let top: Value = file
        .as_object()
        .unwrap()
        .iter()
        .filter(|(k, _)| *k != "ap" && *k != "p1")
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect::<serde_json::Map<_, _>>()
        .into();
    let mut with_halves = top.clone();
    with_halves["ap"] = Value::Null;
    with_halves["p1"] = Value::Null;
    check(&with_halves, &cmp_all, &cmp_always, "compare");
    for half in ["ap", "p1"] {
        check(&file[half], &half_all, &half_always, half);
    }
    // the sweep's columns are the schema's, in its order
    let columns: Vec<String> = s["sweep_row"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["path"].as_str().unwrap().to_string())
        .collect();
    let csv = stdout(&ok(&[
        "sweep", &input, "--xi0", "0.3", "--aic2", "1", "--jobs", "1",
    ]));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let in_1d: Vec<&str> = columns
        .iter()
        .map(String::as_str)
        .filter(|c| *c != "yi0")
        .collect();
    assert_eq!(header, in_1d);
    // with --out, the provenance file beside it: in the schema and back, its columns the CSV's
    let (file_all, file_always) = fields(&s, "sweep_file");
    for (name, extra) in [
        ("xi0", vec!["--xi0", "0.3,0.4", "--aic2", "1"]),
        (
            "grid",
            vec!["--grid", "ic_norm_squared=1,2", "--grid", "modes=4,6"],
        ),
    ] {
        let out = d.join(format!("{name}.csv"));
        let mut args = vec![
            "sweep",
            input.as_str(),
            "--jobs",
            "1",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        ok(&args);
        let side = json(&d.join(format!("{name}.provenance.json")));
        check(&side, &file_all, &file_always, name);
        let csv = std::fs::read_to_string(&out).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        assert_eq!(side["columns"], serde_json::json!(header), "{name}");
        assert_eq!(side["rows"], csv.lines().count() - 1, "{name}");
        assert_eq!(side["provenance"]["version"], env!("CARGO_PKG_VERSION"));
    }
    let side = json(&d.join("grid.provenance.json"));
    assert_eq!(side["axes"][1]["path"], "modes");
    assert_eq!(side["axes"][1]["values"], serde_json::json!([4.0, 6.0]));
}

#[test]
fn a_result_says_which_build_scheme_and_tolerances_made_it() {
    let d = dir("provenance");
    let input = write(&d, "s.json", r#"{"modes": 6, "intervals": 10}"#);
    let out = d.join("s.out.json");
    ok(&[
        "solve",
        &input,
        "--tolerance",
        "1e-9",
        "--out",
        out.to_str().unwrap(),
    ]);
    let p = &json(&out)["provenance"];
    assert_eq!(p["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(p["build"], "native");
    assert_eq!(p["tolerances"]["cost_change"], 1e-9);
    assert_eq!(p["modes"], 6);
    // the scheme and steps are the time plan's for this scenario
    let s = diffusion_guidance::validate(r#"{"modes": 6, "intervals": 10}"#).unwrap();
    let (scheme, steps) = diffusion_guidance::sweep::plan::TimeScheme::for_scenario(&s);
    assert_eq!(p["time_scheme"], scheme.label());
    assert_eq!(p["steps_per_interval"], steps);
    // built from this checkout: its commit (with "-dirty" while it has changes)
    if let Ok(o) = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
    {
        if o.status.success() {
            let head = String::from_utf8_lossy(&o.stdout).trim().to_string();
            let commit = p["commit"].as_str().expect("a commit inside git");
            assert!(commit.starts_with(&head), "{commit} vs HEAD {head}");
        }
    }
}
