//! The result files' schema (`diffusion-guidance schema --results`): every field of a `solve`
//! result, of a `compare` result, of a sweep row and of a sweep's provenance file, with its meaning, its unit and whether it
//! is absolute, relative, a count or a flag. tests/result_schema.rs holds it against the files
//! the CLI writes, field for field, both ways.

use serde::Serialize;

/// What kind of number (or value) a field holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A cost or a part of one, or a difference of costs: absolute, in the cost's units.
    Cost,
    /// A ratio without unit (a relative error, a relative gap, stationarity over its scale).
    Relative,
    /// A whole number of things (iterations, evaluations, modes).
    Count,
    /// Yes or no.
    Flag,
    /// Words (a label, a reason, a name).
    Text,
    /// A position on [0, 1] (or [0, 1]² per axis).
    Position,
    /// Guidance p(t), per interval (units of ξ' per unit β).
    Guidance,
    /// Coefficients of sine modes (the L² norm of the profile is that of the vector).
    Modes,
    /// Values of z on a grid of x (or x, y).
    Profile,
    /// Wall time in seconds.
    Seconds,
    /// A gradient norm: cost per unit of guidance (absolute).
    Gradient,
    /// An object or a list described by its own fields.
    Structure,
}

/// One field of a result file.
#[derive(Debug, Clone, Serialize)]
pub struct ResultField {
    /// Its path in the file: keys joined by `.`, `[]` for every entry of a list.
    pub path: &'static str,
    /// What it is.
    pub meaning: &'static str,
    /// Its kind ([`Kind`]).
    pub kind: Kind,
    /// Whether every file has it (else only where the meaning says).
    pub always: bool,
}

const fn f(path: &'static str, kind: Kind, meaning: &'static str) -> ResultField {
    ResultField {
        path,
        meaning,
        kind,
        always: true,
    }
}

const fn sometimes(path: &'static str, kind: Kind, meaning: &'static str) -> ResultField {
    ResultField {
        path,
        meaning,
        kind,
        always: false,
    }
}

use Kind::*;

/// The fields of a solution (the best at the top of a `solve` result, and each half of a
/// `compare` result), without the file's own fields.
const SOLUTION: &[ResultField] = &[
    f("problem", Text, "AP (unknown initial condition, worst case) or P1 (known initial condition)"),
    f("start", Text, "the label of the start the best run began from"),
    f("guidance", Guidance, "p(t): K rows of m values (m rows of [x, y] pairs on the square), one row per guidance interval"),
    f("trajectory", Position, "ξ(t) at the K + 1 interval boundaries: K + 1 rows of m positions (of [x, y] on the square)"),
    f("cost", Structure, "the cost J = PDE part + mobility part"),
    f("cost.total", Cost, "J (absolute): V(AP) for AP, V(P1) for P1"),
    f("cost.pde", Cost, "the PDE part: a_IC² λ_max(S_N(0)) for AP, Z0ᵀ S_N(0) Z0 for P1 (absolute)"),
    f("cost.mobility", Cost, "J_m, the quadratic cost of moving the actuators (absolute)"),
    f("lambda_max", Cost, "λ_max(S_N(0)), the largest eigenvalue (absolute; per unit a_IC²)"),
    f("eigen_gap", Cost, "λ_1 − λ_2 of S_N(0) (absolute)"),
    f("worst_case_ic", Modes, "AP's worst-case initial condition a_IC·v, v the unit top eigenvector of S_N(0) (N mode coefficients; for P1 the worst case of its own S_N(0))"),
    f("worst_case_profile", Profile, "worst_case_ic as values of z0 at x = 0, 0.01, …, 1 (on the square a 21 × 21 grid, rows of y)"),
    f("iterations", Count, "L-BFGS (and crossing-step) iterations of the best run"),
    f("evaluations", Count, "evaluations of the cost and its gradient by the best run (an adjoint sweep counts as one)"),
    f("termination", Text, "why the best run stopped: cost_change, gradient, max_iterations, line_search or crossing"),
    f("smoothed", Flag, "whether the smoothing continuation gave the end point (λ_max's top eigenvalues met)"),
    f("crossing", Flag, "whether the crossing step (SQP on the multiplicity) gave the end point"),
    sometimes("image_of", Text, "the start whose run this is the mirror image of (a symmetry of the scenario)"),
    sometimes("certificate", Structure, "AP only: the certificate of optimality at the end point"),
    sometimes("certificate.multiplicity", Count, "r, the eigenvalues of S_N(0) within 1e-4 (relative) of λ_max"),
    sometimes("certificate.values", Cost, "those r eigenvalues, largest first (absolute)"),
    sometimes("certificate.spread", Cost, "λ_1 − λ_r (absolute)"),
    sometimes("certificate.dual", Relative, "the dual matrix Y: r rows of r values, symmetric, positive semidefinite, trace 1"),
    sometimes("certificate.stationarity", Gradient, "‖∇J_m + a_IC² Σ Y_ij ∇(u_iᵀ S_N(0) u_j)‖, the smallest subgradient over the top eigenspace (absolute)"),
    sometimes("certificate.scale", Gradient, "the scale stationarity is measured against: for r ≥ 2 the gradient's norm with the first eigenvector alone, for r = 1 the larger of ‖∇J_m‖ and a_IC²‖∇λ_1‖ (absolute)"),
    sometimes("certificate.relative", Relative, "stationarity / scale"),
    sometimes("certificate.converged", Flag, "relative ≤ 1e-6: the end point is certified a stationary point"),
    sometimes("certificate.gradient_norm_first_vector", Gradient, "the gradient's norm with the first eigenvector alone, what a smooth method sees (absolute)"),
    sometimes("certificate.worst_case", Text, "which unit vector of the top eigenspace worst_case_ic is"),
    f("minima", Structure, "each distinct minimum the multistart found, lowest first"),
    f("minima[].start", Text, "the first start (in start order) that ended at this minimum"),
    f("minima[].cost", Structure, "its cost, as cost"),
    f("minima[].cost.total", Cost, "its J (absolute)"),
    f("minima[].cost.pde", Cost, "its PDE part (absolute)"),
    f("minima[].cost.mobility", Cost, "its mobility part (absolute)"),
    f("minima[].lambda_max", Cost, "its λ_max (absolute)"),
    f("minima[].eigen_gap", Cost, "its λ_1 − λ_2 (absolute)"),
    f("minima[].iterations", Count, "the iterations of the run that found it"),
    f("minima[].termination", Text, "why that run stopped"),
    f("minima[].final_position", Position, "ξ(t_f), m positions (of [x, y] on the square)"),
    f("minima[].starts_with_equal_cost", Text, "every start whose run ended at this minimum's cost (within 1e-9 relative)"),
    sometimes("minima[].image_of", Text, "as image_of, for the run that found it"),
    f("runs", Structure, "every start's run, in start order"),
    f("runs[].start", Text, "the start's label"),
    f("runs[].cost", Cost, "the cost the run ended at (absolute)"),
    f("runs[].iterations", Count, "its iterations"),
    sometimes("runs[].image_of", Text, "the start this run is the mirror image of (not run, mapped)"),
];

/// The `provenance` of a file ([`super::result::provenance`]).
const PROVENANCE: &[ResultField] = &[
    f("provenance", Structure, "where the result came from"),
    f("provenance.software", Text, "diffusion-guidance"),
    f("provenance.version", Text, "the crate's version (Cargo.toml)"),
    f("provenance.commit", Text, "the git commit built from, \"-dirty\" with uncommitted changes; null outside git"),
    f("provenance.build", Text, "native or wasm"),
    f("provenance.time_scheme", Text, "the Riccati sweep's time scheme: splitting or rk4 (the paper's model), dense splitting or dense rk4 (flow, square)"),
    f("provenance.steps_per_interval", Count, "time steps per guidance interval, chosen by the time plan"),
    f("provenance.modes", Count, "the scenario's modes: N in 1D, n per axis on the square"),
    f("provenance.modes_in_all", Count, "N, the modes in all (n² on the square)"),
    f("provenance.tolerances", Structure, "the tolerances the solve was held to"),
    f("provenance.tolerances.cost_change", Relative, "a run stops when its cost changes by at most this·(1 + |cost|)…"),
    f("provenance.tolerances.cost_change_iterations", Count, "…this many iterations in a row"),
    f("provenance.tolerances.gradient_norm", Gradient, "a run stops when its gradient's norm is at most this (absolute)"),
    f("provenance.tolerances.max_iterations", Count, "a run's iteration cap"),
    f("provenance.tolerances.certificate_stationarity", Relative, "the certificate says converged at relative stationarity at most this"),
    f("provenance.tolerances.time_error", Relative, "the time plan's target for the time error of the cost"),
    f("provenance.tolerances.eigen_gap", Relative, "the relative eigen-gap below which λ_max's top eigenvalues count as met"),
    f("provenance.crossing_step", Flag, "whether the crossing step finishes runs at a crossing (else the smoothing continuation)"),
    f("provenance.polish", Flag, "whether runs that stop short of the certificate are polished"),
    f("provenance.symmetry", Flag, "whether mirror-image starts are mapped instead of run"),
    f("provenance.seconds", Seconds, "the solve's wall time"),
];

/// The fields of a `solve` result file (`solve --out`, the page's export) beyond a solution's.
const SOLVE_FILE: &[ResultField] = &[
    f(
        "scenario",
        Structure,
        "the scenario solved, complete (every default written out): the scenario schema's fields",
    ),
    f("seconds", Seconds, "the solve's wall time"),
    sometimes(
        "error_estimate",
        Structure,
        "the CLI's: the cost's discretisation error bars",
    ),
    sometimes(
        "error_estimate.cost",
        Cost,
        "the cost they are for (absolute)",
    ),
    sometimes(
        "error_estimate.time",
        Cost,
        "the time step's error: 16/15 of the change when the steps are halved (absolute)",
    ),
    sometimes(
        "error_estimate.modes",
        Cost,
        "the change when the modes are doubled (absolute; null at the most modes)",
    ),
    sometimes(
        "error_estimate.refined_modes",
        Count,
        "the modes that comparison used (per axis on the square)",
    ),
];

/// The fields of a `compare` result file (`compare --out`).
const COMPARE_FILE: &[ResultField] = &[
    f("scenario", Structure, "the scenario, complete"),
    f("ap", Structure, "AP's result: a solution's fields and its scenario"),
    f("p1", Structure, "P1's result at AP's worst case: a solution's fields and its scenario, whose initial_condition is AP's worst_case_ic"),
    f("v_ap", Cost, "V(AP), AP's best cost (absolute)"),
    f("v_p1", Cost, "V(P1) at AP's worst-case initial condition (absolute): at the worst case of AP's best, which among runs whose costs tie within 1e-10 relative (optimize::COST_TIE) is the first start's"),
    f("gap", Cost, "V(AP) − V(P1) (absolute; ≥ 0 by the max-min inequality)"),
    f("relative_gap", Relative, "gap / V(AP)"),
    f("seconds", Seconds, "the comparison's wall time"),
];

/// The columns of a sweep's CSV (`sweep`, the page's sweep export).
const SWEEP_ROW: &[ResultField] = &[
    f(
        "xi0",
        Position,
        "the actuator's start (its x on the square)",
    ),
    sometimes("yi0", Position, "on the square: the start's y"),
    f(
        "aic2",
        Cost,
        "a_IC², the squared norm of the unknown initial condition (the scenario's ic_norm_squared)",
    ),
    f("v_ap", Cost, "V(AP) at the point (absolute)"),
    f(
        "v_p1",
        Cost,
        "V(P1) at AP's worst case at the point (absolute)",
    ),
    f(
        "v_stationary",
        Cost,
        "the AP cost of parking at the start, p ≡ 0 (absolute)",
    ),
    f("iterations", Count, "the iterations of AP's best run"),
    f(
        "seconds",
        Seconds,
        "the point's wall time (to the millisecond)",
    ),
];

/// The provenance file beside a sweep's CSV (`sweep --out F.csv` writes `F.provenance.json`,
/// [`super::result::sweep_provenance`]), with [`PROVENANCE`] after these.
const SWEEP_FILE: &[ResultField] = &[
    f("scenario", Structure, "the base scenario, complete, before each point's values are set"),
    f("axes", Structure, "the axes swept, in the CSV's order (the first outermost for --grid; a_IC² outermost for ξ0 and a_IC²)"),
    f("axes[].path", Text, "the field swept: xi0, yi0 and aic2, or a --grid path"),
    f("axes[].values", Structure, "its values, in order"),
    f("columns", Text, "the CSV's header, column by column"),
    f("rows", Count, "the CSV's rows (points)"),
];

/// A kind and what it means.
#[derive(Debug, Clone, Serialize)]
pub struct KindMeaning {
    /// The kind.
    pub kind: Kind,
    /// What it means.
    pub meaning: &'static str,
}

/// The schema of the result files, as `diffusion-guidance schema --results` prints it.
#[derive(Debug, Clone, Serialize)]
pub struct ResultSchema {
    /// What the kinds mean.
    pub kinds: Vec<KindMeaning>,
    /// A `solve` result: a solution's fields, the file's and its provenance.
    pub solve: Vec<ResultField>,
    /// A `compare` result: its own fields, the provenance, and in `ap` and `p1` a solution's
    /// fields (with their scenarios).
    pub compare: Vec<ResultField>,
    /// The fields of `ap` and `p1` in a `compare` result.
    pub compare_halves: Vec<ResultField>,
    /// The provenance file beside a sweep's CSV (`F.provenance.json` for `F.csv`).
    pub sweep_file: Vec<ResultField>,
    /// A sweep's CSV columns; a sweep over fields (`sweep --grid`) has a column per grid,
    /// headed by its path, in place of xi0, yi0 and aic2.
    pub sweep_row: Vec<ResultField>,
}

/// The schema of the result files.
pub fn result_schema() -> ResultSchema {
    let halves: Vec<ResultField> = SOLUTION
        .iter()
        .cloned()
        .chain(std::iter::once(f(
            "scenario",
            Structure,
            "the scenario of this half, complete",
        )))
        .collect();
    ResultSchema {
        kinds: vec![
            KindMeaning {
                kind: Cost,
                meaning:
                    "a cost, a part of one or a difference of costs: absolute, in the cost's units",
            },
            KindMeaning {
                kind: Relative,
                meaning: "a ratio without unit",
            },
            KindMeaning {
                kind: Count,
                meaning: "a whole number of things",
            },
            KindMeaning {
                kind: Flag,
                meaning: "true or false",
            },
            KindMeaning {
                kind: Text,
                meaning: "words, or a list of words",
            },
            KindMeaning {
                kind: Position,
                meaning: "a position on [0, 1] (per axis on the square)",
            },
            KindMeaning {
                kind: Guidance,
                meaning: "guidance p(t) per interval: ξ' = αξ + βp",
            },
            KindMeaning {
                kind: Modes,
                meaning: "coefficients of the sine modes",
            },
            KindMeaning {
                kind: Profile,
                meaning: "values of z on a grid",
            },
            KindMeaning {
                kind: Seconds,
                meaning: "wall time in seconds",
            },
            KindMeaning {
                kind: Gradient,
                meaning: "a gradient's norm: cost per unit of guidance, absolute",
            },
            KindMeaning {
                kind: Structure,
                meaning: "an object or list, described by the fields under it",
            },
        ],
        solve: SOLUTION
            .iter()
            .chain(SOLVE_FILE)
            .chain(PROVENANCE)
            .cloned()
            .collect(),
        compare: COMPARE_FILE.iter().chain(PROVENANCE).cloned().collect(),
        compare_halves: halves,
        sweep_file: SWEEP_FILE.iter().chain(PROVENANCE).cloned().collect(),
        sweep_row: SWEEP_ROW.to_vec(),
    }
}
