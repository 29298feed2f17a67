//! Solving with the GIL released: the multistart of `optimize::solve` stepped on one thread
//! per share, the calling thread waking every [`POLL`] to take the GIL for a moment, check
//! for Ctrl-C and report progress; and the library's other analyses (`compare`, the best
//! parked placement, the closed loop), each as the CLI calls it.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Mutex};
use std::time::{Duration, Instant};

use diffusion_guidance::analysis::{self, accuracy, simulate::Simulation};
use diffusion_guidance::format::schema::SAMPLING;
use diffusion_guidance::optimize::{self, Multistart, MultistartRun, Options, Problem, Start};
use diffusion_guidance::{Criterion, Error, InitialCondition, Scenario};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert;
use crate::errors::{self, to_py};
use crate::result::{Comparison, Solved};

/// How often a solve takes the GIL to check for Ctrl-C and call the progress callback.
const POLL: Duration = Duration::from_millis(100);

/// What the shares report between two polls: (finished, starts, best cost) per share.
type Reports = Mutex<Vec<(usize, usize, Option<f64>)>>;

/// Calls `progress` (if any) with `{phase, fraction, finished, starts, best_cost}`.
fn report(
    py: Python<'_>,
    progress: Option<&Py<PyAny>>,
    phase: &str,
    reports: &Reports,
) -> PyResult<()> {
    let Some(cb) = progress else {
        return Ok(());
    };
    let (finished, starts, best) = {
        let r = reports.lock().expect("a share's report");
        r.iter()
            .fold((0, 0, None::<f64>), |(f, s, b), &(fi, si, bi)| {
                let best = match (b, bi) {
                    (Some(x), Some(y)) => Some(x.min(y)),
                    (x, y) => x.or(y),
                };
                (f + fi, s + si, best)
            })
    };
    let d = PyDict::new(py);
    d.set_item("phase", phase)?;
    d.set_item(
        "fraction",
        if starts > 0 {
            finished as f64 / starts as f64
        } else {
            0.0
        },
    )?;
    d.set_item("finished", finished)?;
    d.set_item("starts", starts)?;
    d.set_item("best_cost", best)?;
    cb.call1(py, (d,))?;
    Ok(())
}

/// `optimize::solve(s, criterion, extra, options)`, stepped: the same starts in the same
/// shares, each share a `MultistartRun` on its own thread, merged as the library merges them
/// (so the result is the library's, bit for bit). Between steps the calling thread checks for
/// Ctrl-C (KeyboardInterrupt stops every share at its next step) and reports progress.
fn multistart(
    py: Python<'_>,
    s: &Scenario,
    criterion: &Criterion,
    extra: &[Start],
    options: Options,
    progress: Option<&Py<PyAny>>,
    phase: &str,
) -> PyResult<Multistart> {
    let mut starts = optimize::default_starts(s);
    starts.extend_from_slice(extra);
    let w = diffusion_guidance::optimize::multistart::shares(starts.len());
    let cancel = AtomicBool::new(false);
    let reports: Reports = Mutex::new(vec![(0, 0, None); w]);
    let (parts, interrupted) = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel::<()>();
            let handles: Vec<_> = (0..w)
                .map(|first| {
                    let tx = tx.clone();
                    let (starts, cancel, reports) = (&starts, &cancel, &reports);
                    scope.spawn(move || -> Result<Option<Multistart>, Error> {
                        let share = || -> Result<Option<Multistart>, Error> {
                            let mut run = MultistartRun::new(
                                s,
                                criterion.clone(),
                                starts.clone(),
                                first,
                                w,
                                options,
                            )?;
                            loop {
                                if cancel.load(Ordering::Relaxed) {
                                    return Ok(None);
                                }
                                let done = run.step()?;
                                let r = run.report();
                                reports.lock().expect("a share's report")[first] =
                                    (r.finished, r.starts, r.best_cost);
                                if done {
                                    return Ok(run.into_result());
                                }
                            }
                        };
                        let out = share();
                        if out.is_err() {
                            cancel.store(true, Ordering::Relaxed);
                        }
                        let _ = tx.send(());
                        out
                    })
                })
                .collect();
            drop(tx);
            let mut interrupted = None;
            let mut running = w;
            while running > 0 {
                match rx.recv_timeout(POLL) {
                    Ok(()) => running -= 1,
                    Err(mpsc::RecvTimeoutError::Timeout) => {}
                    Err(mpsc::RecvTimeoutError::Disconnected) => break,
                }
                if interrupted.is_none() {
                    let checked = Python::attach(|py| {
                        py.check_signals()?;
                        report(py, progress, phase, &reports)
                    });
                    if let Err(e) = checked {
                        cancel.store(true, Ordering::Relaxed);
                        interrupted = Some(e);
                    }
                }
            }
            let parts: Vec<Result<Option<Multistart>, Error>> = handles
                .into_iter()
                .map(|h| h.join().expect("a solver thread panicked"))
                .collect();
            (parts, interrupted)
        })
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    // A share stops early (None) only when another one failed: report that one's error.
    let parts: Vec<Option<Multistart>> = parts
        .into_iter()
        .collect::<Result<_, Error>>()
        .map_err(to_py)?;
    let mut done: Vec<Multistart> = parts.into_iter().flatten().collect();
    assert_eq!(done.len(), w, "every share ran to its end");
    report(py, progress, phase, &reports)?;
    if done.len() == 1 {
        return Ok(done.pop().expect("one share"));
    }
    optimize::merge(done).map_err(to_py)
}

/// A solve's failure: the library's error, or Python's (Ctrl-C, a failing callback), so that
/// the library's loop of [`accuracy::solve_converged_with`] can carry either.
enum Failure {
    Library(Error),
    Python(PyErr),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Library(e)
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> Self {
        match f {
            Failure::Library(e) => to_py(e),
            Failure::Python(e) => e,
        }
    }
}

/// Solves AP (or P1 with `known_ic`) from every default start, as `diffusion-guidance solve`
/// does (with `every_start`, `tolerance`, `max_iterations`, `warm_start` (a result file's
/// JSON text), `converged` and `mode_tolerance`: as `solve --every-start --tolerance
/// --max-iterations --warm-start --converged --mode-tolerance`, checked by the library), and
/// the cost's error bars. The GIL is released while solving; Ctrl-C stops the solve;
/// `progress` (a callable) is called with a dict `{phase, fraction, finished, starts,
/// best_cost}` about ten times a second.
#[pyfunction]
#[pyo3(signature = (scenario, known_ic = false, every_start = false, tolerance = None, max_iterations = None, progress = None, warm_start = None, converged = false, mode_tolerance = None))]
#[allow(clippy::too_many_arguments)]
pub fn solve(
    py: Python<'_>,
    scenario: &str,
    known_ic: bool,
    every_start: bool,
    tolerance: Option<f64>,
    max_iterations: Option<usize>,
    progress: Option<Py<PyAny>>,
    warm_start: Option<&str>,
    converged: bool,
    mode_tolerance: Option<f64>,
) -> PyResult<Solved> {
    let s = crate::read_scenario(scenario)?;
    let criterion = optimize::criterion_for(&s, known_ic).map_err(to_py)?;
    let t0 = Instant::now();
    let stopping = Options::with_stopping(tolerance, max_iterations).map_err(to_py)?;
    let options = Options {
        symmetry: !every_start,
        ..stopping
    };
    let warm = match warm_start {
        Some(text) => {
            vec![
                diffusion_guidance::io::result::warm_start(&crate::read_json(text)?, &s, known_ic)
                    .map_err(to_py)?,
            ]
        }
        None => Vec::new(),
    };
    if converged && !warm.is_empty() {
        return Err(errors::option(
            "warm_start",
            "not with converged (each doubling of the modes solves anew)",
            None,
        ));
    }
    if !converged && mode_tolerance.is_some() {
        return Err(errors::option(
            "mode_tolerance",
            "only with converged",
            None,
        ));
    }
    let (s, ms, estimate) = if converged {
        let rel = mode_tolerance.unwrap_or(accuracy::MODE_TOLERANCE);
        if !(rel.is_finite() && rel > 0.0) {
            return Err(errors::option(
                "mode_tolerance",
                &format!("got {rel}"),
                Some("a positive relative error"),
            ));
        }
        let c = accuracy::solve_converged_with(&s, known_ic, rel, |sc, criterion, extra| {
            let phase = format!("solve at N = {}", sc.modes);
            multistart(
                py,
                sc,
                &criterion,
                extra,
                options,
                progress.as_ref(),
                &phase,
            )
            .map_err(Failure::Python)
        })?;
        (c.scenario, c.result, c.estimate)
    } else {
        let ms = multistart(
            py,
            &s,
            &criterion,
            &warm,
            options,
            progress.as_ref(),
            "solve",
        )?;
        let guidance = ms.best.flat_guidance();
        let estimate = py
            .detach(|| accuracy::error_estimate(&s, &criterion, &guidance))
            .map_err(to_py)?;
        (s, ms, estimate)
    };
    let seconds = t0.elapsed().as_secs_f64();
    Ok(Solved::new(s, ms, seconds, Some(estimate), options))
}

/// The paper's experiment, as `diffusion-guidance compare` runs it (`analysis::compare`): AP,
/// then P1 at AP's worst-case initial condition a_IC·v, with the GIL released.
#[pyfunction]
pub fn compare(py: Python<'_>, scenario: &str) -> PyResult<Comparison> {
    let s = crate::read_scenario(scenario)?;
    let t0 = Instant::now();
    let (ap, p1) = py
        .detach(|| analysis::compare(&s, Options::default()))
        .map_err(to_py)?;
    let seconds = t0.elapsed().as_secs_f64();
    let z0 = ap.best.worst_case_ic.clone();
    let mut p1_scenario = s.clone();
    p1_scenario.initial_condition = Some(InitialCondition::Coefficients(z0));
    let options = Options::default();
    let ap = Solved::new(s, ap, f64::NAN, None, options);
    let p1 = Solved::new(p1_scenario, p1, f64::NAN, None, options);
    Comparison::new(py, ap, p1, seconds)
}

/// The best stationary placement (`analysis::stationary::best_placement`) for AP, or for P1
/// with `known_ic`: `{positions, total, pde, lambda_max}`, `positions` of shape (m,) in 1D
/// and (m, 2) in 2D.
#[pyfunction]
#[pyo3(signature = (scenario, known_ic = false))]
pub fn stationary<'py>(
    py: Python<'py>,
    scenario: &str,
    known_ic: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let s = crate::read_scenario(scenario)?;
    let criterion = optimize::criterion_for(&s, known_ic).map_err(to_py)?;
    let parked = py
        .detach(|| analysis::stationary::best_placement(&s, criterion))
        .map_err(to_py)?;
    let d = PyDict::new(py);
    let shape = if s.dimension == 2 {
        vec![s.m(), 2]
    } else {
        vec![s.m()]
    };
    d.set_item(
        "positions",
        convert::shaped(py, parked.positions.clone(), &shape)?,
    )?;
    d.set_item("total", parked.total)?;
    d.set_item("pde", parked.pde)?;
    d.set_item("lambda_max", parked.lambda_max)?;
    Ok(d)
}

/// The closed loop as a dict of arrays: `times` (T,), `norms` (T,), `states` (T, N),
/// `controls` (T, m), `positions` (T, m) or (T, m, 2), `grid` (G,), `field_times` (F,),
/// `field` (F, G) in 1D or (F, G, G) in 2D (rows by y from y = 0), `cost`, `predicted_cost`.
pub fn simulation<'py>(
    py: Python<'py>,
    s: &Scenario,
    sim: &Simulation,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("times", convert::vector(py, &sim.times))?;
    d.set_item("norms", convert::vector(py, &sim.norms))?;
    d.set_item("states", convert::rows(py, &sim.states, 1)?)?;
    d.set_item("controls", convert::rows(py, &sim.controls, 1)?)?;
    d.set_item("positions", convert::rows(py, &sim.positions, s.dimension)?)?;
    d.set_item("grid", convert::vector(py, &sim.grid))?;
    d.set_item("field_times", convert::vector(py, &sim.field_times))?;
    if s.dimension == 2 {
        let g = sim.grid.len();
        let flat: Vec<f64> = sim.field_2d.iter().flatten().flatten().copied().collect();
        d.set_item(
            "field",
            convert::shaped(py, flat, &[sim.field_2d.len(), g, g])?,
        )?;
    } else {
        d.set_item("field", convert::rows(py, &sim.field, 1)?)?;
    }
    d.set_item("cost", sim.cost)?;
    d.set_item("predicted_cost", sim.predicted_cost)?;
    Ok(d)
}

/// The field's points per axis when not given: the page's sampling for the dimension.
pub fn grid_points(s: &Scenario, given: Option<usize>) -> usize {
    given.unwrap_or(SAMPLING.field_points_for(s.dimension))
}

/// The closed loop of a scenario under `guidance` (K·m·d values, interval-major) from `z0`
/// (N coefficients; default: the scenario's `initial_condition`).
#[pyfunction]
#[pyo3(signature = (scenario, guidance, z0 = None, grid_points = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &str,
    guidance: Vec<f64>,
    z0: Option<Vec<f64>>,
    grid_points: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = crate::read_scenario(scenario)?;
    let z0 = match z0 {
        Some(z) => z,
        None => match optimize::criterion_for(&s, true).map_err(to_py)? {
            Criterion::Known(z) => z,
            Criterion::WorstCase => unreachable!("criterion_for(known_ic) is Known"),
        },
    };
    let points = self::grid_points(&s, grid_points);
    let sim = py
        .detach(|| analysis::simulate::simulate(&s, &guidance, &z0, points))
        .map_err(to_py)?;
    simulation(py, &s, &sim)
}

/// The closed loop of a result file (JSON text of `solve --out`, or the `which` half, "ap" or
/// "p1", of a `compare` result) from the initial condition it was solved for, by the
/// library's rule (`io::result::read_guided`), as `diffusion-guidance simulate` reads it.
#[pyfunction]
#[pyo3(signature = (result, which = "ap", grid_points = None))]
pub fn simulate_result<'py>(
    py: Python<'py>,
    result: &str,
    which: &str,
    grid_points: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let half = match which {
        "ap" | "AP" => Problem::AP,
        "p1" | "P1" => Problem::P1,
        other => {
            return Err(errors::option(
                "which",
                &format!("got {other:?}"),
                Some("\"ap\" or \"p1\""),
            ))
        }
    };
    let value = crate::read_json(result)?;
    let g = diffusion_guidance::io::result::read_guided(&value, half).map_err(to_py)?;
    let points = self::grid_points(&g.scenario, grid_points);
    let sim = py
        .detach(|| analysis::simulate::simulate(&g.scenario, &g.guidance, &g.z0, points))
        .map_err(to_py)?;
    simulation(py, &g.scenario, &sim)
}
