//! `sweep`: V(AP), V(P1) and the parked cost against ξ0 and a_IC² (the data of Fig. 1).
//!
//! The points are shared out among one worker thread per core, each running single-threaded
//! multistarts ([`analysis::SweepPoint`]): a multistart's own threads idle while its longest
//! run finishes, so keeping every core on its own point is faster.

use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use diffusion_guidance::analysis;
use diffusion_guidance::optimize::Options;
use diffusion_guidance::Scenario;

use crate::cli::{CliError, CliResult, SweepArgs};
use crate::input;
use crate::progress::Progress;
use crate::report::scenario_value;

/// One row of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Initial position.
    pub xi0: f64,
    /// The start's y in a 2D sweep (the grid of starts is `--xi0` on both axes).
    pub yi0: Option<f64>,
    /// a_IC².
    pub aic2: f64,
    /// V(AP).
    pub v_ap: f64,
    /// V(P1) at AP's worst-case initial condition.
    pub v_p1: f64,
    /// The cost of parking at ξ0 (AP criterion).
    pub v_stationary: f64,
    /// L-BFGS iterations of AP's best run.
    pub iterations: usize,
    /// Wall time of the point.
    pub seconds: f64,
}

/// The CSV header.
pub const HEADER: &str = "xi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds";

/// The sweep as CSV text.
/// The header of a 2D sweep (V over the square of starts).
pub const HEADER_2D: &str = "xi0,yi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds";

pub fn csv(rows: &[Row]) -> String {
    if rows.iter().any(|r| r.yi0.is_some()) {
        let mut t = format!("{HEADER_2D}\n");
        for r in rows {
            let _ = writeln!(
                t,
                "{},{},{},{},{},{},{},{:.3}",
                r.xi0,
                r.yi0.unwrap_or(f64::NAN),
                r.aic2,
                r.v_ap,
                r.v_p1,
                r.v_stationary,
                r.iterations,
                r.seconds
            );
        }
        return t;
    }
    let mut t = format!("{HEADER}\n");
    for r in rows {
        let _ = writeln!(
            t,
            "{},{},{},{},{},{},{:.3}",
            r.xi0, r.aic2, r.v_ap, r.v_p1, r.v_stationary, r.iterations, r.seconds
        );
    }
    t
}

/// Reads a sweep CSV written by [`csv`].
pub fn parse_csv(name: &str, text: &str) -> CliResult<Vec<Row>> {
    let mut lines = text.lines();
    match lines.next() {
        Some(h) if h.trim() == HEADER => {}
        _ => {
            return Err(CliError::Input(format!(
                "{name}: line 1: expected the header {HEADER}"
            )))
        }
    }
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let bad = |what: &str| CliError::Input(format!("{name}: line {}: {what}", i + 2));
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 7 {
            return Err(bad("expected 7 comma-separated values"));
        }
        let num = |j: usize| -> CliResult<f64> {
            f[j].trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("column {} is not a number", j + 1)))
        };
        rows.push(Row {
            xi0: num(0)?,
            yi0: None,
            aic2: num(1)?,
            v_ap: num(2)?,
            v_p1: num(3)?,
            v_stationary: num(4)?,
            iterations: num(5)? as usize,
            seconds: num(6)?,
        });
    }
    Ok(rows)
}

/// The base scenario with actuator 0 at `xi0` and a_IC² = `aic2`, validated by the library
/// (so an out-of-range value is reported with the field's range).
pub fn point_scenario(base: &Scenario, xi0: f64, aic2: f64) -> CliResult<Scenario> {
    point_scenario_at(base, &[xi0], aic2)
}

/// The sweep point with the actuator's start at `start` (d numbers).
pub fn point_scenario_at(base: &Scenario, start: &[f64], aic2: f64) -> CliResult<Scenario> {
    let xi0 = if base.dimension == 2 {
        serde_json::json!(start)
    } else {
        serde_json::json!(start[0])
    };
    let mut v = scenario_value(base);
    v["actuators"][0]["start"] = xi0.clone();
    v["ic_norm_squared"] = serde_json::json!(aic2);
    diffusion_guidance::validate_value(&v)
        .map_err(|e| CliError::library(&format!("sweep point ξ0 = {xi0}, a_IC² = {aic2}"), e))
}

/// Checks that the sweep's base has a single actuator.
pub fn check_base(name: &str, base: &Scenario) -> CliResult<()> {
    if base.m() != 1 {
        return Err(CliError::Input(format!(
            "{name}: actuators: got {} actuators; allowed: exactly 1 for a sweep over ξ0",
            base.m()
        )));
    }
    Ok(())
}

/// One sweep point ([`analysis::sweep_point`]); `threaded`: each multistart on every core,
/// else on this thread.
fn point(x: f64, y: Option<f64>, a: f64, s: &Scenario, threaded: bool) -> CliResult<Row> {
    let t0 = Instant::now();
    let what = format!("sweep point ξ0 = {x}, a_IC² = {a}");
    let c = analysis::sweep_point(s, Options::default(), threaded)
        .map_err(|e| CliError::library(&what, e))?;
    Ok(Row {
        xi0: x,
        yi0: y,
        aic2: a,
        v_ap: c.ap.best.cost.total,
        v_p1: c.p1.best.cost.total,
        v_stationary: c.parked.total,
        iterations: c.ap.best.iterations,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Computes the sweep, a_IC² outer and ξ0 inner, with a progress bar: `jobs` points at a
/// time, each on one thread; or, with `jobs` = 1, one point at a time with its starts on
/// every core.
pub fn compute(base: &Scenario, xi0: &[f64], aic2: &[f64], jobs: usize) -> CliResult<Vec<Row>> {
    // Validate every point before the first solve.
    let mut points = Vec::new();
    for &a in aic2 {
        if base.dimension == 2 {
            for &y in xi0 {
                for &x in xi0 {
                    points.push((x, Some(y), a, point_scenario_at(base, &[x, y], a)?));
                }
            }
        } else {
            for &x in xi0 {
                points.push((x, None, a, point_scenario(base, x, a)?));
            }
        }
    }
    let threaded = jobs <= 1;
    let workers = jobs.min(points.len()).max(1);
    let mut bar = Progress::new("sweep", points.len());
    let next = AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicBool::new(false);
    let mut slots: Vec<Option<Row>> = vec![None; points.len()];
    let mut first_error = None;
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<(usize, CliResult<Row>)>();
        for _ in 0..workers {
            let tx = tx.clone();
            let (points, next, failed) = (&points, &next, &failed);
            scope.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= points.len() || failed.load(Ordering::Relaxed) {
                    break;
                }
                let (x, y, a, s) = &points[i];
                if tx.send((i, point(*x, *y, *a, s, threaded))).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for (i, r) in rx {
            match r {
                Ok(row) => {
                    bar.step(&format!(
                        "ξ0 = {}, a_IC² = {}: V(AP) = {:.6}, V(P1) = {:.6}",
                        row.xi0, row.aic2, row.v_ap, row.v_p1
                    ));
                    slots[i] = Some(row);
                }
                Err(e) => {
                    failed.store(true, Ordering::Relaxed);
                    first_error.get_or_insert(e);
                }
            }
        }
    });
    bar.finish();
    if let Some(e) = first_error {
        return Err(e);
    }
    Ok(slots.into_iter().flatten().collect())
}

/// The number of cores.
pub fn cores() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// `sweep`.
pub fn run(a: &SweepArgs) -> CliResult<()> {
    let (name, base) = input::scenario(a.scenario.as_deref())?;
    check_base(&name, &base)?;
    if let Some(out) = &a.out {
        input::check_output(out)?;
    }
    let rows = compute(
        &base,
        &a.xi0.0,
        &a.aic2.0,
        a.jobs.map_or_else(cores, usize::from),
    )?;
    let text = csv(&rows);
    match &a.out {
        Some(out) => {
            input::write_output(out, &text)?;
            if out.as_os_str() != "-" {
                input::print_stderr(&format!("wrote {}\n", out.display()));
            }
        }
        None => input::print_stdout(&text),
    }
    Ok(())
}
