//! The scenario format: the public contract shared by files, the CLI and share links.
//!
//! A scenario is a JSON object whose fields are all optional; the defaults are the paper's
//! numerical example (Section IV-A), so `{}` is that example. Parsing is done by hand from a
//! [`serde_json::Value`] so that every error names the offending field with its full path
//! (`actuators[1].half_width`) and the allowed range.
//!
//! # Bounds
//! Sizes are bounded so that no scenario can freeze a browser tab or exhaust memory:
//!
//! | quantity | bound |
//! |---|---|
//! | scenario text | [`MAX_SCENARIO_BYTES`] bytes |
//! | `modes` n (per axis) | 1 ..= [`MAX_MODES`] in 1D, 1 ..= [`MAX_MODES_2D`] in 2D (N = n^d) |
//! | `intervals` K | 1 ..= [`MAX_INTERVALS`] |
//! | `actuators` m | 1 ..= [`MAX_ACTUATORS`] |
//! | `initial_condition.samples` | 2 ..= [`MAX_SAMPLES`] |
//! | Riccati work N²·(time steps) | ≤ [`crate::sweep::plan::MAX_TAPE_ENTRIES`], checked by [`crate::validate`] |
//! | 2D / advection: N²·(time steps) and, on the dense path, N³·(time steps) | ≤ [`crate::sweep::plan::MAX_TAPE_ENTRIES`] and ≤ [`crate::sweep::plan::MAX_DENSE_WORK`] ([`crate::sweep::plan::check_size`]) |
//! | 2D `initial_condition.samples` | rows and columns 2 ..=, at most [`MAX_SAMPLES`] values in all |
//!
//! # Advection and the 2D domain
//! `dimension` (1 or 2), `advection` (v, or [v_x, v_y] in 2D) and the per-axis actuator fields
//! `start` and `target` ([x, y] in 2D) follow `../shared/design/advection-2d.md`. A field
//! written for the other dimension (a list in 1D, a number in 2D, a 2D sample grid in 1D) is
//! refused naming the field. A 1D scenario with no advection is written exactly as before
//! (no `dimension`, no `advection` key).

use serde::Serialize;

use crate::error::{Error, Result};
use crate::format::field::{field, Field, Range};

/// The format version this library reads and writes.
pub const FORMAT_VERSION: u32 = 1;
/// Largest scenario text accepted, in bytes.
pub const MAX_SCENARIO_BYTES: usize = 1 << 20;
/// Largest result file read, in bytes (a result holds its scenario, guidance, trajectory and
/// minima, so it may be larger than [`crate::format::scenario::MAX_SCENARIO_BYTES`]).
pub const MAX_RESULT_BYTES: usize = 8 << 20;
/// Largest number of x points of a closed loop's field output.
pub const MAX_GRID_POINTS: usize = 1001;
/// Largest number of points per axis of a closed loop's 2D field output.
pub const MAX_GRID_POINTS_2D: usize = 101;
/// Largest number of sine modes N.
pub const MAX_MODES: usize = 64;
/// Largest number of sine modes per axis n in 2D (N = n² ≤ 256).
pub const MAX_MODES_2D: usize = 16;
/// Largest |advection velocity| per axis.
pub const MAX_ADVECTION: f64 = 100.0;
/// Largest number of guidance intervals K.
pub const MAX_INTERVALS: usize = 1000;
/// Largest number of actuators m.
pub const MAX_ACTUATORS: usize = 8;
/// Largest number of initial-condition samples.
pub const MAX_SAMPLES: usize = 10_001;

/// One mobile actuator: its motion ξ' = αξ + βp, its footprint and its costs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Actuator {
    /// Initial position ξ0.
    pub start: f64,
    /// Input gain b.
    pub gain: f64,
    /// Control weight R_ii.
    pub control_weight: f64,
    /// Drift α in ξ' = αξ + βp.
    pub drift: f64,
    /// Steering gain β in ξ' = αξ + βp.
    pub steering: f64,
    /// Guidance weight γ in the mobility cost ∫ γ p² dt.
    pub guidance_weight: f64,
    /// Position weight q in the mobility cost ∫ q ξ² dt.
    pub position_weight: f64,
    /// Terminal position weight q_f in q_f (ξ(t_f) − ξ_f)².
    pub terminal_position_weight: f64,
    /// Terminal target ξ_f.
    pub target: f64,
    /// Half width of the rectangular footprint; its height is 1/(2·half_width).
    pub half_width: f64,
    /// A field that only the field table reads (the `probe-field` feature, for the tests
    /// that show a new field reaching the page with no other change).
    #[cfg(feature = "probe-field")]
    pub probe: f64,
}

impl Default for Actuator {
    /// The paper's actuator: every field at its default in [`actuator_fields`].
    fn default() -> Self {
        let mut a = Actuator {
            start: 0.0,
            gain: 0.0,
            control_weight: 0.0,
            drift: 0.0,
            steering: 0.0,
            guidance_weight: 0.0,
            position_weight: 0.0,
            terminal_position_weight: 0.0,
            target: 0.0,
            half_width: 0.0,
            #[cfg(feature = "probe-field")]
            probe: 0.0,
        };
        for f in actuator_fields() {
            f.set(&mut a, f.default);
        }
        a
    }
}

/// A known initial condition z0 (problem P1).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialCondition {
    /// The N sine-mode coefficients ⟨z0, φ_n⟩, φ_n(x) = √2 sin(nπx).
    Coefficients(Vec<f64>),
    /// Values on a uniform grid of [0, 1], endpoints included; projected onto the modes.
    Samples(Vec<f64>),
    /// 2D: rows of values on a uniform grid of [0, 1]² (first row y = 0, first column
    /// x = 0), written as `samples`; projected onto the modes.
    #[serde(rename = "samples")]
    Grid(Vec<Vec<f64>>),
}

/// A complete scenario, defaults filled in.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Format version, [`FORMAT_VERSION`].
    pub version: u32,
    /// Space dimension d, 1 or 2.
    pub dimension: usize,
    /// Advection velocity v (1D), v_x (2D).
    pub advection: f64,
    /// v_y (2D only).
    pub advection_y: f64,
    /// Number of sine modes per axis n (N = n^d in all).
    pub modes: usize,
    /// Diffusivity a.
    pub diffusivity: f64,
    /// Horizon t_f.
    pub horizon: f64,
    /// Number K of equal intervals on which the guidance is constant.
    pub intervals: usize,
    /// Q = w·I.
    pub state_weight: f64,
    /// Q_f = w·I.
    pub terminal_weight: f64,
    /// a_IC², the squared norm of the unknown initial condition.
    pub ic_norm_squared: f64,
    /// The actuators.
    pub actuators: Vec<Actuator>,
    /// 2D only (empty in 1D): actuator i's y twin, whose per-axis fields (`start`, `target`)
    /// are the y components of actuator i's (its other fields are not read).
    pub actuators_y: Vec<Actuator>,
    /// The known initial condition for P1, if any.
    pub initial_condition: Option<InitialCondition>,
}

impl Default for Scenario {
    /// The paper's numerical example: every field at its default in
    /// [`top_fields`], one default actuator, no initial condition.
    fn default() -> Self {
        let mut s = Scenario {
            version: FORMAT_VERSION,
            dimension: 0,
            advection: 0.0,
            advection_y: 0.0,
            modes: 0,
            diffusivity: 0.0,
            horizon: 0.0,
            intervals: 0,
            state_weight: 0.0,
            terminal_weight: 0.0,
            ic_norm_squared: 0.0,
            actuators: vec![Actuator::default()],
            actuators_y: Vec::new(),
            initial_condition: None,
        };
        for f in top_fields() {
            f.set(&mut s, f.default);
            f.set_y(&mut s, f.default);
        }
        s
    }
}

impl Serialize for Scenario {
    /// Every field, in the struct's order; `dimension` only in 2D and `advection` only when
    /// in 2D or non-zero, so that a 1D scenario of before is written byte for byte as before.
    fn serialize<S: serde::Serializer>(&self, ser: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let two = self.dimension == 2;
        let mut st = ser.serialize_struct("Scenario", 13)?;
        st.serialize_field("version", &self.version)?;
        if two {
            st.serialize_field("dimension", &self.dimension)?;
        }
        st.serialize_field("modes", &self.modes)?;
        st.serialize_field("diffusivity", &self.diffusivity)?;
        if two {
            st.serialize_field("advection", &[self.advection, self.advection_y])?;
        } else if self.advection != 0.0 {
            st.serialize_field("advection", &self.advection)?;
        }
        st.serialize_field("horizon", &self.horizon)?;
        st.serialize_field("intervals", &self.intervals)?;
        st.serialize_field("state_weight", &self.state_weight)?;
        st.serialize_field("terminal_weight", &self.terminal_weight)?;
        st.serialize_field("ic_norm_squared", &self.ic_norm_squared)?;
        if two {
            let acts: Vec<serde_json::Value> = self
                .actuators
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    let mut v = serde_json::to_value(a).expect("an actuator serialises");
                    let y = self.actuators_y.get(i).unwrap_or(a);
                    for f in actuator_fields().iter().filter(|f| f.per_axis) {
                        v[f.key] = serde_json::json!([f.get(a), f.get(y)]);
                    }
                    v
                })
                .collect();
            st.serialize_field("actuators", &acts)?;
        } else {
            st.serialize_field("actuators", &self.actuators)?;
        }
        if let Some(ic) = &self.initial_condition {
            st.serialize_field("initial_condition", ic)?;
        } else {
            st.skip_field("initial_condition")?;
        }
        st.end()
    }
}

/// The scenario's numeric fields, in the editor's order.
pub fn top_fields() -> &'static [Field<Scenario>] {
    static TABLE: std::sync::OnceLock<Vec<Field<Scenario>>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        vec![
            field!(Scenario, modes as usize, "N", "sine modes (Galerkin)", "", 14,
                Range::count(1, crate::format::scenario::MAX_MODES), 1.0,
                "Number of sine modes φₙ(x) = √2 sin(nπx) in the Galerkin model: Z(t) holds their N coefficients, and the Riccati matrix is N × N."),
            field!(Scenario, intervals as usize, "K", "guidance intervals", "", 100,
                Range::count(1, crate::format::scenario::MAX_INTERVALS), 10.0,
                "The guidance p(t) is constant on each of K equal intervals of the horizon (the paper’s basis ψₙ); the optimiser’s unknowns are these K·m values."),
            field!(Scenario, diffusivity, "a", "diffusivity", "length²/time", 0.01,
                Range::left_open(0.0, 1.0), 0.001,
                "Diffusion coefficient: left alone, mode n decays like e^(−a n²π² t)."),
            field!(Scenario, horizon, "t_f", "horizon (final time)", "time", 1.0,
                Range::left_open(0.0, 100.0), 0.1,
                "Final time: the costs are integrals from t = 0 to this time."),
            field!(Scenario, state_weight, "Q", "state weight (times I)", "1/time", 1.0,
                Range::closed(0.0, 1e6), 0.1,
                "Running state cost ∫⟨Z, QZ⟩ dt, with Q this number times the identity (the paper’s kernel χ(x, y))."),
            field!(Scenario, terminal_weight, "Q_f", "terminal state weight (times I)", "", 1.0,
                Range::closed(0.0, 1e6), 0.1,
                "Terminal state cost: the same form at the final time, with this number times the identity."),
            field!(Scenario, ic_norm_squared, "a_IC^2", "squared norm of the unknown z₀", "", 1.0,
                Range::left_open(0.0, 1e6), 1.0,
                "Squared norm ‖z₀‖² of the unknown initial condition: AP’s PDE cost is this times the largest eigenvalue of the Riccati matrix at t = 0."),
            field!(Scenario, dimension as usize, "d", "space dimension", "", 1,
                Range::count(1, 2), 1.0,
                "1: the interval [0, 1]; 2: the square [0, 1]² with the modes φ_jk = 2 sin(jπx) sin(kπy), j, k = 1..n (N = n² coefficients; `modes` is n)."),
            field!(Scenario, advection / advection_y, "v", "advection velocity", "length/time", 0.0,
                Range::closed(-MAX_ADVECTION, MAX_ADVECTION), 0.1,
                "The flow in ∂z/∂t = aΔz − v·∇z + …: a number in 1D, [v_x, v_y] in 2D (0 = pure diffusion, the paper’s case)."),
        ]
    })
}

/// An actuator's numeric fields (`actuators[i].<key>`), in the editor's order.
pub fn actuator_fields() -> &'static [Field<Actuator>] {
    static TABLE: std::sync::OnceLock<Vec<Field<Actuator>>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        #[allow(unused_mut)]
        let mut table = vec![
            field!(Actuator, start per_axis, "ξ_0", "start position", "length", 0.5,
                Range::closed(-1.0, 2.0), 0.01,
                "Where the actuator is at t = 0 (the domain is [0, 1]; outside it the actuator does not act)."),
            field!(Actuator, half_width, "w", "footprint half width (height 1/2w)", "length", 1.0 / 200.0,
                Range::closed(1e-4, 0.5), 0.001,
                "The footprint Kᵢ is 1/(2w) within w of ξᵢ and 0 elsewhere (the paper: w = 1/200, height 100)."),
            field!(Actuator, gain, "b", "input gain", "", 1.0,
                Range::closed(-1e3, 1e3), 0.1,
                "Input gain bᵢ of the control uᵢ(t) in the PDE."),
            field!(Actuator, control_weight, "R", "control weight", "", 0.1,
                Range::closed(1e-6, 1e6), 0.01,
                "Weight of uᵢ² in the LQ cost ∫uᵀRu dt (R diagonal): a larger R makes actuating dearer."),
            field!(Actuator, drift, "α", "drift in ξ′ = αξ + βp", "1/time", 0.0,
                Range::closed(-MAX_DRIFT_HORIZON, MAX_DRIFT_HORIZON), 0.1,
                "Drift of the motion ξ′ = αξ + βp (0 in the paper); |α|·t_f is at most 50."),
            field!(Actuator, steering, "β", "steering gain in ξ′ = αξ + βp", "length/time", 1.0,
                Range::closed(-1e3, 1e3), 0.1,
                "Steering gain: the speed a unit of guidance p gives the actuator."),
            field!(Actuator, guidance_weight, "γ", "guidance weight, ∫γp² dt", "", 0.1,
                Range::closed(1e-6, 1e6), 0.01,
                "Cost of moving, ∫γp² dt in the mobility cost."),
            field!(Actuator, position_weight, "q", "position weight, ∫qξ² dt", "", 0.0,
                Range::closed(0.0, 1e6), 0.1,
                "Cost of being away from x = 0, ∫qξ² dt in the mobility cost (0 in the paper)."),
            field!(Actuator, terminal_position_weight, "q_f", "terminal position weight", "", 0.0,
                Range::closed(0.0, 1e6), 0.1,
                "Cost of ending away from the target: the weight of the squared distance between the final position and the target (0 in the paper)."),
            field!(Actuator, target per_axis, "ξ_f", "terminal target", "length", 0.5,
                Range::closed(0.0, 1.0), 0.01,
                "The position the terminal term of the mobility cost pulls the actuator to."),
        ];
        #[cfg(feature = "probe-field")]
        table.push(field!(Actuator, probe, "π_p", "probe (test field)", "", 0.25,
            Range::closed(0.0, 1.0), 0.05,
            "A field that only the table and the struct define, to show that the page needs no change for a new field."));
        table
    })
}

/// A way of giving the known initial condition (`initial_condition.<key>`, problem P1).
#[derive(Debug, Clone, Serialize)]
pub struct IcField {
    /// The JSON key.
    pub key: &'static str,
    /// The symbol.
    pub symbol: &'static str,
    /// The About panel's sentence.
    pub detail: &'static str,
}

/// The two ways of giving a known initial condition (the keys of `initial_condition`).
pub const IC_KINDS: &[IcField] = &[
    IcField {
        key: "coefficients",
        symbol: "Z_0",
        detail: "A known z₀ as its N mode coefficients ⟨z₀, φₙ⟩.",
    },
    IcField {
        key: "samples",
        symbol: "z_0",
        detail: "A known z₀ as values on a uniform grid of [0, 1], endpoints included (at least 2), projected onto the modes; in 2D a list of rows [[row y = 0], …] of equal length on a uniform grid of [0, 1]² (first column x = 0).",
    },
];

/// The keys of a scenario object: `version`, the numeric fields of
/// [`top_fields`], `actuators` and `initial_condition`.
pub fn top_keys() -> Vec<&'static str> {
    let mut keys = vec!["version"];
    keys.extend(top_fields().iter().map(|f| f.key));
    keys.extend(["actuators", "initial_condition"]);
    keys
}
/// The keys of an actuator object (`actuators[i]`): [`actuator_fields`].
pub fn actuator_keys() -> Vec<&'static str> {
    actuator_fields().iter().map(|f| f.key).collect()
}

/// Largest |drift|·horizon, so that e^{α t_f} stays far from overflow.
pub const MAX_DRIFT_HORIZON: f64 = 50.0;

impl Scenario {
    /// Checks the constraints that involve several fields (and, for scenarios built in code,
    /// the single-field ranges that the parser enforces are assumed). The bound on the Riccati
    /// sweep's size is the solver's: [`crate::sweep::plan::check_size`], which [`crate::validate`]
    /// adds to parsing.
    pub fn validate(&self) -> Result<()> {
        if self.dimension == 2 && self.modes > MAX_MODES_2D {
            return Err(Error::invalid(
                "modes",
                format!("got {} with dimension 2", self.modes),
                format!("a whole number in [1, {MAX_MODES_2D}] when dimension is 2 (N = modes²)"),
            ));
        }
        if !(1..=2).contains(&self.dimension) {
            return Err(Error::invalid(
                "dimension",
                format!("got {}", self.dimension),
                "1 or 2",
            ));
        }
        if self.dimension == 2 && self.actuators_y.len() != self.m() {
            return Err(Error::invalid(
                "actuators",
                format!(
                    "got {} actuators and {} y components",
                    self.m(),
                    self.actuators_y.len()
                ),
                "one [x, y] start and target per actuator in 2D",
            ));
        }
        if !self.advection.is_finite() || !self.advection_y.is_finite() {
            return Err(Error::invalid(
                "advection",
                "got a value that is not finite",
                format!("finite numbers in [-{MAX_ADVECTION}, {MAX_ADVECTION}]"),
            ));
        }
        for (i, a) in self.actuators.iter().enumerate() {
            if a.drift.abs() * self.horizon > MAX_DRIFT_HORIZON {
                return Err(Error::invalid(
                    format!("actuators[{i}].drift"),
                    format!("|drift| × horizon = {}", a.drift.abs() * self.horizon),
                    format!("|drift| × horizon ≤ {MAX_DRIFT_HORIZON}"),
                ));
            }
        }
        Ok(())
    }

    /// Number of actuators m.
    pub fn m(&self) -> usize {
        self.actuators.len()
    }

    /// Number of Galerkin coefficients N = n^d (`modes` is n, the count per axis).
    pub fn n_modes(&self) -> usize {
        self.modes.pow(self.dimension as u32)
    }

    /// Width of a guidance row, m·d (actuator-major: p_1x, p_1y, p_2x, …).
    pub fn width(&self) -> usize {
        self.m() * self.dimension
    }

    /// Whether the scenario leaves the paper's model: 2D or advection. Such a scenario is
    /// solved by [`crate::sweep::dense`]; the paper's (1D, v = 0) by [`crate::sweep::paper`] as before.
    pub fn is_extended(&self) -> bool {
        self.dimension != 1 || self.advection != 0.0 || self.advection_y != 0.0
    }

    /// The actuator motion as m·d independent 1D axes (actuator-major; the same α, β, q, γ,
    /// q_f on each axis, start and target per axis): the scenario whose actuators are these
    /// axes, for [`crate::model::motion::Motion`]. The 1D scenario itself in 1D.
    pub fn axis_scenario(&self) -> Scenario {
        if self.dimension == 1 {
            return self.clone();
        }
        let mut s = self.clone();
        s.dimension = 1;
        s.actuators_y.clear();
        s.actuators = (0..self.m())
            .flat_map(|i| [self.actuators[i].clone(), self.y_axis_of(i)])
            .collect();
        s
    }

    /// Actuator i with the y components in place of its per-axis fields (2D; actuator i
    /// itself in 1D).
    pub fn y_axis_of(&self, i: usize) -> Actuator {
        let mut y = self.actuators[i].clone();
        if let Some(twin) = self.actuators_y.get(i) {
            for f in actuator_fields().iter().filter(|f| f.per_axis) {
                f.set(&mut y, f.get(twin));
            }
        }
        y
    }

    /// Actuator i's start as d numbers.
    pub fn start_of(&self, i: usize) -> Vec<f64> {
        if self.dimension == 2 {
            vec![self.actuators[i].start, self.y_axis_of(i).start]
        } else {
            vec![self.actuators[i].start]
        }
    }

    /// Sets actuator i's start from d numbers (creating the y twins of a 2D scenario built
    /// in code if they are missing).
    pub fn set_start(&mut self, i: usize, start: &[f64]) {
        self.actuators[i].start = start[0];
        if self.dimension == 2 {
            if self.actuators_y.len() != self.m() {
                self.actuators_y = self.actuators.clone();
            }
            self.actuators_y[i].start = start[1];
        }
    }

    /// The scenario as JSON, every field written out.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }

    /// The initial condition's N mode coefficients, if one is given.
    pub fn initial_coefficients(&self) -> Option<Vec<f64>> {
        self.initial_condition.as_ref().map(|ic| match ic {
            InitialCondition::Coefficients(c) => c.clone(),
            InitialCondition::Samples(s) => {
                crate::format::projection::project_samples(s, self.modes)
            }
            InitialCondition::Grid(rows) => {
                crate::format::projection::project_grid(rows, self.modes)
            }
        })
    }
}
