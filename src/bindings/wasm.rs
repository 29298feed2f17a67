//! The browser binding: a thin layer that converts types and errors. A Rust [`Error`] becomes a
//! JS exception carrying the same message.
//!
//! ```js
//! // scenario JSON, knownIc, multistart, warmStart (K·m values or undefined), first, stride
//! const solver = new Solver(scenarioJson, false, true, undefined, 0, 1);
//! let p;
//! do { p = solver.step(); } while (!p.done);   // or solver.solve(); solver.trajectory() to draw
//! const result = solver.result();              // {best, minima, runs}
//! const loop = solver.closedLoop();            // {simulation, worstProfile, givenProfile, parked}
//! loop.simulation.field_2d;                    // 2D: a Float64Array of field_2d_shape [frames, y, x]
//! ```
//!
//! The page asks the library every rule it applies to the format's values: the sampling and
//! limits (`scenarioSchema`), whether a result warm-starts a scenario (`warmStartFits`), the
//! sweep's grid and point scenarios (`sweepGrid`, `sweepPoints`), the CSV files
//! (`closedLoopCsv`, `sweepCsv`) and the norm of a painted z₀ (`sampleNorm`).

use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::analysis;
use crate::error::Error;
use crate::format::scenario::Scenario;
use crate::objective::Criterion;
use crate::optimize::{self, criterion_for, Multistart, MultistartRun, Options, Problem};

fn js(e: Error) -> JsError {
    JsError::new(&e.to_string())
}

fn to_js<T: Serialize>(v: &T) -> Result<JsValue, JsError> {
    v.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

#[derive(Serialize)]
#[serde(rename_all = "snake_case")]
enum Validation {
    Scenario(Scenario),
    Error(crate::error::ErrorReport),
}

/// Validates a scenario for a problem (`known_ic`: P1, which needs its initial condition):
/// `{"scenario": …}` complete (defaults filled in), or `{"error": {path, got, allowed,
/// message}}` naming the field to blame. Never throws for a bad scenario.
#[wasm_bindgen(js_name = validateScenario)]
pub fn validate_scenario(json: &str, known_ic: bool) -> Result<JsValue, JsError> {
    let checked = crate::validate(json)
        .and_then(|s| criterion_for(&s, known_ic).map(|_| s))
        .map_or_else(|e| Validation::Error(e.report()), Validation::Scenario);
    to_js(&checked)
}

#[derive(Serialize)]
#[serde(rename_all = "snake_case")]
enum Read {
    Input(crate::io::result::Input),
    Error(crate::error::ErrorReport),
}

/// Reads a file the page imports by the library's one rule ([`crate::io::result::read_input`]):
/// `{"input": {scenario, problem, cost, path, what}}` (the scenario complete; `problem` and
/// `cost` null for a bare scenario), or `{"error": {path, got, allowed, message}}` with the
/// field's path in the file. Never throws for a bad file.
#[wasm_bindgen(js_name = readInput)]
pub fn read_input(text: &str) -> Result<JsValue, JsError> {
    let read = crate::io::result::read_input_text(text)
        .map_or_else(|e| Read::Error(e.report()), Read::Input);
    to_js(&read)
}

/// The scenario format: every numeric field's key, symbol, meaning, unit, default and allowed
/// range, the ways of giving z₀, the size limits and the sweep's grid
/// ([`crate::format::schema::schema`]).
#[wasm_bindgen(js_name = scenarioSchema)]
pub fn scenario_schema() -> Result<JsValue, JsError> {
    to_js(&crate::format::schema::schema())
}

/// The library version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// What a re-solve takes over from the solve before it ([`optimize::Trail`]), held by the
/// worker between solves.
#[wasm_bindgen]
pub struct Trail(optimize::Trail);

/// A multistart solve (one share of it) driven one L-BFGS iteration at a time
/// ([`optimize::MultistartRun`]); it keeps its scenario, so the closed loop and the parked
/// cost of its result need no second parse.
#[wasm_bindgen]
pub struct Solver {
    scenario: Scenario,
    criterion: Criterion,
    run: MultistartRun,
}

struct Chained {
    simulation: crate::analysis::simulate::Simulation,
    worst_profile: Vec<f64>,
    given_profile: Option<Vec<f64>>,
    parked: crate::analysis::stationary::Parked,
}

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = Reflect, js_name = set)]
    fn reflect_set(target: &JsValue, key: &str, value: &JsValue) -> bool;
    /// A copy of wasm memory's `values` as a JS Float64Array.
    #[wasm_bindgen(js_namespace = Float64Array, js_name = from)]
    fn float64_array(values: &[f64]) -> JsValue;
}

/// A closed loop's scalars and short series, serialised as they are; its snapshots go apart.
#[derive(Serialize)]
struct LoopSeries<'a> {
    times: &'a [f64],
    norms: &'a [f64],
    controls: &'a [Vec<f64>],
    positions: &'a [Vec<f64>],
    cost: f64,
    predicted_cost: f64,
    grid: &'a [f64],
    field_times: &'a [f64],
    field_shape: [usize; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    field_2d_shape: Option<[usize; 3]>,
    states_shape: [usize; 2],
}

#[derive(Serialize)]
struct LoopRest<'a> {
    #[serde(rename = "worstProfile")]
    worst_profile: &'a [f64],
    #[serde(rename = "givenProfile")]
    given_profile: Option<&'a [f64]>,
    parked: &'a crate::analysis::stationary::Parked,
}

/// Rows of equal length laid end to end, and their `[rows, length]`.
fn flat(rows: &[Vec<f64>]) -> (Vec<f64>, [usize; 2]) {
    let len = rows.first().map_or(0, Vec::len);
    (rows.concat(), [rows.len(), len])
}

/// A closed loop as the page takes it: `{simulation, worstProfile, givenProfile, parked}`, the
/// simulation's snapshots flat, in Float64Arrays a worker can hand over without a copy:
/// `field` (1D: `field_shape` = [frames, points], frame by frame), `field_2d` (2D only:
/// `field_2d_shape` = [frames, rows (y), points (x)]) and `states` (`states_shape` = [times,
/// N]); every other field as [`crate::analysis::simulate::Simulation`] has it.
fn loop_to_js(c: &Chained) -> Result<JsValue, JsError> {
    let sim = &c.simulation;
    let (field, field_shape) = flat(&sim.field);
    let (states, states_shape) = flat(&sim.states);
    let field_2d_shape = sim.field_2d.first().map(|frame| {
        [
            sim.field_2d.len(),
            frame.len(),
            frame.first().map_or(0, Vec::len),
        ]
    });
    let series = to_js(&LoopSeries {
        times: &sim.times,
        norms: &sim.norms,
        controls: &sim.controls,
        positions: &sim.positions,
        cost: sim.cost,
        predicted_cost: sim.predicted_cost,
        grid: &sim.grid,
        field_times: &sim.field_times,
        field_shape,
        field_2d_shape,
        states_shape,
    })?;
    reflect_set(&series, "field", &float64_array(&field));
    reflect_set(&series, "states", &float64_array(&states));
    if field_2d_shape.is_some() {
        let field_2d: Vec<f64> = sim.field_2d.iter().flatten().flatten().copied().collect();
        reflect_set(&series, "field_2d", &float64_array(&field_2d));
    }
    let out = to_js(&LoopRest {
        worst_profile: &c.worst_profile,
        given_profile: c.given_profile.as_deref(),
        parked: &c.parked,
    })?;
    reflect_set(&out, "simulation", &series);
    Ok(out)
}

/// A z0 profile: on `xs` in 1D; in 2D on the solution's 2D profile grid
/// ([`optimize::profile_of`]), flattened row by row.
fn profile(s: &Scenario, coefficients: &[f64], xs: &[f64]) -> Vec<f64> {
    if s.dimension == 2 {
        optimize::profile_of(s, coefficients)
    } else {
        crate::model::galerkin::field(coefficients, xs)
    }
}

/// The closed loop under `guidance` from the criterion's z0 (the given one for P1, else
/// `worst_case_ic`), both z0 profiles on `profile_points` x, and the parked cost. The field's
/// points and the profile's default to the page's sampling ([`crate::format::schema::SAMPLING`]).
fn chain(
    s: &Scenario,
    criterion: &Criterion,
    guidance: &[f64],
    worst_case_ic: &[f64],
    grid_points: Option<usize>,
    profile_points: Option<usize>,
) -> Result<Chained, Error> {
    let z0 = match criterion {
        Criterion::Known(z0) => z0.as_slice(),
        Criterion::WorstCase => worst_case_ic,
    };
    let sampling = crate::format::schema::SAMPLING;
    let grid_points = grid_points.unwrap_or(sampling.field_points_for(s.dimension));
    let points = profile_points
        .unwrap_or(sampling.profile_points)
        .clamp(2, crate::format::scenario::MAX_SAMPLES);
    let xs: Vec<f64> = (0..points)
        .map(|j| j as f64 / (points - 1) as f64)
        .collect();
    Ok(Chained {
        simulation: crate::analysis::simulate::simulate(s, guidance, z0, grid_points)?,
        worst_profile: profile(s, worst_case_ic, &xs),
        given_profile: s.initial_coefficients().map(|c| profile(s, &c, &xs)),
        parked: crate::analysis::stationary::parked_at_start(s, criterion.clone())?,
    })
}

impl Solver {
    fn build(
        json: &str,
        known_ic: bool,
        multistart: bool,
        warm: Option<Vec<f64>>,
        first: usize,
        stride: usize,
    ) -> Result<Solver, Error> {
        let scenario = crate::validate(json)?;
        let criterion = criterion_for(&scenario, known_ic)?;
        let starts = optimize::starts_with_warm(&scenario, warm, multistart);
        let run = MultistartRun::new(
            &scenario,
            criterion.clone(),
            starts,
            first,
            stride,
            Options::default(),
        )?;
        Ok(Solver {
            scenario,
            criterion,
            run,
        })
    }

    fn best(&self) -> Result<&optimize::Solution, Error> {
        Ok(&self
            .run
            .result()
            .ok_or_else(|| Error::Optimizer {
                message: "the solve has not finished".into(),
            })?
            .best)
    }

    fn chained(
        &self,
        grid_points: Option<usize>,
        profile_points: Option<usize>,
    ) -> Result<Chained, Error> {
        let best = self.best()?;
        chain(
            &self.scenario,
            &self.criterion,
            &best.flat_guidance(),
            &best.worst_case_ic,
            grid_points,
            profile_points,
        )
    }
}

#[wasm_bindgen]
impl Solver {
    /// Creates a solver for a scenario (JSON text). `known_ic` solves P1 with the scenario's
    /// `initial_condition`; `warm_start` (K·m values) is tried first; `multistart = false`
    /// runs the warm start alone. `first` and `stride` select every stride-th start from
    /// `first`, so several workers can share one multistart ([`optimize::starts_with_warm`]).
    #[wasm_bindgen(constructor)]
    pub fn new(
        json: &str,
        known_ic: bool,
        multistart: bool,
        warm_start: Option<Vec<f64>>,
        first: Option<usize>,
        stride: Option<usize>,
    ) -> Result<Solver, JsError> {
        Solver::build(
            json,
            known_ic,
            multistart,
            warm_start,
            first.unwrap_or(0),
            stride.unwrap_or(1),
        )
        .map_err(js)
    }

    /// Runs one L-BFGS iteration of the current start and reports progress, scalars only:
    /// `{run, label, iteration, cost, best_cost, finished, starts, done}`
    /// ([`optimize::StepReport`]); the positions are [`Solver::trajectory`].
    pub fn step(&mut self) -> Result<JsValue, JsError> {
        self.run.step().map_err(js)?;
        to_js(&self.run.report())
    }

    /// The positions ξ at the K + 1 interval boundaries (rows of m values) of the start the
    /// last report describes.
    pub fn trajectory(&self) -> Result<JsValue, JsError> {
        to_js(&self.run.trajectory())
    }

    /// Makes this solve's warm start follow `trail` (the [`Solver::trail`] of the solve that
    /// found it: its curvature and the secant prediction, [`optimize::Trail`]) when the warm
    /// start is that solve's optimum; call before the first step. Returns whether it is followed.
    pub fn follow(&mut self, trail: &Trail) -> bool {
        self.run.follow(trail.0.clone())
    }

    /// Once done, what the next re-solve can [`follow`](Solver::follow) (else `undefined`).
    pub fn trail(&self) -> Option<Trail> {
        self.run.trail().map(Trail)
    }

    /// Runs every remaining start to the end and returns the result.
    pub fn solve(&mut self) -> Result<JsValue, JsError> {
        self.run.run_to_end().map_err(js)?;
        self.result()
    }

    /// The multistart result `{best, minima, runs}` once done (else `undefined`); `runs` are
    /// `{start, cost, iterations}` in start order.
    pub fn result(&self) -> Result<JsValue, JsError> {
        match self.run.result() {
            Some(r) => to_js(r),
            None => Ok(JsValue::UNDEFINED),
        }
    }

    /// The closed loop of the result's best guidance, from the scenario's z0 for P1 and from
    /// the worst case for AP, the two z0 profiles on `profile_points` x and the parked cost:
    /// `{simulation, worstProfile, givenProfile, parked}`, the simulation's snapshots (`field`,
    /// `field_2d`, `states`) as flat Float64Arrays with their shapes (`loop_to_js`). Without
    /// the counts, the page's sampling for the scenario's dimension
    /// ([`crate::format::schema::SAMPLING`]).
    #[wasm_bindgen(js_name = closedLoop)]
    pub fn closed_loop(
        &self,
        grid_points: Option<usize>,
        profile_points: Option<usize>,
    ) -> Result<JsValue, JsError> {
        loop_to_js(&self.chained(grid_points, profile_points).map_err(js)?)
    }

    /// The best cost's error bars, `{cost, time, modes, refined_modes}`
    /// ([`crate::analysis::accuracy::error_estimate`]: a sweep at half the step and one at 2N modes).
    /// Apart from [`Solver::closed_loop`], so that a result can be shown before them (about
    /// a third of a warm re-solve's time on the paper example) and a drag can skip them.
    #[wasm_bindgen(js_name = errorEstimate)]
    pub fn error_estimate(&self) -> Result<JsValue, JsError> {
        let best = self.best().map_err(js)?;
        to_js(
            &crate::analysis::accuracy::error_estimate(
                &self.scenario,
                &self.criterion,
                &best.flat_guidance(),
            )
            .map_err(js)?,
        )
    }
}

/// The result file of a multistart (`{best, minima, runs}`, as `result()` or
/// `mergeResults` give it) for a scenario (JSON text), as `diffusion-guidance solve --out`
/// writes it ([`crate::io::result::result_json`]), with `extra` fields (an object, or
/// `undefined`) added at top level.
#[wasm_bindgen(js_name = resultJson)]
pub fn result_json(
    scenario: &str,
    result: JsValue,
    seconds: f64,
    extra: JsValue,
) -> Result<String, JsError> {
    let s = crate::validate(scenario).map_err(js)?;
    let ms: Multistart =
        serde_wasm_bindgen::from_value(result).map_err(|e| JsError::new(&e.to_string()))?;
    let extra: Option<serde_json::Value> = if extra.is_undefined() || extra.is_null() {
        None
    } else {
        Some(serde_wasm_bindgen::from_value(extra).map_err(|e| JsError::new(&e.to_string()))?)
    };
    Ok(crate::io::result::result_json(&s, &ms, seconds, extra))
}

/// Merges the results of the workers that shared one multistart (worker w of W ran starts
/// w, w + W, …; [`optimize::merge_shares`]): `{best, minima, runs, part, gap_small}`, `part`
/// being the index of the worker whose result holds the best, `gap_small` whether the best's
/// eigen-gap is below [`optimize::GAP_TOLERANCE`] ([`optimize::Solution::gap_small`]).
#[wasm_bindgen(js_name = mergeResults)]
pub fn merge_results(parts: JsValue) -> Result<JsValue, JsError> {
    let parts: Vec<Multistart> =
        serde_wasm_bindgen::from_value(parts).map_err(|e| JsError::new(&e.to_string()))?;
    let (merged, part) = optimize::merge_shares(parts).map_err(js)?;
    #[derive(Serialize)]
    struct Merged {
        #[serde(flatten)]
        merged: Multistart,
        part: usize,
        gap_small: bool,
    }
    let gap_small = merged.best.gap_small();
    to_js(&Merged {
        merged,
        part,
        gap_small,
    })
}

#[derive(Serialize)]
struct PointReport {
    done: bool,
    phase: Problem,
    finished: usize,
    starts: usize,
    cost: Option<f64>,
}

/// One point of Fig. 1 driven one L-BFGS iteration at a time ([`analysis::SweepPoint`]): AP
/// from the default starts, P1 at AP's worst-case z0 from those and AP's optimum, and the
/// parked cost.
#[wasm_bindgen(js_name = SweepPoint)]
pub struct SweepPointStepper {
    point: analysis::SweepPoint,
}

#[wasm_bindgen(js_class = SweepPoint)]
impl SweepPointStepper {
    /// Prepares the point for a scenario (JSON text).
    #[wasm_bindgen(constructor)]
    pub fn new(json: &str) -> Result<SweepPointStepper, JsError> {
        let s = crate::validate(json).map_err(js)?;
        let point = analysis::SweepPoint::new(&s, Options::default()).map_err(js)?;
        Ok(SweepPointStepper { point })
    }

    /// One step: `{done, phase, finished, starts, cost}` (`phase` "AP" or "P1"; `cost` the
    /// phase's best finished cost, else its running one).
    pub fn step(&mut self) -> Result<JsValue, JsError> {
        let done = self.point.step().map_err(js)?;
        let report = self.point.report();
        to_js(&PointReport {
            done,
            phase: self.point.problem(),
            finished: report.as_ref().map_or(0, |r| r.finished),
            starts: report.as_ref().map_or(0, |r| r.starts),
            cost: report.map(|r| r.best_cost.unwrap_or(r.cost)),
        })
    }

    /// The point once done: `{ap, p1, parked}`.
    pub fn result(&self) -> Result<JsValue, JsError> {
        match self.point.result() {
            Some(r) => to_js(r),
            None => Ok(JsValue::UNDEFINED),
        }
    }
}

/// The closed loop of a scenario (JSON text) under `guidance` (K·m values), as a result's
/// (`Solver.closedLoop`): from the scenario's z0 when `known_ic` and
/// it has one, else from `worst_case_ic`: `{simulation, worstProfile, givenProfile, parked}`
/// as `Solver.closedLoop` gives it (the counts as its, the snapshots flat: `loop_to_js`).
#[wasm_bindgen(js_name = closedLoopOf)]
pub fn closed_loop_of(
    json: &str,
    known_ic: bool,
    guidance: Vec<f64>,
    worst_case_ic: Vec<f64>,
    grid_points: Option<usize>,
    profile_points: Option<usize>,
) -> Result<JsValue, JsError> {
    let s = crate::validate(json).map_err(js)?;
    let criterion = criterion_for(&s, known_ic && s.initial_condition.is_some()).map_err(js)?;
    loop_to_js(
        &chain(
            &s,
            &criterion,
            &guidance,
            &worst_case_ic,
            grid_points,
            profile_points,
        )
        .map_err(js)?,
    )
}

#[derive(Serialize)]
struct PlacementReport {
    done: bool,
    evaluations: usize,
    sweep: usize,
    actuator: usize,
    /// Which coordinate of the actuator moves: 0 (x), 1 (y, in 2D).
    axis: usize,
    best_total: f64,
}

/// The best stationary placement driven one cost evaluation at a time, so that a worker can
/// slice it and cancel it ([`crate::analysis::stationary::PlacementSearch`]).
#[wasm_bindgen]
pub struct Placement {
    search: crate::analysis::stationary::PlacementSearch,
}

#[wasm_bindgen]
impl Placement {
    /// Starts the search for a scenario (JSON text); `known_ic` uses its initial condition.
    #[wasm_bindgen(constructor)]
    pub fn new(json: &str, known_ic: bool) -> Result<Placement, JsError> {
        let s = crate::validate(json).map_err(js)?;
        let c = criterion_for(&s, known_ic).map_err(js)?;
        let search = crate::analysis::stationary::PlacementSearch::new(&s, c).map_err(js)?;
        Ok(Placement { search })
    }

    /// One cost evaluation: `{done, evaluations, sweep, actuator, axis, best_total}` (`axis`
    /// 0 for x, 1 for y: which coordinate of `actuator` the sweep moves).
    pub fn step(&mut self) -> Result<JsValue, JsError> {
        let done = self.search.step().map_err(js)?;
        let (sweep, actuator, axis) = self.search.position();
        to_js(&PlacementReport {
            done,
            evaluations: self.search.evaluations(),
            sweep,
            actuator,
            axis,
            best_total: self.search.best().total,
        })
    }

    /// The best placement so far (the answer once `step` has reported done):
    /// `{positions, total, pde, lambda_max}` (`positions`: m·d values, actuator-major).
    pub fn result(&self) -> Result<JsValue, JsError> {
        to_js(self.search.best())
    }
}

/// Whether the optimum shown (a solve of the scenario `from`, JSON text, for P1 when
/// `from_known_ic`) warm-starts a solve of `to` ([`crate::io::result::warm_starts`]). Throws for
/// a scenario that is not valid.
#[wasm_bindgen(js_name = warmStartFits)]
pub fn warm_start_fits(
    from: &str,
    from_known_ic: bool,
    to: &str,
    to_known_ic: bool,
) -> Result<bool, JsError> {
    let (a, b) = (
        crate::validate(from).map_err(js)?,
        crate::validate(to).map_err(js)?,
    );
    Ok(crate::io::result::warm_starts(
        &a,
        from_known_ic,
        &b,
        to_known_ic,
    ))
}

/// The closed loop's series as the CSV the page exports ([`crate::io::csv::closed_loop_series`]):
/// `simulation` is a closed loop's `{times, norms, controls, positions, …}` (as
/// `closedLoop` gives it) of the scenario `scenario` (JSON text; its dimension decides the
/// position columns).
#[wasm_bindgen(js_name = closedLoopCsv)]
pub fn closed_loop_csv(scenario: &str, simulation: JsValue) -> Result<String, JsError> {
    let dimension = crate::validate(scenario).map_err(js)?.dimension;
    #[derive(serde::Deserialize)]
    struct Columns {
        times: Vec<f64>,
        norms: Vec<f64>,
        controls: Vec<Vec<f64>>,
        positions: Vec<Vec<f64>>,
    }
    let c: Columns =
        serde_wasm_bindgen::from_value(simulation).map_err(|e| JsError::new(&e.to_string()))?;
    let series = crate::io::csv::Series {
        times: &c.times,
        norms: &c.norms,
        controls: &c.controls,
        positions: &c.positions,
    };
    crate::io::csv::closed_loop_series(&series, dimension).map_err(js)
}

/// The sweep's rows (`[{xi0, yi0?, aic2, v_ap, v_p1, v_stationary, iterations, seconds}]`)
/// as the CSV `diffusion-guidance sweep` writes ([`crate::io::csv::sweep`]).
#[wasm_bindgen(js_name = sweepCsv)]
pub fn sweep_csv(rows: JsValue) -> Result<String, JsError> {
    let rows: Vec<crate::io::csv::SweepRow> =
        serde_wasm_bindgen::from_value(rows).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(crate::io::csv::sweep(&rows))
}

#[derive(Serialize)]
#[serde(rename_all = "snake_case")]
enum GridRead {
    Grid(crate::format::grid::PageGrid),
    Error(crate::format::grid::GridError),
}

/// The sweep panel's inputs as typed, for a scenario of `dimension` ([`crate::format::grid::page_grid`]):
/// `{grid: {xi0, aic2, points: [{xi0, yi0?, aic2}]}}`, or `{error: {input, message}}`,
/// `input` one of `from`, `to`, `step`, `aic2`. Never throws.
#[wasm_bindgen(js_name = sweepGrid)]
pub fn sweep_grid(
    from: &str,
    to: &str,
    step: &str,
    aic2: &str,
    dimension: usize,
) -> Result<JsValue, JsError> {
    let read = crate::format::grid::page_grid(from, to, step, aic2, dimension)
        .map_or_else(GridRead::Error, GridRead::Grid);
    to_js(&read)
}

#[derive(Serialize)]
#[serde(rename_all = "snake_case")]
enum PointsRead {
    Scenarios(Vec<String>),
    Error(crate::error::ErrorReport),
}

/// Each sweep point's scenario (JSON text) for a base scenario (JSON text) with one actuator
/// ([`crate::format::grid::check_base`], [`crate::format::grid::point_scenario`]): `{scenarios: [...]}` in the
/// order of `points` (as `sweepGrid` gives them), or `{error: {path, got, allowed, message}}`
/// (a point's error says which point). Never throws for a bad scenario.
#[wasm_bindgen(js_name = sweepPoints)]
pub fn sweep_points(base: &str, points: JsValue) -> Result<JsValue, JsError> {
    let points: Vec<crate::format::grid::Point> =
        serde_wasm_bindgen::from_value(points).map_err(|e| JsError::new(&e.to_string()))?;
    let read = crate::validate(base)
        .and_then(|s| crate::format::grid::check_base(&s).map(|_| s))
        .and_then(|s| {
            points
                .iter()
                .map(|p| crate::format::grid::point_scenario(&s, p).map(|x| x.to_json()))
                .collect::<Result<Vec<String>, Error>>()
        })
        .map_or_else(|e| PointsRead::Error(e.report()), PointsRead::Scenarios);
    to_js(&read)
}

/// The L² norm of a painted z₀'s interpolant ([`crate::format::grid::sample_norm`]): `samples` a list
/// of numbers on [0, 1], or a list of rows on [0, 1]² (first row y = 0).
#[wasm_bindgen(js_name = sampleNorm)]
pub fn sample_norm(samples: JsValue) -> Result<f64, JsError> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum Samples {
        Line(Vec<f64>),
        Square(Vec<Vec<f64>>),
    }
    let samples: Samples =
        serde_wasm_bindgen::from_value(samples).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(match samples {
        Samples::Line(row) => crate::format::grid::sample_norm(&[row]),
        Samples::Square(rows) => crate::format::grid::sample_norm(&rows),
    })
}
