//! The browser binding: a thin layer that converts types and errors. A Rust [`Error`] becomes a
//! JS exception carrying the same message.
//!
//! ```js
//! // scenario JSON, knownIc, multistart, warmStart (K·m values or undefined), first, stride
//! const solver = new Solver(scenarioJson, false, true, undefined, 0, 1);
//! let p;
//! do { p = solver.step(); postMessage(p); } while (!p.done);   // or solver.solve()
//! const result = solver.result();
//! ```

use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::error::Error;
use crate::motion::Motion;
use crate::objective::{Criterion, Objective};
use crate::optimize::{
    self, criterion_for, default_starts, Multistart, Options, Run, Solution, Start,
};
use crate::scenario::Scenario;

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
    let checked = Scenario::from_json(json)
        .and_then(|s| criterion_for(&s, known_ic).map(|_| s))
        .map_or_else(|e| Validation::Error(e.report()), Validation::Scenario);
    to_js(&checked)
}

/// The scenario format: every numeric field's key, symbol, meaning, unit, default and allowed
/// range, the ways of giving z₀, the size limits and the sweep's grid
/// ([`crate::schema::schema`]).
#[wasm_bindgen(js_name = scenarioSchema)]
pub fn scenario_schema() -> Result<JsValue, JsError> {
    to_js(&crate::schema::schema())
}

/// The library version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

#[derive(Serialize)]
struct StepReport<'a> {
    start: usize,
    starts: usize,
    finished: usize,
    run: usize,
    label: &'a str,
    iteration: usize,
    total_iterations: usize,
    cost: f64,
    best_cost: Option<f64>,
    gradient_norm: f64,
    evaluations: usize,
    trajectory: Vec<Vec<f64>>,
    done: bool,
}

/// A multistart solve driven one L-BFGS iteration at a time.
#[wasm_bindgen]
pub struct Solver {
    scenario: Scenario,
    proto: Objective,
    motion: Motion,
    starts: Vec<Start>,
    options: Options,
    current: usize,
    run: Option<Run>,
    solutions: Vec<Solution>,
    total_iterations: usize,
    result: Option<Multistart>,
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
        let scenario = Scenario::from_json(json)?;
        let criterion: Criterion = criterion_for(&scenario, known_ic)?;
        let proto = Objective::new(&scenario, criterion)?;
        let mut starts = Vec::new();
        if let Some(w) = warm {
            if w.len() == proto.dim() && w.iter().all(|v| v.is_finite()) {
                starts.push(Start {
                    label: "warm start".into(),
                    guidance: w,
                });
            }
        }
        if multistart || starts.is_empty() {
            starts.extend(default_starts(&scenario));
        }
        let stride = stride.max(1);
        let starts: Vec<Start> = starts.into_iter().skip(first).step_by(stride).collect();
        if starts.is_empty() {
            return Err(Error::Optimizer {
                message: "this worker's share of the starts is empty".into(),
            });
        }
        Ok(Solver {
            motion: Motion::new(&scenario),
            scenario,
            proto,
            starts,
            options: Options::default(),
            current: 0,
            run: None,
            solutions: Vec::new(),
            total_iterations: 0,
            result: None,
        })
    }

    fn step_inner(&mut self) -> Result<bool, Error> {
        if self.result.is_some() {
            return Ok(true);
        }
        match &mut self.run {
            None => {
                let run = Run::new(
                    self.proto.clone(),
                    &self.starts[self.current].guidance,
                    self.options,
                )?;
                self.run = Some(run);
            }
            Some(run) => {
                run.step()?;
                self.total_iterations += 1;
            }
        }
        if self.run.as_ref().is_some_and(|r| r.is_done()) {
            let run = self.run.take().expect("checked above");
            let mut sol = optimize::finish(&self.scenario, run, self.options)?;
            sol.start = self.starts[self.current].label.clone();
            self.solutions.push(sol);
            self.current += 1;
            if self.current == self.starts.len() {
                self.result = Some(optimize::gather(std::mem::take(&mut self.solutions))?);
                return Ok(true);
            }
        }
        Ok(false)
    }
}

#[wasm_bindgen]
impl Solver {
    /// Creates a solver for a scenario (JSON text). `known_ic` solves P1 with the scenario's
    /// `initial_condition`; `warm_start` (K·m values) is tried first; `multistart = false`
    /// runs the warm start alone. `first` and `stride` select every stride-th start from
    /// `first`, so several workers can share one multistart.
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

    /// Runs one L-BFGS iteration of the current start and reports progress:
    /// `{start, starts, finished, run, label, iteration, total_iterations, cost, best_cost,
    /// gradient_norm, evaluations, trajectory, done}`. `label`, `iteration` and `cost` belong
    /// to start number `run`: right after a start finishes they are its final values (and
    /// `start` already counts the next one), and once done they are the best start's;
    /// `finished` is the number of starts done.
    pub fn step(&mut self) -> Result<JsValue, JsError> {
        let done = self.step_inner().map_err(js)?;
        let m = self.scenario.m();
        let (label, iteration, cost, gradient_norm, evaluations, guidance) = match &self.run {
            Some(run) => {
                let p = run.progress();
                (
                    self.starts[self.current].label.as_str(),
                    p.iteration,
                    p.cost,
                    p.gradient_norm,
                    p.evaluations,
                    run.guidance().to_vec(),
                )
            }
            None => {
                let last = self
                    .result
                    .as_ref()
                    .map(|r| &r.best)
                    .or(self.solutions.last())
                    .expect("a start has finished");
                (
                    last.start.as_str(),
                    last.iterations,
                    last.cost.total,
                    0.0,
                    last.evaluations,
                    last.flat_guidance(),
                )
            }
        };
        let mut bounds = vec![0.0; (self.scenario.intervals + 1) * m];
        self.motion.boundaries(&guidance, &mut bounds);
        let best_cost = self
            .result
            .as_ref()
            .map(|r| r.best.cost.total)
            .or_else(|| self.solutions.iter().map(|s| s.cost.total).reduce(f64::min));
        to_js(&StepReport {
            start: self.current.min(self.starts.len() - 1),
            starts: self.starts.len(),
            finished: if self.result.is_some() {
                self.starts.len()
            } else {
                self.solutions.len()
            },
            run: self
                .starts
                .iter()
                .position(|s| s.label == label)
                .unwrap_or(self.current),
            label,
            iteration,
            total_iterations: self.total_iterations,
            cost,
            best_cost,
            gradient_norm,
            evaluations,
            trajectory: bounds.chunks(m).map(|c| c.to_vec()).collect(),
            done,
        })
    }

    /// Runs every remaining start to the end and returns the result.
    pub fn solve(&mut self) -> Result<JsValue, JsError> {
        while !self.step_inner().map_err(js)? {}
        self.result()
    }

    /// The multistart result `{best, minima, runs}` once done (else `undefined`).
    pub fn result(&self) -> Result<JsValue, JsError> {
        match &self.result {
            Some(r) => to_js(r),
            None => Ok(JsValue::UNDEFINED),
        }
    }
}

/// The closed loop under `guidance` (K·m values) from `z0` (N coefficients): `{times, norms,
/// states, controls, positions, cost, predicted_cost, grid, field_times, field}`.
#[wasm_bindgen]
pub fn simulate(
    json: &str,
    guidance: Vec<f64>,
    z0: Vec<f64>,
    grid_points: usize,
) -> Result<JsValue, JsError> {
    let s = Scenario::from_json(json).map_err(js)?;
    to_js(&crate::simulate::simulate(&s, &guidance, &z0, grid_points).map_err(js)?)
}

/// The cost of parking every actuator at its start (p ≡ 0, α = 0): `{positions, total, pde,
/// lambda_max}`; `known_ic` uses the scenario's initial condition (P1).
#[wasm_bindgen(js_name = parkedCost)]
pub fn parked_cost(json: &str, known_ic: bool) -> Result<JsValue, JsError> {
    let s = Scenario::from_json(json).map_err(js)?;
    let c = criterion_for(&s, known_ic).map_err(js)?;
    to_js(&crate::stationary::parked_at_start(&s, c).map_err(js)?)
}

#[derive(Serialize)]
struct PlacementReport {
    done: bool,
    evaluations: usize,
    sweep: usize,
    actuator: usize,
    best_total: f64,
}

/// The best stationary placement driven one cost evaluation at a time, so that a worker can
/// slice it and cancel it ([`crate::stationary::PlacementSearch`]).
#[wasm_bindgen]
pub struct Placement {
    search: crate::stationary::PlacementSearch,
}

#[wasm_bindgen]
impl Placement {
    /// Starts the search for a scenario (JSON text); `known_ic` uses its initial condition.
    #[wasm_bindgen(constructor)]
    pub fn new(json: &str, known_ic: bool) -> Result<Placement, JsError> {
        let s = Scenario::from_json(json).map_err(js)?;
        let c = criterion_for(&s, known_ic).map_err(js)?;
        let search = crate::stationary::PlacementSearch::new(&s, c).map_err(js)?;
        Ok(Placement { search })
    }

    /// One cost evaluation: `{done, evaluations, sweep, actuator, best_total}`.
    pub fn step(&mut self) -> Result<JsValue, JsError> {
        let done = self.search.step().map_err(js)?;
        let (sweep, actuator) = self.search.position();
        to_js(&PlacementReport {
            done,
            evaluations: self.search.evaluations(),
            sweep,
            actuator,
            best_total: self.search.best().total,
        })
    }

    /// The best placement so far (the answer once `step` has reported done):
    /// `{positions, total, pde, lambda_max}`.
    pub fn result(&self) -> Result<JsValue, JsError> {
        to_js(self.search.best())
    }
}

/// z(x) = Σ c_n √2 sin(nπx) at `points` equally spaced x in [0, 1] (at most 10001).
#[wasm_bindgen(js_name = fieldProfile)]
pub fn field_profile(coefficients: Vec<f64>, points: usize) -> Result<Vec<f64>, JsError> {
    if !(2..=crate::scenario::MAX_SAMPLES).contains(&points)
        || coefficients.len() > crate::scenario::MAX_MODES
    {
        return Err(JsError::new(
            "fieldProfile: points must be in [2, 10001] and at most 64 coefficients",
        ));
    }
    let xs: Vec<f64> = (0..points)
        .map(|j| j as f64 / (points - 1) as f64)
        .collect();
    Ok(crate::galerkin::field(&coefficients, &xs))
}

/// Projects samples on a uniform grid of [0, 1] (endpoints included) onto `modes` sine modes.
#[wasm_bindgen(js_name = projectSamples)]
pub fn project_samples(samples: Vec<f64>, modes: usize) -> Result<Vec<f64>, JsError> {
    if !(2..=crate::scenario::MAX_SAMPLES).contains(&samples.len())
        || !(1..=crate::scenario::MAX_MODES).contains(&modes)
    {
        return Err(JsError::new(
            "projectSamples: 2 to 10001 samples and 1 to 64 modes",
        ));
    }
    if samples.iter().any(|v| !v.is_finite()) {
        return Err(JsError::new(
            "projectSamples: every sample must be a finite number",
        ));
    }
    Ok(crate::galerkin::project_samples(&samples, modes))
}
