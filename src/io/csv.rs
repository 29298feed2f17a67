//! The CSV files: the closed loop (`diffusion-guidance simulate`'s CSV and the page's closed-loop
//! export, whose columns are the first ones of the CLI's) and Figure 1's sweep (`diffusion-guidance
//! sweep` and the page's sweep export). Numbers are written in Rust's shortest round-trip form,
//! so a value read back is the double that was written.
//!
//! Closed loop, one row per time of the Riccati grid:
//!
//! ```text
//! 1D: t,norm,u1..um,xi1..xim[,z(x)…]
//! 2D: t,norm,u1..um,xi1x,xi1y,…,ximx,ximy[,z(x;y)… row by row from y = 0]
//! ```
//!
//! Sweep, one row per point (a_IC² outer, then y, then x): [`SWEEP_HEADER`] in 1D,
//! [`SWEEP_HEADER_2D`] for a sweep over the square of starts.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::analysis::simulate::Simulation;
use crate::error::{Error, Result};
use crate::format::scenario::Scenario;

/// The closed loop's series that the CSV's first columns hold: a [`Simulation`]'s `times`,
/// `norms`, `controls` (m values a row) and `positions` (m·d values a row, actuator-major).
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    /// t_j.
    pub times: &'a [f64],
    /// ‖Z(t_j)‖.
    pub norms: &'a [f64],
    /// u(t_j), m values each.
    pub controls: &'a [Vec<f64>],
    /// ξ(t_j), m·d values each.
    pub positions: &'a [Vec<f64>],
}

impl<'a> From<&'a Simulation> for Series<'a> {
    fn from(sim: &'a Simulation) -> Self {
        Series {
            times: &sim.times,
            norms: &sim.norms,
            controls: &sim.controls,
            positions: &sim.positions,
        }
    }
}

/// The closed loop's first columns: `t,norm,u1..um`, then per actuator `xi{i}` in 1D or
/// `xi{i}x,xi{i}y` in 2D.
pub fn closed_loop_header(m: usize, dimension: usize) -> Vec<String> {
    let mut h = vec!["t".to_string(), "norm".to_string()];
    h.extend((1..=m).map(|i| format!("u{i}")));
    for i in 1..=m {
        if dimension == 2 {
            h.push(format!("xi{i}x"));
            h.push(format!("xi{i}y"));
        } else {
            h.push(format!("xi{i}"));
        }
    }
    h
}

/// Checks that the series have one row per time, m controls and m·d positions each.
fn check(series: &Series, dimension: usize) -> Result<usize> {
    let n = series.times.len();
    let m = series.controls.first().map_or(0, Vec::len);
    let lengths = [
        ("norms", series.norms.len()),
        ("controls", series.controls.len()),
        ("positions", series.positions.len()),
    ];
    for (field, len) in lengths {
        if len != n {
            return Err(Error::invalid(
                field,
                format!("got {len} rows"),
                format!("{n} rows, one per time"),
            ));
        }
    }
    for (j, (u, xi)) in series.controls.iter().zip(series.positions).enumerate() {
        if u.len() != m {
            return Err(Error::invalid(
                format!("controls[{j}]"),
                format!("got {} values", u.len()),
                format!("{m} values, one per actuator"),
            ));
        }
        if xi.len() != m * dimension {
            return Err(Error::invalid(
                format!("positions[{j}]"),
                format!("got {} values", xi.len()),
                format!("{} values: {dimension} per actuator", m * dimension),
            ));
        }
    }
    Ok(m)
}

/// Writes the closed loop's rows; `field(j)` gives row j's extra columns (the field's samples).
fn closed_loop_rows(out: &mut String, series: &Series, mut field: impl FnMut(usize) -> Vec<f64>) {
    for j in 0..series.times.len() {
        let _ = write!(out, "{},{}", series.times[j], series.norms[j]);
        for v in series.controls[j].iter().chain(&series.positions[j]) {
            let _ = write!(out, ",{v}");
        }
        for z in field(j) {
            let _ = write!(out, ",{z}");
        }
        out.push('\n');
    }
}

/// The closed loop's series as CSV, without the field: what the page exports. The columns
/// are the first ones of [`closed_loop`]'s, under the same names, so one reader takes either
/// file. An error names the series whose rows do not fit (a row of the wrong length).
pub fn closed_loop_series(series: &Series, dimension: usize) -> Result<String> {
    let m = check(series, dimension)?;
    let mut out = closed_loop_header(m, dimension).join(",");
    out.push('\n');
    closed_loop_rows(&mut out, series, |_| Vec::new());
    Ok(out)
}

/// The closed loop as `diffusion-guidance simulate` writes it: [`closed_loop_series`]'s
/// columns, then z(x, t) at each point of the simulation's grid (`z(x)`, x rounded to 10⁻⁶);
/// in 2D z(x, y, t) at every point of grid × grid, `z(x;y)` row by row from y = 0.
pub fn closed_loop(sim: &Simulation, s: &Scenario) -> String {
    let series = Series::from(sim);
    let two = s.dimension == 2;
    let m = check(&series, s.dimension).expect("a simulation of the scenario fits it");
    let r6 = |x: f64| (x * 1e6).round() / 1e6;
    let mut out = closed_loop_header(m, s.dimension).join(",");
    if two {
        for y in &sim.grid {
            for x in &sim.grid {
                let _ = write!(out, ",z({};{})", r6(*x), r6(*y));
            }
        }
    } else {
        for x in &sim.grid {
            let _ = write!(out, ",z({})", r6(*x));
        }
    }
    out.push('\n');
    closed_loop_rows(&mut out, &series, |j| {
        if two {
            crate::model::galerkin::field_2d(&sim.states[j], s.modes, &sim.grid, &sim.grid).concat()
        } else {
            crate::model::galerkin::field(&sim.states[j], &sim.grid)
        }
    });
    out
}

/// One point of Figure 1's sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// The start's x (in 1D, the initial position).
    pub xi0: f64,
    /// The start's y in a 2D sweep (the grid of starts is the ξ0 grid on both axes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yi0: Option<f64>,
    /// a_IC².
    pub aic2: f64,
    /// V(AP).
    pub v_ap: f64,
    /// V(P1) at AP's worst-case initial condition.
    pub v_p1: f64,
    /// The cost of parking at the start (AP criterion).
    pub v_stationary: f64,
    /// L-BFGS iterations of AP's best run.
    pub iterations: usize,
    /// Wall time of the point, in seconds (written to the millisecond).
    pub seconds: f64,
}

impl SweepRow {
    /// Solves the sweep point `p` of scenario `s` (its [`point_scenario`](crate::format::grid::point_scenario))
    /// and makes its row: [`analysis::sweep_point`](crate::analysis::sweep_point) (with
    /// `threaded`, each multistart on every core, else on the calling thread), `seconds` the
    /// point's wall time. The CLI's `sweep` and the Python package's rows both come from here.
    pub fn solve(
        p: &crate::format::grid::Point,
        s: &Scenario,
        options: crate::optimize::Options,
        threaded: bool,
    ) -> Result<SweepRow> {
        let r = GridRow::solve(&[], s, options, threaded)?;
        Ok(SweepRow {
            xi0: p.xi0,
            yi0: p.yi0,
            aic2: p.aic2,
            v_ap: r.v_ap,
            v_p1: r.v_p1,
            v_stationary: r.v_stationary,
            iterations: r.iterations,
            seconds: r.seconds,
        })
    }
}

/// The sweep's CSV header.
pub const SWEEP_HEADER: &str = "xi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds";
/// The header of a 2D sweep (V over the square of starts).
pub const SWEEP_HEADER_2D: &str = "xi0,yi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds";

/// The sweep as CSV text: [`SWEEP_HEADER_2D`] when any row has a `yi0`, else [`SWEEP_HEADER`].
pub fn sweep(rows: &[SweepRow]) -> String {
    let two = rows.iter().any(|r| r.yi0.is_some());
    let mut t = format!("{}\n", if two { SWEEP_HEADER_2D } else { SWEEP_HEADER });
    for r in rows {
        let _ = write!(t, "{},", r.xi0);
        if two {
            let _ = write!(t, "{},", r.yi0.unwrap_or(f64::NAN));
        }
        let _ = writeln!(
            t,
            "{},{},{},{},{},{:.3}",
            r.aic2, r.v_ap, r.v_p1, r.v_stationary, r.iterations, r.seconds
        );
    }
    t
}

/// One point of a sweep over fields ([`crate::format::field_grid`]): the grids' values and
/// the sweep's results, as in [`SweepRow`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridRow {
    /// One value per grid, in the grids' order.
    pub values: Vec<f64>,
    /// V(AP).
    pub v_ap: f64,
    /// V(P1) at AP's worst-case initial condition.
    pub v_p1: f64,
    /// The cost of parking at the start (AP criterion).
    pub v_stationary: f64,
    /// L-BFGS iterations of AP's best run.
    pub iterations: usize,
    /// Wall time of the point, in seconds (written to the millisecond).
    pub seconds: f64,
}

impl GridRow {
    /// Solves the point `values` whose scenario is `s` (its
    /// [`point_scenario`](crate::format::field_grid::point_scenario)), as [`SweepRow::solve`].
    pub fn solve(
        values: &[f64],
        s: &Scenario,
        options: crate::optimize::Options,
        threaded: bool,
    ) -> Result<GridRow> {
        let t0 = std::time::Instant::now();
        let c = crate::analysis::sweep_point(s, options, threaded)?;
        Ok(GridRow {
            values: values.to_vec(),
            v_ap: c.ap.best.cost.total,
            v_p1: c.p1.best.cost.total,
            v_stationary: c.parked.total,
            iterations: c.ap.best.iterations,
            seconds: t0.elapsed().as_secs_f64(),
        })
    }
}

/// The columns after a sweep's point: V(AP), V(P1), the parked cost, AP's iterations, the
/// point's seconds (those of [`SWEEP_HEADER`]).
pub const SWEEP_RESULT_COLUMNS: &str = "v_ap,v_p1,v_stationary,iterations,seconds";

/// The columns of a sweep's CSV over the starts: [`SWEEP_HEADER`], or [`SWEEP_HEADER_2D`] on
/// the square (`dimension` 2).
pub fn sweep_columns(dimension: usize) -> Vec<String> {
    let header = if dimension == 2 {
        SWEEP_HEADER_2D
    } else {
        SWEEP_HEADER
    };
    header.split(',').map(String::from).collect()
}

/// The columns of a sweep over fields ([`grid_sweep`]): one per path, then
/// [`SWEEP_RESULT_COLUMNS`].
pub fn grid_columns(paths: &[String]) -> Vec<String> {
    let results = SWEEP_RESULT_COLUMNS.split(',').map(String::from);
    paths.iter().cloned().chain(results).collect()
}

/// A sweep over fields as CSV text: one column per grid, headed by its path (quoted where it
/// holds a comma or a quote), then [`SWEEP_RESULT_COLUMNS`].
pub fn grid_sweep(paths: &[String], rows: &[GridRow]) -> String {
    let quote = |p: &str| {
        if p.contains([',', '"']) {
            format!("\"{}\"", p.replace('"', "\"\""))
        } else {
            p.to_string()
        }
    };
    let mut t = String::new();
    for p in paths {
        let _ = write!(t, "{},", quote(p));
    }
    let _ = writeln!(t, "{SWEEP_RESULT_COLUMNS}");
    for r in rows {
        for v in &r.values {
            let _ = write!(t, "{v},");
        }
        let _ = writeln!(
            t,
            "{},{},{},{},{:.3}",
            r.v_ap, r.v_p1, r.v_stationary, r.iterations, r.seconds
        );
    }
    t
}

/// The rows after a sweep CSV's header, each `columns` numbers (blank lines skipped). The
/// error names the line and what is wrong on it.
fn number_rows<'a>(
    lines: impl Iterator<Item = &'a str>,
    columns: usize,
) -> std::result::Result<Vec<Vec<f64>>, String> {
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let bad = |what: &str| format!("line {}: {what}", i + 2);
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != columns {
            return Err(bad(&format!("expected {columns} comma-separated values")));
        }
        let row = f
            .iter()
            .enumerate()
            .map(|(j, v)| {
                v.trim()
                    .parse::<f64>()
                    .map_err(|_| bad(&format!("column {} is not a number", j + 1)))
            })
            .collect::<std::result::Result<Vec<f64>, String>>()?;
        rows.push(row);
    }
    Ok(rows)
}

/// Reads a sweep CSV written by [`sweep`] (either header). The error names the line and
/// what is wrong on it.
pub fn parse_sweep(text: &str) -> std::result::Result<Vec<SweepRow>, String> {
    let mut lines = text.lines();
    let two = match lines.next().map(str::trim) {
        Some(SWEEP_HEADER) => false,
        Some(SWEEP_HEADER_2D) => true,
        _ => return Err(format!("line 1: expected the header {SWEEP_HEADER}")),
    };
    let o = usize::from(two);
    let rows = number_rows(lines, 7 + o)?;
    Ok(rows
        .into_iter()
        .map(|n| SweepRow {
            xi0: n[0],
            yi0: two.then(|| n[1]),
            aic2: n[1 + o],
            v_ap: n[2 + o],
            v_p1: n[3 + o],
            v_stationary: n[4 + o],
            iterations: n[5 + o] as usize,
            seconds: n[6 + o],
        })
        .collect())
}

/// Reads a sweep over fields written by [`grid_sweep`] for `paths` (the Python package's
/// `sweep(fields=…, out=…)` resumes from it). The error names the line and what is wrong.
pub fn parse_grid_sweep(paths: &[String], text: &str) -> std::result::Result<Vec<GridRow>, String> {
    let header = grid_sweep(paths, &[]);
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some(header.trim_end()) {
        return Err(format!("line 1: expected the header {}", header.trim_end()));
    }
    let k = paths.len();
    let rows = number_rows(lines, k + 5)?;
    Ok(rows
        .into_iter()
        .map(|n| GridRow {
            values: n[..k].to_vec(),
            v_ap: n[k],
            v_p1: n[k + 1],
            v_stationary: n[k + 2],
            iterations: n[k + 3] as usize,
            seconds: n[k + 4],
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn rows_of(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        (header, rows)
    }

    #[test]
    fn the_closed_loop_header_has_one_position_column_per_actuator_and_axis() {
        assert_eq!(
            closed_loop_header(2, 1),
            ["t", "norm", "u1", "u2", "xi1", "xi2"]
        );
        assert_eq!(
            closed_loop_header(2, 2),
            ["t", "norm", "u1", "u2", "xi1x", "xi1y", "xi2x", "xi2y"]
        );
    }

    #[test]
    fn a_2d_closed_loop_csv_has_an_x_and_a_y_column_per_actuator_holding_its_positions() {
        let s = Scenario::from_json(
            r#"{"dimension": 2, "modes": 2, "intervals": 4,
                "actuators": [{"start": [0.3, 0.4]}, {"start": [0.7, 0.6]}]}"#,
        )
        .unwrap();
        let guidance = vec![0.0; s.intervals * s.width()];
        let z0 = vec![0.5; s.n_modes()];
        let sim = crate::analysis::simulate::simulate(&s, &guidance, &z0, 3).unwrap();
        let text = closed_loop_series(&Series::from(&sim), 2).unwrap();
        let (header, rows) = rows_of(&text);
        assert_eq!(&header[4..], ["xi1x", "xi1y", "xi2x", "xi2y"]);
        assert_eq!(rows.len(), sim.times.len());
        for (row, (t, xi)) in rows.iter().zip(sim.times.iter().zip(&sim.positions)) {
            assert_eq!(row.len(), header.len());
            assert_eq!(row[0], *t);
            assert_eq!(&row[4..], xi.as_slice(), "the positions, read back exactly");
        }
        // At rest the actuators stay at their starts.
        assert_eq!(&rows[0][4..], [0.3, 0.4, 0.7, 0.6]);
        // The CLI's file starts with the same columns and adds the field on 3 × 3 points.
        let full = closed_loop(&sim, &s);
        let (full_header, full_rows) = rows_of(&full);
        assert_eq!(full_header[..8], header[..]);
        assert_eq!(full_header.len(), 8 + 9);
        assert_eq!(full_header[8], "z(0;0)");
        assert_eq!(full_rows[2][..8], rows[2][..]);
    }

    #[test]
    fn a_1d_closed_loop_csv_has_one_position_column_per_actuator() {
        let s = Scenario::from_json(r#"{"modes": 3, "intervals": 5}"#).unwrap();
        let sim = crate::analysis::simulate::simulate(&s, &[0.1; 5], &[1.0, 0.0, 0.0], 4).unwrap();
        let (header, rows) = rows_of(&closed_loop_series(&Series::from(&sim), 1).unwrap());
        assert_eq!(header, ["t", "norm", "u1", "xi1"]);
        for (row, xi) in rows.iter().zip(&sim.positions) {
            assert_eq!(row[3], xi[0]);
        }
        let (full_header, _) = rows_of(&closed_loop(&sim, &s));
        assert_eq!(
            full_header[4..],
            ["z(0)", "z(0.333333)", "z(0.666667)", "z(1)"]
        );
    }

    #[test]
    fn series_whose_rows_do_not_fit_the_dimension_are_refused_naming_the_row() {
        let times = [0.0, 1.0];
        let norms = [1.0, 0.5];
        let controls = [vec![0.0], vec![0.0]];
        let positions = [vec![0.5], vec![0.5]];
        let series = Series {
            times: &times,
            norms: &norms,
            controls: &controls,
            positions: &positions,
        };
        assert!(closed_loop_series(&series, 1).is_ok());
        let e = closed_loop_series(&series, 2).unwrap_err().to_string();
        assert_eq!(
            e,
            "positions[0]: got 1 values; allowed: 2 values: 2 per actuator"
        );
        let short = Series {
            norms: &norms[..1],
            ..series
        };
        assert!(closed_loop_series(&short, 1)
            .unwrap_err()
            .to_string()
            .starts_with("norms: got 1 rows"));
    }

    #[test]
    fn a_sweep_csv_reads_back_as_its_rows_in_1d_and_2d() {
        let row = |xi0, yi0| SweepRow {
            xi0,
            yi0,
            aic2: 10.0,
            v_ap: 1.0 / 3.0,
            v_p1: 0.25,
            v_stationary: 2.5e-7,
            iterations: 12,
            seconds: 1.25,
        };
        let one = vec![row(0.1, None), row(0.15, None)];
        let text = sweep(&one);
        assert!(text.starts_with(&format!("{SWEEP_HEADER}\n0.1,10,")));
        assert_eq!(parse_sweep(&text).unwrap(), one);
        let two = vec![row(0.1, Some(0.2)), row(0.3, Some(0.2))];
        let text = sweep(&two);
        assert!(text.starts_with(&format!("{SWEEP_HEADER_2D}\n0.1,0.2,10,")));
        assert_eq!(parse_sweep(&text).unwrap(), two);
        assert_eq!(
            parse_sweep("xi0\n").unwrap_err(),
            format!("line 1: expected the header {SWEEP_HEADER}")
        );
        assert_eq!(
            parse_sweep(&format!("{SWEEP_HEADER}\n1,2,3\n")).unwrap_err(),
            "line 2: expected 7 comma-separated values"
        );
    }

    #[test]
    fn a_sweep_over_fields_reads_back_and_a_wrong_header_is_named() {
        let paths = vec!["modes".to_string(), "advection[0]".to_string()];
        let row = GridRow {
            values: vec![6.0, 0.25],
            v_ap: 0.5,
            v_p1: 0.4,
            v_stationary: 1.5,
            iterations: 12,
            seconds: 0.125,
        };
        let text = grid_sweep(&paths, std::slice::from_ref(&row));
        assert_eq!(parse_grid_sweep(&paths, &text).unwrap(), vec![row]);
        let other = vec!["modes".to_string()];
        let e = parse_grid_sweep(&other, &text).unwrap_err();
        assert!(
            e.starts_with("line 1: expected the header modes,v_ap"),
            "{e}"
        );
        let short = text.replace(",0.125", "");
        assert!(parse_grid_sweep(&paths, &short)
            .unwrap_err()
            .contains("line 2: expected 7"));
    }
}
