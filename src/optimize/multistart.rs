//! The multistart: every start's run, stepped one L-BFGS iteration at a time and shardable
//! (starts `first`, `first + stride`, …), so that a thread, a Web Worker or a caller's loop
//! drives its share; [`merge`] puts the shares' results back together. [`solve`] runs one
//! share per core and merges them; the browser's workers do the same through the binding.

use serde::{Deserialize, Serialize};

use super::run::{describe, first_objective, Continuation, Curvature, Finishing, Run};
use super::symmetry::{self, Symmetry};
use super::{Options, Solution, Start};
use crate::error::{Error, Result};
use crate::motion::Motion;
use crate::objective::{Criterion, Objective};
use crate::scenario::Scenario;

/// One start's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The start's label.
    pub start: String,
    /// Its final (exact) cost.
    pub cost: f64,
    /// Its L-BFGS iterations (all phases).
    pub iterations: usize,
    /// The start whose run this one is the image of ([`Solution::image_of`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image_of: Option<String>,
}

/// The outcome of a multistart (or of one share of it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Multistart {
    /// The lowest-cost solution.
    pub best: Solution,
    /// The distinct minima found, lowest cost first (the best is the first).
    pub minima: Vec<Solution>,
    /// Per start, in start order.
    pub runs: Vec<RunSummary>,
    /// One share's: the position of each of its runs in the whole start list, for
    /// [`merge_shares`] (empty for a whole multistart, whose runs are in start order).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub order: Vec<usize>,
}

/// Two solutions are the same minimum when their costs agree to 10⁻⁶ relative and their
/// trajectories to 10⁻³.
pub fn same_minimum(a: &Solution, b: &Solution) -> bool {
    let dc = (a.cost.total - b.cost.total).abs() <= 1e-6 * (1.0 + a.cost.total.abs());
    let dx = a
        .trajectory
        .iter()
        .flatten()
        .zip(b.trajectory.iter().flatten())
        .all(|(x, y)| (x - y).abs() <= 1e-3);
    dc && dx
}

/// The distinct minima of `candidates` (given in start order, each tagged with a value
/// carried along): sorted by cost, equal costs in start order, each kept unless it is the
/// [`same_minimum`] as one kept before it.
fn distinct<T>(mut candidates: Vec<(T, Solution)>) -> Vec<(T, Solution)> {
    candidates.sort_by(|a, b| a.1.cost.total.total_cmp(&b.1.cost.total));
    let mut kept: Vec<(T, Solution)> = Vec::new();
    for c in candidates {
        if !kept.iter().any(|k| same_minimum(&k.1, &c.1)) {
            kept.push(c);
        }
    }
    kept
}

fn none_run() -> Error {
    Error::Optimizer {
        message: "no start was run".into(),
    }
}

/// Collects per-start solutions (in start order) into a [`Multistart`].
pub fn gather(solutions: Vec<Solution>) -> Result<Multistart> {
    let runs = solutions
        .iter()
        .map(|s| RunSummary {
            start: s.start.clone(),
            cost: s.cost.total,
            iterations: s.iterations,
            image_of: s.image_of.clone(),
        })
        .collect();
    let minima: Vec<Solution> = distinct(solutions.into_iter().map(|s| ((), s)).collect())
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    let best = minima.first().cloned().ok_or_else(none_run)?;
    Ok(Multistart {
        best,
        minima,
        runs,
        order: Vec::new(),
    })
}

/// Merges the results of the W shares of one multistart ([`MultistartRun::new`] with
/// `first` = w, `stride` = W; each share's `order` says which starts it ran, and a share
/// without one ran starts w, w + W, …): runs back in start order, the minima of all shares
/// told apart again. Returns the merged result and the share its best
/// came from. It equals [`gather`] over every start's solution (the minima could differ only if
/// a share dropped a solution as the same minimum as one that another share's lower minimum
/// then absorbed, which would need minima closer than the tolerances of [`same_minimum`]).
pub fn merge_shares(parts: Vec<Multistart>) -> Result<(Multistart, usize)> {
    let stride = parts.len();
    let mut runs = Vec::new();
    // Start order of each minimum: its share's run of the same label (labels are unique
    // within a multistart), numbered in the whole list.
    let mut candidates = Vec::new();
    for (w, p) in parts.into_iter().enumerate() {
        let order: Vec<usize> = if p.order.len() == p.runs.len() {
            p.order.clone()
        } else {
            (0..p.runs.len()).map(|k| w + k * stride).collect()
        };
        for m in p.minima {
            let k = p.runs.iter().position(|r| r.start == m.start).unwrap_or(0);
            candidates.push(((order[k], w), m));
        }
        runs.extend(order.into_iter().zip(p.runs));
    }
    runs.sort_by_key(|r| r.0);
    let runs = runs.into_iter().map(|r| r.1).collect();
    candidates.sort_by_key(|c| c.0 .0);
    let kept = distinct(candidates);
    let share = kept.first().map(|k| k.0 .1).ok_or_else(none_run)?;
    let minima: Vec<Solution> = kept.into_iter().map(|(_, s)| s).collect();
    Ok((
        Multistart {
            best: minima[0].clone(),
            minima,
            runs,
            order: Vec::new(),
        },
        share,
    ))
}

/// [`merge_shares`] without the share of the best.
pub fn merge(parts: Vec<Multistart>) -> Result<Multistart> {
    Ok(merge_shares(parts)?.0)
}

/// What one step of a [`MultistartRun`] reports (scalars only; the current trajectory is
/// [`MultistartRun::trajectory`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepReport<'a> {
    /// The start the next fields describe, numbered in the whole list (`first + stride·j`):
    /// the running one, else the one that finished last (its final values).
    pub run: usize,
    /// Its label.
    pub label: &'a str,
    /// Its iterations so far.
    pub iteration: usize,
    /// Its cost so far.
    pub cost: f64,
    /// The lowest final cost of this share's finished starts.
    pub best_cost: Option<f64>,
    /// Starts of this share finished.
    pub finished: usize,
    /// Starts in this share.
    pub starts: usize,
    /// Whether every start of this share has finished.
    pub done: bool,
}

/// What a re-solve takes over from the solve before it, so that a drag or a scrubbed field is
/// followed in a few iterations ([`MultistartRun::trail`], [`MultistartRun::follow`]): that
/// solve's best guidance, the guidance that solve itself followed (when it was a re-solve),
/// and the L-BFGS curvature pairs of the run that found the best.
///
/// A re-solve from a trail starts at the lowest-cost of up to three points (one cost
/// evaluation each): the last optimum p_k; the prediction of the optimum for the edited
/// scenario from the trail's last few optima; and the image of an earlier optimum of the drag
/// under a symmetry of the model that takes its scenario near the edited one (below). Its
/// initial Hessian model is the last run's curvature pairs: its first step is then the
/// quasi-Newton correction −H⁻¹∇J of the optimum to the edit.
///
/// The prediction: while the edits move the scenario's numbers θ ([`parameters`]) along one
/// line (the same field dragged or scrubbed), the optima p_k, p_{k−1}, p_{k−2} at θ_k, θ_{k−1},
/// θ_{k−2} are extrapolated to the new θ by the polynomial through them in the position
/// along that line ([`TRAIL_HISTORY`] earlier optima: quadratic). Steps of any size are
/// followed, and a step back lands on the optimum found there. On the paper example, ξ0
/// stepped by 0.01, the quadratic's start is 1.5e-6 above the new optimum where the secant
/// 2p_k − p_{k−1}'s was 1.2e-3 and p_k's 2e-2 (relative); stepped back and forth, a re-solve
/// takes 3 evaluations (`cargo run --release --example warm_trace [alternate]`,
/// `tests::following_a_drag_takes_fewer_evaluations`).
///
/// The images: the mirror x ↦ 1 − x takes the paper's example at ξ0 onto the one at 1 − ξ0,
/// and an AP optimum onto an optimum ([`crate::symmetry`]). A drag that crosses the middle has
/// passed near the mirror image of where it is, and the image of the optimum found there is a
/// start as close as the last optimum, and on the image of the branch it followed (the global
/// minimum, where the drag's own minimum is another beyond the middle, 5 – 15 % higher, until
/// it folds). The trail keeps the drag's last [`TRAIL_ARCHIVE`] optima for this. Dragged from
/// 0.1 to 0.9 by 0.04, the re-solves take 147 fine evaluations against 307 without the
/// images, and each past the middle 6 – 7 (`cargo run --release --example drag_path`,
/// `tests::a_drag_past_the_middle_starts_from_the_mirror_image_of_the_optimum_it_passed`).
#[derive(Clone)]
pub struct Trail {
    guidance: Vec<f64>,
    /// θ of the scenario `guidance` is the optimum of.
    at: Vec<f64>,
    /// Earlier optima of the drag and their θ, the newest first, at most [`TRAIL_HISTORY`].
    history: Vec<(Vec<f64>, Vec<f64>)>,
    curvature: Curvature,
    /// The drag's optima before this one with their scenarios, the newest first, at most
    /// [`TRAIL_ARCHIVE`]: a re-solve also tries the image of the one that a symmetry of the
    /// model takes nearest its scenario ([`Trail::image_start`]).
    archive: Vec<(Scenario, Vec<f64>)>,
}

/// How many optima before a trail's own it keeps for the prediction ([`Trail`]).
pub const TRAIL_HISTORY: usize = 2;

/// How many earlier optima of a drag a [`Trail`] keeps for their images.
pub const TRAIL_ARCHIVE: usize = 64;

/// How far (in the actuators' starts) the image of an earlier optimum's scenario may land
/// from the scenario re-solved for the image to be tried as its start ([`Trail`]): about
/// the length of a fast drag's step.
pub const IMAGE_REACH: f64 = 0.05;

/// The largest step, in units of the span of the optima it extrapolates from, that
/// [`Trail`]'s prediction takes (beyond it the re-solve starts at p_k).
pub const MAX_EXTRAPOLATION: f64 = 4.0;

/// Steps per interval of [`coarse_in_time`]'s objective: the splitting's own over this.
pub const COARSE_TIME_FACTOR: usize = 4;

/// The cost tolerance of a followed re-solve's coarse phase (its stopping rule's, relative):
/// about the coarse objective's own time error, which the fine phase then removes.
pub const COARSE_TOLERANCE: f64 = 1e-8;

/// The objective a followed re-solve of the paper's model starts on: the splitting at
/// 1/[`COARSE_TIME_FACTOR`] of its steps per interval (at least 2), when the scenario's
/// default objective (`objective`'s, [`crate::objective::TimeScheme::for_scenario`]) is the
/// splitting. Its evaluations cost about a quarter, and its optimum is within its time error
/// (about 3·10⁻⁷ relative at 2 steps on the paper example) of the fine one's, where the fine
/// phase takes over with its curvature pairs. A drag's large steps (ξ0 by 0.03 – 0.05, where a
/// re-solve takes 30 – 300 evaluations) then take 1.3 – 6.5 times less time (mostly 2 – 3,
/// `STEP=0.05 cargo run --release --example warm_trace`); a step of 0.01 about as long.
/// `None` for 2D and advection, RK4, and splittings of fewer than 8 steps.
pub fn coarse_in_time(s: &Scenario, objective: &Objective) -> Result<Option<Objective>> {
    let (scheme, n_sub) = crate::objective::TimeScheme::for_scenario(s);
    let splitting = crate::objective::TimeScheme::Paper(crate::riccati::Scheme::Splitting);
    if s.is_extended() || scheme != splitting || n_sub < 2 * COARSE_TIME_FACTOR {
        return Ok(None);
    }
    let coarse = n_sub / COARSE_TIME_FACTOR;
    let mut o = Objective::with_time_scheme(s, objective.criterion().clone(), scheme, coarse)?;
    o.smoothing = objective.smoothing;
    Ok(Some(o))
}

/// The numbers of a scenario as its file writes them, in one fixed order (θ of [`Trail`]).
pub fn parameters(s: &Scenario) -> Vec<f64> {
    fn walk(v: &serde_json::Value, out: &mut Vec<f64>) {
        match v {
            serde_json::Value::Number(n) => out.extend(n.as_f64()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    if let Ok(v) = serde_json::to_value(s) {
        walk(&v, &mut out);
    }
    out
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// a − b, if they have one length (scenarios of one shape).
fn sub(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    (a.len() == b.len()).then(|| a.iter().zip(b).map(|(x, y)| x - y).collect())
}

impl Trail {
    /// The prediction of [`Trail`] for a scenario with numbers `theta` ([`predict`]).
    fn predict(&self, theta: &[f64]) -> Option<Vec<f64>> {
        predict(&self.guidance, &self.at, &self.history, theta)
    }

    /// The best guidance of the solve it was taken from (K·m values).
    pub fn guidance(&self) -> &[f64] {
        &self.guidance
    }

    /// The image of the archived optimum whose scenario a symmetry of the model takes
    /// nearest `s` (within [`IMAGE_REACH`]; [`crate::symmetry::nearly_between`], which asks
    /// every field but the starts to agree, so K, m and the guidance's length).
    fn image_start(&self, s: &Scenario, criterion: &Criterion) -> Option<Vec<f64>> {
        let (sym, g, _) = self
            .archive
            .iter()
            .filter_map(|(a, g)| {
                let (sym, d) = crate::symmetry::nearly_between(a, s, criterion, IMAGE_REACH)?;
                Some((sym, g, d))
            })
            .min_by(|x, y| x.2.total_cmp(&y.2))?;
        Some(sym.guidance(s, g))
    }
}

/// The optimum at numbers `theta` predicted from the optimum `guidance` at `at` and the
/// earlier ones of `history` (newest first), as [`Trail`] says; `None` when no earlier optimum
/// lies on the line of this edit, or the edit is too long for them.
fn predict(
    guidance: &[f64],
    at: &[f64],
    history: &[(Vec<f64>, Vec<f64>)],
    theta: &[f64],
) -> Option<Vec<f64>> {
    let d = sub(theta, at)?;
    let dd = dot(&d, &d);
    if dd == 0.0 {
        return None;
    }
    // Positions along the edit: p_k at 0, the new scenario at 1.
    let mut points: Vec<(f64, &[f64])> = vec![(0.0, guidance)];
    for (g, at_j) in history {
        let Some(u) = sub(at_j, at).filter(|_| g.len() == guidance.len()) else {
            break;
        };
        let (uu, ud) = (dot(&u, &u), dot(&u, &d));
        // not on the line of this edit (|cos| < 0.999): neither are the ones before
        if uu == 0.0 || ud * ud < 0.998 * uu * dd {
            break;
        }
        let s = ud / dd;
        // the same place again (back and forth): the newer optimum stands for it
        if points.iter().all(|(t, _)| (t - s).abs() > 1e-9) {
            points.push((s, g));
        }
    }
    let span = points.iter().map(|(s, _)| s.abs()).fold(0.0, f64::max);
    if points.len() < 2 || span * MAX_EXTRAPOLATION < 1.0 {
        return None;
    }
    // Lagrange's polynomial through the points, at 1.
    let mut out = vec![0.0; guidance.len()];
    for (j, (sj, pj)) in points.iter().enumerate() {
        let w: f64 = points
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != j)
            .map(|(_, (si, _))| (1.0 - si) / (sj - si))
            .product();
        for (o, v) in out.iter_mut().zip(pj.iter()) {
            *o += w * v;
        }
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// The start being run: its L-BFGS run (and whether it is on the prototype's coarse
/// objective, [`first_objective`]), then (where needed) its smoothing continuation, with the
/// curvature pairs of the run.
enum Running {
    /// A followed re-solve's first phase, on the objective coarse in time
    /// ([`coarse_in_time`]); then `Main` on the objective itself.
    Coarse(Box<Run>),
    Main(Box<Run>, bool),
    Continuing(Box<Continuation>, Box<Curvature>),
}

impl Running {
    fn progress(&self) -> super::Progress {
        match self {
            Running::Coarse(run) | Running::Main(run, _) => run.progress(),
            Running::Continuing(c, _) => c.progress(),
        }
    }

    fn guidance(&self) -> &[f64] {
        match self {
            Running::Coarse(run) | Running::Main(run, _) => run.guidance(),
            Running::Continuing(c, _) => c.guidance(),
        }
    }
}

/// A multistart over one share of a start list, advanced one L-BFGS iteration at a time.
pub struct MultistartRun {
    scenario: Scenario,
    proto: Objective,
    motion: Motion,
    /// This share's starts, in start order.
    starts: Vec<Start>,
    /// Their positions in the whole list.
    index: Vec<usize>,
    /// For each, the earlier start of this share whose run it is the image of, and the map.
    image: Vec<Option<(usize, Symmetry)>>,
    options: Options,
    /// The running (or next) start, an index in `starts`.
    current: usize,
    run: Option<Running>,
    solutions: Vec<Solution>,
    result: Option<Multistart>,
    /// The trail followed by the first start (set by [`MultistartRun::follow`]).
    followed: Option<Trail>,
    /// The curvature pairs of the lowest-cost finished run, and its cost.
    best_curvature: Option<(f64, Curvature)>,
    /// Iterations and evaluations of a followed re-solve's coarse phase (the first start's),
    /// counted in its solution ([`MultistartRun::coarse_phase`]).
    coarse_counts: (usize, usize),
}

impl MultistartRun {
    /// Prepares share `first` of `stride` shares of `starts` (every start with `first` = 0,
    /// `stride` = 1); nothing is evaluated yet. Fails when the share is empty.
    ///
    /// When the scenario has symmetries ([`symmetry`], and [`Options::symmetry`] is set), a
    /// start that a symmetry maps an earlier start onto is not run: its solution is that
    /// start's mapped (one evaluation). The shares are then made of whole orbits (the starts
    /// run, each with its images: orbits `first`, `first + stride`, …), if there are at
    /// least `stride` of them; otherwise, and without symmetries, share w runs starts w,
    /// w + W, … .
    pub fn new(
        s: &Scenario,
        criterion: Criterion,
        starts: Vec<Start>,
        first: usize,
        stride: usize,
        options: Options,
    ) -> Result<MultistartRun> {
        let stride = stride.max(1);
        let symmetries = if options.symmetry {
            symmetry::of(s, &criterion)
        } else {
            Vec::new()
        };
        let orbits = symmetry::orbits(s, &symmetries, &starts);
        let runs: Vec<usize> = (0..starts.len()).filter(|&j| orbits[j].is_none()).collect();
        let by_orbits = !symmetries.is_empty() && runs.len() >= stride;
        let index: Vec<usize> = if !by_orbits {
            (first..starts.len()).step_by(stride).collect()
        } else {
            let mine: Vec<usize> = runs.iter().copied().skip(first).step_by(stride).collect();
            let root = |j: usize| orbits[j].as_ref().map_or(j, |(r, _)| *r);
            (0..starts.len())
                .filter(|&j| mine.contains(&root(j)))
                .collect()
        };
        let image = index
            .iter()
            .map(|&j| {
                let (r, sym) = orbits[j].clone().filter(|_| by_orbits)?;
                let local = index.iter().position(|&k| k == r)?;
                Some((local, sym))
            })
            .collect();
        let starts: Vec<Start> = index.iter().map(|&j| starts[j].clone()).collect();
        if starts.is_empty() {
            return Err(Error::Optimizer {
                message: "this share of the starts is empty".into(),
            });
        }
        Ok(MultistartRun {
            proto: Objective::new(s, criterion)?,
            motion: Motion::new(&s.axis_scenario()),
            scenario: s.clone(),
            starts,
            index,
            image,
            options,
            current: 0,
            run: None,
            solutions: Vec::new(),
            result: None,
            followed: None,
            best_curvature: None,
            coarse_counts: (0, 0),
        })
    }

    /// Makes the first start follow `trail` (see [`Trail`]) when it is the trail's own best
    /// guidance, bit for bit (the caller's warm start is the shown optimum), and nothing has
    /// been evaluated yet. Returns whether the trail is followed.
    pub fn follow(&mut self, trail: Trail) -> bool {
        let fits = self.index[0] == 0
            && self.solutions.is_empty()
            && self.run.is_none()
            && self.starts[0].guidance == trail.guidance;
        if fits {
            self.followed = Some(trail);
        }
        fits
    }

    /// The iterations and evaluations of a followed re-solve's phase on the objective coarse
    /// in time ([`coarse_in_time`]), which its solution's counts include; (0, 0) otherwise.
    pub fn coarse_phase(&self) -> (usize, usize) {
        self.coarse_counts
    }

    /// The trail of a finished share (its best, and the curvature that found it), for the
    /// next re-solve to [`follow`](MultistartRun::follow).
    pub fn trail(&self) -> Option<Trail> {
        let best = &self.result.as_ref()?.best;
        let (_, curvature) = self.best_curvature.as_ref()?;
        let history = self.followed.as_ref().map_or_else(Vec::new, |t| {
            std::iter::once((t.guidance.clone(), t.at.clone()))
                .chain(t.history.iter().cloned())
                .take(TRAIL_HISTORY)
                .collect()
        });
        let guidance = best.flat_guidance();
        let archive = std::iter::once((self.scenario.clone(), guidance.clone()))
            .chain(self.followed.iter().flat_map(|t| t.archive.iter().cloned()))
            .take(TRAIL_ARCHIVE)
            .collect();
        Some(Trail {
            guidance,
            at: parameters(&self.scenario),
            history,
            curvature: curvature.clone(),
            archive,
        })
    }

    /// The first run of a share that follows a trail: from the lower-cost of the last optimum
    /// and the trail's prediction, with the trail's curvature pairs; on the objective coarse in
    /// time where the scenario has one ([`coarse_in_time`]), else on the objective a run takes
    /// first ([`first_objective`]).
    fn following_run(&self, trail: &Trail) -> Result<Running> {
        let mut start = trail.guidance.clone();
        let coarse = coarse_in_time(&self.scenario, &self.proto)?;
        let (mut objective, smoothed) = match coarse {
            Some(c) => (c, None),
            None => {
                let (o, c) = first_objective(&self.scenario, &self.proto, &start)?;
                (o, Some(c))
            }
        };
        let others: Vec<Vec<f64>> = trail
            .predict(&parameters(&self.scenario))
            .into_iter()
            .chain(trail.image_start(&self.scenario, self.proto.criterion()))
            .collect();
        if !others.is_empty() {
            let mut lowest = objective.evaluate(&start)?.objective;
            for p in others {
                let cost = objective.evaluate(&p)?.objective;
                if cost < lowest {
                    (start, lowest) = (p, cost);
                }
            }
        }
        let curvature = Some(trail.curvature.clone());
        Ok(match smoothed {
            None => {
                let options = Options {
                    cost_tolerance: COARSE_TOLERANCE,
                    ..self.options
                };
                Running::Coarse(Box::new(Run::with_memory(
                    objective, &start, options, curvature,
                )?))
            }
            Some(coarse) => Running::Main(
                Box::new(Run::with_memory(
                    objective,
                    &start,
                    self.options,
                    curvature,
                )?),
                coarse,
            ),
        })
    }

    /// The solution of the current start, the image of an earlier one's under `sym` (evaluated
    /// on the prototype objective, which only ever lends out copies of its settings).
    fn image_of(&mut self, r: usize, sym: &Symmetry) -> Result<Solution> {
        let g = sym.guidance(&self.scenario, &self.solutions[r].flat_guidance());
        let mut sol = describe(&self.scenario, &mut self.proto, &g)?;
        let of = &self.solutions[r];
        // The objective is invariant: the evaluated cost agrees with `of`'s to round-off,
        // and taking `of`'s keeps a pair of images tied, the start run first.
        sol.cost = of.cost.clone();
        sol.lambda_max = of.lambda_max;
        sol.eigen_gap = of.eigen_gap;
        sol.termination = of.termination;
        sol.smoothed = of.smoothed;
        sol.image_of = Some(of.start.clone());
        Ok(sol)
    }

    /// Records the current start's solution; returns whether the share is done.
    fn finished(&mut self, mut sol: Solution) -> Result<bool> {
        sol.start = self.starts[self.current].label.clone();
        self.solutions.push(sol);
        self.current += 1;
        if self.current == self.starts.len() {
            let mut result = gather(self.solutions.clone())?;
            if self.index.iter().enumerate().any(|(k, &j)| k != j) {
                result.order = self.index.clone();
            }
            self.result = Some(result);
            return Ok(true);
        }
        Ok(false)
    }

    /// One step: starts the next run (one evaluation) or advances the running one by one
    /// L-BFGS iteration; when it stops, describes it and, where it needs the smoothing
    /// continuation, starts that, whose phases then advance one iteration a step too
    /// ([`Continuation`]); or, for a start that is the image of an earlier one, maps that
    /// one's solution (one evaluation). Returns whether the share is done.
    pub fn step(&mut self) -> Result<bool> {
        if self.result.is_some() {
            return Ok(true);
        }
        if self.run.is_none() {
            if let Some((r, sym)) = self.image[self.current].clone() {
                let sol = self.image_of(r, &sym)?;
                return self.finished(sol);
            }
        }
        match &mut self.run {
            None => {
                self.run = Some(match (&self.followed, self.current) {
                    (Some(trail), 0) => self.following_run(trail)?,
                    _ => {
                        let start = &self.starts[self.current].guidance;
                        let (objective, coarse) =
                            first_objective(&self.scenario, &self.proto, start)?;
                        Running::Main(Box::new(Run::new(objective, start, self.options)?), coarse)
                    }
                });
            }
            Some(Running::Coarse(run)) => {
                if !run.is_done() {
                    run.step()?;
                    return Ok(false);
                }
                let p = run.progress();
                self.coarse_counts = (p.iteration, p.evaluations);
                let fine = Run::with_memory(
                    self.proto.clone(),
                    run.guidance(),
                    self.options,
                    Some(run.curvature()),
                )?;
                self.run = Some(Running::Main(Box::new(fine), false));
                return Ok(false);
            }
            Some(Running::Main(run, _)) => {
                run.step()?;
            }
            Some(Running::Continuing(c, _)) => {
                let Some(sol) = c.step()? else {
                    return Ok(false);
                };
                let Some(Running::Continuing(_, curvature)) = self.run.take() else {
                    unreachable!("matched above")
                };
                return self.record(sol, *curvature);
            }
        }
        if let Some(Running::Main(run, coarse)) = self
            .run
            .take_if(|r| matches!(r, Running::Main(run, _) if run.is_done()))
        {
            let curvature = run.curvature();
            let fine = coarse.then(|| self.proto.clone());
            match Continuation::start(&self.scenario, *run, fine, self.options)? {
                Finishing::Done(sol) => return self.record(*sol, curvature),
                Finishing::Continue(c) => {
                    self.run = Some(Running::Continuing(c, Box::new(curvature)))
                }
            }
        }
        Ok(false)
    }

    /// Records a start's solution, keeping the curvature pairs of the lowest-cost run.
    fn record(&mut self, mut sol: Solution, curvature: Curvature) -> Result<bool> {
        if self.current == 0 {
            sol.iterations += self.coarse_counts.0;
            sol.evaluations += self.coarse_counts.1;
        }
        if self
            .best_curvature
            .as_ref()
            .is_none_or(|(c, _)| sol.cost.total < *c)
        {
            self.best_curvature = Some((sol.cost.total, curvature));
        }
        self.finished(sol)
    }

    /// Steps until the share is done.
    pub fn run_to_end(&mut self) -> Result<&Multistart> {
        while !self.step()? {}
        Ok(self.result.as_ref().expect("done"))
    }

    /// The result once done.
    pub fn result(&self) -> Option<&Multistart> {
        self.result.as_ref()
    }

    /// The result once done, by value.
    pub fn into_result(self) -> Option<Multistart> {
        self.result
    }

    /// The progress after the last step.
    pub fn report(&self) -> StepReport<'_> {
        let (index, label, iteration, cost) = match &self.run {
            Some(run) => {
                let p = run.progress();
                (
                    self.current,
                    self.starts[self.current].label.as_str(),
                    // counted on from a followed re-solve's coarse phase
                    p.iteration
                        + if self.current == 0 {
                            self.coarse_counts.0
                        } else {
                            0
                        },
                    p.cost,
                )
            }
            None => {
                let i = self.solutions.len().saturating_sub(1);
                match self.solutions.get(i) {
                    Some(s) => (i, s.start.as_str(), s.iterations, s.cost.total),
                    None => (0, self.starts[0].label.as_str(), 0, f64::NAN),
                }
            }
        };
        StepReport {
            run: self.index.get(index).copied().unwrap_or(0),
            label,
            iteration,
            cost,
            best_cost: self.solutions.iter().map(|s| s.cost.total).reduce(f64::min),
            finished: self.solutions.len(),
            starts: self.starts.len(),
            done: self.result.is_some(),
        }
    }

    /// The actuators' positions ξ at the K + 1 interval boundaries (rows of m values) under the
    /// guidance the report describes.
    pub fn trajectory(&self) -> Vec<Vec<f64>> {
        let flat;
        let guidance: &[f64] = match &self.run {
            Some(run) => run.guidance(),
            None => match self.solutions.last() {
                Some(s) => {
                    flat = s.flat_guidance();
                    &flat
                }
                None => &self.starts[0].guidance,
            },
        };
        let m = self.scenario.width();
        let mut bounds = vec![0.0; (self.scenario.intervals + 1) * m];
        self.motion.boundaries(guidance, &mut bounds);
        bounds.chunks(m).map(|c| c.to_vec()).collect()
    }
}

/// The number of shares [`solve`] runs at once: one per core natively, one in wasm.
fn shares(starts: usize) -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    #[cfg(target_arch = "wasm32")]
    let cores = 1;
    cores.min(starts).max(1)
}

/// Runs every start of [`super::default_starts`], then `extra` (e.g. a warm start from a
/// previous optimum), in one share per core (one in wasm), each on its own thread, and merges them.
pub fn solve(
    s: &Scenario,
    criterion: Criterion,
    extra: &[Start],
    options: Options,
) -> Result<Multistart> {
    let mut starts = super::default_starts(s);
    starts.extend_from_slice(extra);
    let w = shares(starts.len());
    let share = |first: usize| -> Result<Multistart> {
        let mut run = MultistartRun::new(s, criterion.clone(), starts.clone(), first, w, options)?;
        run.run_to_end()?;
        Ok(run.into_result().expect("done"))
    };
    if w == 1 {
        return share(0);
    }
    let parts: Vec<Result<Multistart>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..w)
            .map(|first| {
                let share = &share;
                scope.spawn(move || share(first))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a solver thread panicked"))
            .collect()
    });
    merge(parts.into_iter().collect::<Result<Vec<_>>>()?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::{default_starts, starts_with_warm};
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Two actuators on a short horizon: quick, and several distinct minima. Wide footprints
    /// keep the RK4 step few (the paper's w = 1/200 asks for 10× the work): a multistart takes
    /// 0.1 s natively, so that the browser's test runner, whose driver gives up on a page that
    /// has been busy for 20 s, holds on a loaded machine.
    fn small() -> Scenario {
        Scenario::from_json(
            r#"{"intervals": 8, "modes": 6, "actuators": [{"start": 0.3, "half_width": 0.1},
                {"start": 0.6, "half_width": 0.1}]}"#,
        )
        .unwrap()
    }

    /// Share `first` of `w` of an AP multistart over `starts`.
    fn share(s: &Scenario, starts: &[Start], first: usize, w: usize, o: Options) -> MultistartRun {
        MultistartRun::new(s, Criterion::WorstCase, starts.to_vec(), first, w, o).unwrap()
    }

    fn one_call(s: &Scenario, starts: Vec<Start>) -> Multistart {
        let mut run = share(s, &starts, 0, 1, Options::default());
        run.run_to_end().unwrap().clone()
    }

    #[test]
    fn shares_merged_equal_the_one_call_multistart() {
        let s = small();
        // A warm start first, as the page's workers get it.
        let warm = vec![0.1; s.intervals * s.m()];
        let starts = starts_with_warm(&s, Some(warm), true);
        assert_eq!(starts.len(), default_starts(&s).len() + 1);
        let whole = one_call(&s, starts.clone());
        assert!(whole.minima.len() > 1, "the check needs several minima");
        for w in [2, 3] {
            let parts: Vec<Multistart> = (0..w)
                .map(|first| {
                    let mut run = share(&s, &starts, first, w, Options::default());
                    let mut steps = 0;
                    while !run.step().unwrap() {
                        steps += 1;
                        let r = run.report();
                        assert_eq!(
                            r.run % w,
                            first,
                            "report numbers the start in the whole list"
                        );
                        assert!(!r.done);
                    }
                    assert!(steps > 0);
                    run.into_result().unwrap()
                })
                .collect();
            let best_costs: Vec<f64> = parts.iter().map(|p| p.best.cost.total).collect();
            let (merged, share) = merge_shares(parts).unwrap();
            assert!(
                (merged.best.cost.total - whole.best.cost.total).abs()
                    <= 1e-12 * whole.best.cost.total,
                "W = {w}: {} vs {}",
                merged.best.cost.total,
                whole.best.cost.total
            );
            assert_eq!(best_costs[share], merged.best.cost.total, "W = {w}");
            assert_eq!(merged.minima.len(), whole.minima.len(), "W = {w}");
            assert_eq!(merged.runs, whole.runs, "W = {w}: runs in start order");
            assert_eq!(merged, whole, "W = {w}");
        }
    }

    #[test]
    fn solve_equals_the_one_call_multistart_with_extra_starts_last() {
        let s = small();
        let extra = Start {
            label: "extra".into(),
            guidance: vec![-0.2; s.intervals * s.m()],
        };
        let mut starts = default_starts(&s);
        starts.push(extra.clone());
        let whole = one_call(&s, starts);
        let threaded = solve(&s, Criterion::WorstCase, &[extra], Options::default()).unwrap();
        assert_eq!(threaded, whole);
        assert_eq!(threaded.runs.last().unwrap().start, "extra");
    }

    #[test]
    fn a_finished_share_reports_its_last_start_numbered_in_the_whole_list() {
        let s = small();
        let starts = default_starts(&s);
        let mut run =
            MultistartRun::new(&s, Criterion::WorstCase, starts, 1, 3, Options::default()).unwrap();
        let result = run.run_to_end().unwrap().clone();
        let r = run.report();
        assert!(r.done);
        assert_eq!(r.finished, 3);
        // starts 1, 4, 7 of the nine: the last is number 7, "sine 3 +"
        assert_eq!(r.run, 7);
        assert_eq!(r.label, "sine 3 +");
        let last = result.runs.last().unwrap();
        assert_eq!(
            (r.label, r.cost, r.iteration),
            (last.start.as_str(), last.cost, last.iterations)
        );
        // the positions drawn are that start's own optimum
        let own = crate::optimize::solve_from(
            &s,
            Criterion::WorstCase,
            &default_starts(&s)[7].guidance,
            Options::default(),
        )
        .unwrap();
        assert_eq!(run.trajectory(), own.trajectory);
    }

    /// Steps ξ0 of the paper example by 0.01 five times, re-solving from the previous optimum
    /// plainly and by following the trail: the same costs, in fewer evaluations.
    #[test]
    fn following_a_drag_takes_fewer_evaluations() {
        let base = Scenario::default();
        let criterion = crate::optimize::criterion_for(&base, false).unwrap();
        // The best start of the documented set alone ("sine 3 +"; the whole multistart takes
        // long enough in the browser's test runner to time out its driver).
        let mut cold = MultistartRun::new(
            &base,
            criterion.clone(),
            default_starts(&base),
            7,
            9,
            Options::default(),
        )
        .unwrap();
        cold.run_to_end().unwrap();
        let first = cold.result().unwrap().clone();
        let warm = |s: &Scenario, g: &[f64]| {
            MultistartRun::new(
                s,
                criterion.clone(),
                starts_with_warm(s, Some(g.to_vec()), false),
                0,
                1,
                Options::default(),
            )
            .unwrap()
        };
        let mut plain_guidance = first.best.flat_guidance();
        let mut trail = cold.trail();
        let mut followed_guidance = plain_guidance.clone();
        let (mut plain_evaluations, mut followed_evaluations) = (0, 0);
        for k in 1..=5 {
            let mut s = base.clone();
            s.actuators[0].start = 0.5 + 0.01 * k as f64;
            let mut plain = warm(&s, &plain_guidance);
            plain.run_to_end().unwrap();
            let mut followed = warm(&s, &followed_guidance);
            assert!(
                followed.follow(trail.take().unwrap()),
                "a trail fits its own optimum"
            );
            followed.run_to_end().unwrap();
            let (a, b) = (plain.result().unwrap(), followed.result().unwrap());
            assert!(
                (a.best.cost.total - b.best.cost.total).abs() < 1e-8,
                "ξ0 = {}: {} vs {}",
                s.actuators[0].start,
                a.best.cost.total,
                b.best.cost.total
            );
            plain_evaluations += a.best.evaluations;
            // the work of the followed re-solve in fine evaluations: its coarse phase's cost
            // COARSE_TIME_FACTOR times less each
            let (_, coarse) = followed.coarse_phase();
            followed_evaluations += b.best.evaluations - coarse + coarse / COARSE_TIME_FACTOR;
            plain_guidance = a.best.flat_guidance();
            trail = followed.trail();
            followed_guidance = trail.as_ref().unwrap().guidance().to_vec();
        }
        // (58 against 227 when written; 99 without the coarse phase, and the quadratic
        // prediction from the third re-solve on)
        assert!(
            2 * followed_evaluations < plain_evaluations,
            "followed {followed_evaluations} vs plain {plain_evaluations} evaluations"
        );
        // A trail is not followed from another guidance.
        let mut other = warm(&base, &vec![0.0; plain_guidance.len()]);
        assert!(!other.follow(trail.unwrap()));
    }

    /// Past the middle of the paper's example, the mirror x ↦ 1 − x takes the scenario at ξ0
    /// onto the one at 1 − ξ0, which the drag passed: the re-solve starts from the mirror image
    /// of the optimum found there, the global one, where following its own minimum led it to
    /// another (5 % higher when written).
    #[test]
    fn a_drag_past_the_middle_starts_from_the_mirror_image_of_the_optimum_it_passed() {
        let at = |xi: f64| {
            let mut s = Scenario::default();
            s.actuators[0].start = xi;
            s
        };
        let criterion = crate::optimize::criterion_for(&at(0.38), false).unwrap();
        let run = |s: &Scenario, starts: Vec<Start>, first: usize, stride: usize| {
            MultistartRun::new(
                s,
                criterion.clone(),
                starts,
                first,
                stride,
                Options::default(),
            )
            .unwrap()
        };
        let resolve = |s: &Scenario, trail: Trail| {
            let mut r = run(
                s,
                starts_with_warm(s, Some(trail.guidance().to_vec()), false),
                0,
                1,
            );
            assert!(r.follow(trail));
            r.run_to_end().unwrap();
            r
        };
        // A drag by 0.04 from the global optimum at 0.38 ("constant +" of the documented set).
        let mut cold = run(&at(0.38), default_starts(&at(0.38)), 1, 9);
        cold.run_to_end().unwrap();
        let mut trail = cold.trail().unwrap();
        let mut passed = f64::NAN;
        for xi in [0.42, 0.46, 0.5] {
            let r = resolve(&at(xi), trail);
            if xi == 0.46 {
                passed = r.result().unwrap().best.cost.total;
            }
            trail = r.trail().unwrap();
        }
        assert_eq!(trail.archive.len(), 4, "the optima from 0.38 to 0.5");
        let without = Trail {
            archive: Vec::new(),
            ..trail.clone()
        };
        let image = resolve(&at(0.54), trail);
        let best = &image.result().unwrap().best;
        assert!(
            (best.cost.total - passed).abs() < 1e-9 * passed,
            "V(0.54) = V(0.46) by the mirror: {} vs {passed}",
            best.cost.total
        );
        assert!(best.evaluations <= 12, "{} evaluations", best.evaluations);
        let followed = resolve(&at(0.54), without)
            .result()
            .unwrap()
            .best
            .cost
            .total;
        assert!(
            followed > 1.01 * passed,
            "without the image the re-solve keeps to its own minimum: {followed} vs {passed}"
        );
    }

    /// The prediction is the polynomial through the trail's optima along the edit: exact for
    /// an optimum quadratic in the edited number, steps of any size; a step back lands on the
    /// optimum found there; an edit of another field, or one too long, predicts nothing.
    #[test]
    fn a_trail_predicts_the_optimum_along_the_edit() {
        // θ = (ξ0, w): the drag moves ξ0; p(ξ0) = (ξ0², 1 − ξ0, 3).
        let p = |x: f64| vec![x * x, 1.0 - x, 3.0];
        let at = |x: f64| vec![x, 2.0];
        let history = vec![(p(0.47), at(0.47)), (p(0.44), at(0.44))];
        let got = predict(&p(0.5), &at(0.5), &history, &at(0.52)).unwrap();
        for (g, w) in got.iter().zip(p(0.52)) {
            assert!((g - w).abs() < 1e-12, "{got:?} vs {:?}", p(0.52));
        }
        // back to 0.47: p(0.47) itself (the points at 0.5 and 0.47 span the step)
        let back = predict(&p(0.5), &at(0.5), &history, &at(0.47)).unwrap();
        assert!(back.iter().zip(p(0.47)).all(|(g, w)| (g - w).abs() < 1e-12));
        // another field edited: no earlier optimum on that line
        assert_eq!(predict(&p(0.5), &at(0.5), &history, &[0.5, 2.5]), None);
        // a step more than MAX_EXTRAPOLATION times the span of the optima (0.06)
        assert_eq!(predict(&p(0.5), &at(0.5), &history, &at(0.75)), None);
        assert!(predict(&p(0.5), &at(0.5), &history, &at(0.7)).is_some());
        // a history whose older point is off the line: linear from the two on it
        let bent = vec![(p(0.47), at(0.47)), (p(0.44), vec![0.44, 2.1])];
        let lin = predict(&p(0.5), &at(0.5), &bent, &at(0.52)).unwrap();
        let want: Vec<f64> = p(0.5)
            .iter()
            .zip(p(0.47))
            .map(|(a, b)| a + (a - b) * 2.0 / 3.0)
            .collect();
        assert!(lin.iter().zip(&want).all(|(g, w)| (g - w).abs() < 1e-12));
    }

    /// A followed re-solve starts on the splitting at a quarter of its steps, where the
    /// objective is the splitting: not for RK4 (few long intervals) nor for 2D.
    #[test]
    fn the_coarse_phase_is_the_splitting_at_a_quarter_of_the_steps() {
        let paper = Scenario::default();
        let objective = Objective::new(&paper, Criterion::WorstCase).unwrap();
        let coarse = coarse_in_time(&paper, &objective).unwrap().unwrap();
        let (_, n_sub) = crate::objective::TimeScheme::for_scenario(&paper);
        assert_eq!(n_sub, 8);
        let g = default_starts(&paper)[1].guidance.clone();
        let (mut fine, mut coarse) = (objective, coarse);
        let (f, c) = (fine.evaluate(&g).unwrap(), coarse.evaluate(&g).unwrap());
        let mut two = Objective::with_time_scheme(
            &paper,
            Criterion::WorstCase,
            crate::objective::TimeScheme::for_scenario(&paper).0,
            2,
        )
        .unwrap();
        assert_eq!(c.objective, two.evaluate(&g).unwrap().objective, "2 steps");
        let rel = (c.objective - f.objective).abs() / f.objective;
        assert!(rel > 0.0 && rel < 1e-5, "its time error {rel}");
        for few in [
            mirrored(),
            Scenario::from_json(r#"{"dimension": 2, "modes": 4, "intervals": 10}"#).unwrap(),
        ] {
            let o = Objective::new(&few, Criterion::WorstCase).unwrap();
            assert!(coarse_in_time(&few, &o).unwrap().is_none());
        }
    }

    /// The paper's actuator (ξ0 = 0.5, its own mirror image) on a short horizon.
    fn mirrored() -> Scenario {
        Scenario::from_json(r#"{"intervals": 8, "modes": 6}"#).unwrap()
    }

    fn every_start() -> Options {
        Options {
            symmetry: false,
            ..Options::default()
        }
    }

    #[test]
    fn an_image_start_gets_the_mirrored_solution_of_the_start_run() {
        let s = mirrored();
        let starts = default_starts(&s);
        let solve = |options: Options| {
            let mut run = share(&s, &starts, 0, 1, options);
            run.run_to_end().unwrap();
            (run.result().unwrap().clone(), run.solutions)
        };
        let (mapped, mapped_solutions) = solve(Options::default());
        let (all, all_solutions) = solve(every_start());
        assert_eq!(mapped.runs.len(), all.runs.len());
        let images: Vec<&RunSummary> = mapped
            .runs
            .iter()
            .filter(|r| r.image_of.is_some())
            .collect();
        assert_eq!(images.len(), 4, "the four ∓ starts");
        assert!(all.runs.iter().all(|r| r.image_of.is_none()));
        // The same minima, at the costs running every start finds.
        assert_eq!(mapped.minima.len(), all.minima.len());
        for (a, b) in mapped.minima.iter().zip(&all.minima) {
            assert!((a.cost.total - b.cost.total).abs() <= 1e-9 * b.cost.total);
        }
        assert_eq!(
            mapped.best.image_of, None,
            "the best is a start that was run"
        );
        let mut objective = Objective::new(&s, Criterion::WorstCase).unwrap();
        for (k, r) in mapped.runs.iter().enumerate() {
            let Some(of) = &r.image_of else { continue };
            let image = &mapped_solutions[k];
            let original = mapped_solutions.iter().find(|m| &m.start == of).unwrap();
            assert_eq!(image.image_of.as_ref(), Some(of));
            assert_eq!((image.iterations, image.evaluations), (0, 1));
            for (a, b) in image.trajectory.iter().zip(&original.trajectory) {
                assert!((a[0] - (1.0 - b[0])).abs() < 1e-14);
            }
            // the cost stated is the image's own, to round-off
            let own = objective.evaluate(&image.flat_guidance()).unwrap().total;
            assert!(
                (own - image.cost.total).abs() <= 1e-13 * own,
                "{own} vs {}",
                image.cost.total
            );
            // and the run it stands for, when done, ends where the image is
            let real = &all_solutions[k];
            assert!((real.cost.total - image.cost.total).abs() <= 1e-9 * real.cost.total);
            let gap = real
                .trajectory
                .iter()
                .zip(&image.trajectory)
                .map(|(a, b)| (a[0] - b[0]).abs())
                .fold(0.0, f64::max);
            assert!(gap < 1e-4, "start {k}: trajectories {gap} apart");
        }
    }

    #[test]
    fn shares_of_orbits_merged_equal_the_one_call_multistart() {
        let s = mirrored();
        let starts = default_starts(&s);
        let whole = one_call(&s, starts.clone());
        let shares = |w: usize, options: Options| -> Multistart {
            let parts = (0..w)
                .map(|first| {
                    let mut run = share(&s, &starts, first, w, options);
                    run.run_to_end().unwrap().clone()
                })
                .collect();
            merge(parts).unwrap()
        };
        // 5 orbits: shares of 3 and 2 orbits, or of 2, 2 and 1
        for w in [2, 3] {
            assert_eq!(shares(w, Options::default()), whole, "W = {w}");
        }
        // More shares than orbits: each runs its own starts, as without symmetry.
        let mut run = share(&s, &starts, 0, 1, every_start());
        let all = run.run_to_end().unwrap().clone();
        assert_eq!(shares(6, Options::default()), all);
    }

    /// In 2D every AP run is continued with smoothing; its phases advance one iteration a step
    /// like the run itself (a caller keeps reporting and can stop between them), to the
    /// solution the unstepped [`crate::optimize::solve_from`] gives.
    #[test]
    fn the_smoothing_continuation_advances_one_iteration_a_step() {
        let s = Scenario::from_json(
            r#"{"dimension": 2, "modes": 3, "intervals": 4, "advection": [0.3, 0.1],
                "actuators": [{"start": [0.3, 0.6]}]}"#,
        )
        .unwrap();
        let starts = default_starts(&s);
        let mut run = share(&s, &starts, 1, 13, every_start());
        let (mut steps, mut last) = (0, 0);
        while !run.step().unwrap() {
            steps += 1;
            let r = run.report();
            assert!(
                r.iteration >= last,
                "iterations {last} then {}",
                r.iteration
            );
            last = r.iteration;
        }
        let sol = run.result().unwrap().best.clone();
        assert!(
            sol.smoothed || sol.iterations > last,
            "the continuation ran"
        );
        assert!(
            steps >= sol.iterations,
            "{steps} steps for {} iterations",
            sol.iterations
        );
        let once = crate::optimize::solve_from(
            &s,
            Criterion::WorstCase,
            &starts[1].guidance,
            every_start(),
        )
        .unwrap();
        assert_eq!(sol.cost, once.cost);
        assert_eq!(
            (sol.iterations, sol.evaluations),
            (once.iterations, once.evaluations)
        );
    }

    #[test]
    fn an_empty_share_is_refused() {
        let s = small();
        let one = starts_with_warm(&s, Some(vec![0.0; s.intervals * s.m()]), false);
        assert_eq!(one.len(), 1);
        assert!(
            MultistartRun::new(&s, Criterion::WorstCase, one, 1, 2, Options::default()).is_err()
        );
    }
}
