//! `sweep`: V(AP), V(P1) and the parked cost against ξ0 and a_IC² (the data of Fig. 1).
//!
//! The points are shared out among one worker thread per core, each running single-threaded
//! multistarts ([`diffusion_guidance::analysis::SweepPoint`]): a multistart's own threads idle while its longest
//! run finishes, so keeping every core on its own point is faster.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use diffusion_guidance::format::field_grid::{self, FieldGrid};
use diffusion_guidance::format::grid::{self, Point};
use diffusion_guidance::io::csv::{self, GridRow};
use diffusion_guidance::io::result;
use diffusion_guidance::optimize::Options;
use diffusion_guidance::Scenario;

use crate::cli::{CliError, CliResult, SweepArgs};
use crate::input;
use crate::progress::Progress;

/// One row of the sweep (the library's, as its CSV holds it).
pub use diffusion_guidance::io::csv::SweepRow as Row;

/// Reads a sweep CSV written by `sweep` ([`diffusion_guidance::io::csv::parse_sweep`]).
pub fn parse_csv(name: &str, text: &str) -> CliResult<Vec<Row>> {
    diffusion_guidance::io::csv::parse_sweep(text)
        .map_err(|e| CliError::Input(format!("{name}: {e}")))
}

/// The sweep point's scenario ([`grid::point_scenario`]), its error naming the point.
pub fn point_scenario(base: &Scenario, p: &Point) -> CliResult<Scenario> {
    grid::point_scenario(base, p)
        .map_err(|e| CliError::library(&format!("sweep point {}", p.describe()), e))
}

/// Checks that the sweep's base has a single actuator ([`grid::check_base`]).
pub fn check_base(name: &str, base: &Scenario) -> CliResult<()> {
    grid::check_base(base).map_err(|e| CliError::library(name, e))
}

/// One sweep point ([`Row::solve`]); `threaded`: each multistart on every core, else on this
/// thread.
fn point(p: &Point, s: &Scenario, threaded: bool) -> CliResult<Row> {
    Row::solve(p, s, Options::default(), threaded)
        .map_err(|e| CliError::library(&format!("sweep point {}", p.describe()), e))
}

/// Computes the sweep, a_IC² outer and ξ0 inner, with a progress bar: `jobs` points at a
/// time, each on one thread; or, with `jobs` = 1, one point at a time with its starts on
/// every core.
pub fn compute(base: &Scenario, xi0: &[f64], aic2: &[f64], jobs: usize) -> CliResult<Vec<Row>> {
    // Validate every point before the first solve.
    let points = grid::points(base.dimension, xi0, aic2)
        .into_iter()
        .map(|p| Ok((p, point_scenario(base, &p)?)))
        .collect::<CliResult<Vec<(Point, Scenario)>>>()?;
    solve_all(&points, jobs, point, |row: &Row| {
        format!(
            "ξ0 = {}, a_IC² = {}: V(AP) = {:.6}, V(P1) = {:.6}",
            row.xi0, row.aic2, row.v_ap, row.v_p1
        )
    })
}

/// A sweep over fields (`--grid`): its rows, in the grids' order, computed as [`compute`]'s.
pub fn compute_grid(base: &Scenario, grids: &[FieldGrid], jobs: usize) -> CliResult<Vec<GridRow>> {
    let values = field_grid::points(grids).map_err(|e| CliError::library("--grid", e))?;
    let points = values
        .into_iter()
        .map(|v| {
            let s = field_grid::point_scenario(base, grids, &v)
                .map_err(|e| CliError::library("sweep", e))?;
            Ok((v, s))
        })
        .collect::<CliResult<Vec<(Vec<f64>, Scenario)>>>()?;
    let solve = |v: &Vec<f64>, s: &Scenario, threaded: bool| {
        GridRow::solve(v, s, Options::default(), threaded).map_err(|e| {
            CliError::library(&format!("grid point {}", field_grid::describe(grids, v)), e)
        })
    };
    solve_all(&points, jobs, solve, |row: &GridRow| {
        format!(
            "{}: V(AP) = {:.6}, V(P1) = {:.6}",
            field_grid::describe(grids, &row.values),
            row.v_ap,
            row.v_p1
        )
    })
}

/// Solves `points` (each its scenario) `jobs` at a time, each on one thread (or, with `jobs`
/// = 1, one at a time with its starts on every core), with a progress bar; the rows in the
/// points' order. The first error stops the sweep.
fn solve_all<P: Sync, R: Send + Clone>(
    points: &[(P, Scenario)],
    jobs: usize,
    solve: impl Fn(&P, &Scenario, bool) -> CliResult<R> + Sync,
    describe: impl Fn(&R) -> String,
) -> CliResult<Vec<R>> {
    let threaded = jobs <= 1;
    let workers = jobs.min(points.len()).max(1);
    let mut bar = Progress::new("sweep", points.len());
    let next = AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicBool::new(false);
    let mut slots: Vec<Option<R>> = vec![None; points.len()];
    let mut first_error = None;
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<(usize, CliResult<R>)>();
        for _ in 0..workers {
            let tx = tx.clone();
            let (next, failed, solve) = (&next, &failed, &solve);
            scope.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= points.len() || failed.load(Ordering::Relaxed) {
                    break;
                }
                let (p, s) = &points[i];
                if tx.send((i, solve(p, s, threaded))).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for (i, r) in rx {
            match r {
                Ok(row) => {
                    bar.step(&describe(&row));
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
    let (name, base) = input::scenario(a.scenario.as_deref(), &a.edits.set)?;
    if let Some(out) = &a.out {
        input::check_output(out)?;
        if out.as_os_str() != "-" {
            input::check_output(&result::sweep_provenance_path(out))?;
        }
    }
    let jobs = a.jobs.map_or_else(cores, usize::from);
    let t0 = std::time::Instant::now();
    let (text, axes, columns): (String, result::SweepAxes, Vec<String>) = if a.grid.is_empty() {
        check_base(&name, &base)?;
        let rows = compute(&base, &a.xi0.0, &a.aic2.0, jobs)?;
        let mut axes = vec![("xi0".to_string(), a.xi0.0.clone())];
        if base.dimension == 2 {
            axes.push(("yi0".to_string(), a.xi0.0.clone()));
        }
        axes.push(("aic2".to_string(), a.aic2.0.clone()));
        let columns = csv::sweep_columns(base.dimension);
        (csv::sweep(&rows), axes, columns)
    } else {
        let rows = compute_grid(&base, &a.grid, jobs)?;
        let paths: Vec<String> = a.grid.iter().map(|g| g.path.clone()).collect();
        let axes = a
            .grid
            .iter()
            .map(|g| (g.path.clone(), g.values.clone()))
            .collect();
        let columns = csv::grid_columns(&paths);
        (csv::grid_sweep(&paths, &rows), axes, columns)
    };
    match &a.out {
        Some(out) => {
            input::write_output(out, &text)?;
            if out.as_os_str() != "-" {
                // Beside the CSV, what made it (the CSV itself stays plain for any reader).
                let rows = text.lines().count() - 1;
                let seconds = t0.elapsed().as_secs_f64();
                let provenance = result::sweep_provenance(
                    &base,
                    &Options::default(),
                    &axes,
                    &columns,
                    rows,
                    seconds,
                );
                let side = result::sweep_provenance_path(out);
                let json = serde_json::to_string_pretty(&provenance)
                    .expect("provenance serialises")
                    + "\n";
                input::write_output(&side, &json)?;
                input::print_stderr(&format!("wrote {} and {}\n", out.display(), side.display()));
            }
        }
        None => input::print_stdout(&text),
    }
    Ok(())
}
