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
//! | `modes` N | 1 ..= [`MAX_MODES`] |
//! | `intervals` K | 1 ..= [`MAX_INTERVALS`] |
//! | `actuators` m | 1 ..= [`MAX_ACTUATORS`] |
//! | `initial_condition.samples` | 2 ..= [`MAX_SAMPLES`] |
//! | Riccati work N²·(time steps) | ≤ [`crate::riccati::MAX_TAPE_ENTRIES`], checked by [`crate::validate`] |

use serde::Serialize;

use crate::error::{Error, Result};
use crate::field::{field, Field, Range};

/// The format version this library reads and writes.
pub const FORMAT_VERSION: u32 = 1;
/// Largest scenario text accepted, in bytes.
pub const MAX_SCENARIO_BYTES: usize = 1 << 20;
/// Largest number of sine modes N.
pub const MAX_MODES: usize = 64;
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
}

/// A complete scenario, defaults filled in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scenario {
    /// Format version, [`FORMAT_VERSION`].
    pub version: u32,
    /// Number of sine modes N.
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
    /// The known initial condition for P1, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_condition: Option<InitialCondition>,
}

impl Default for Scenario {
    /// The paper's numerical example: every field at its default in
    /// [`top_fields`], one default actuator, no initial condition.
    fn default() -> Self {
        let mut s = Scenario {
            version: FORMAT_VERSION,
            modes: 0,
            diffusivity: 0.0,
            horizon: 0.0,
            intervals: 0,
            state_weight: 0.0,
            terminal_weight: 0.0,
            ic_norm_squared: 0.0,
            actuators: vec![Actuator::default()],
            initial_condition: None,
        };
        for f in top_fields() {
            f.set(&mut s, f.default);
        }
        s
    }
}

/// The scenario's numeric fields, in the editor's order.
pub fn top_fields() -> &'static [Field<Scenario>] {
    static TABLE: std::sync::OnceLock<Vec<Field<Scenario>>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        vec![
            field!(Scenario, modes as usize, "N", "sine modes (Galerkin)", "", 14,
                Range::count(1, crate::scenario::MAX_MODES), 1.0,
                "Number of sine modes φₙ(x) = √2 sin(nπx) in the Galerkin model: Z(t) holds their N coefficients, and the Riccati matrix is N × N."),
            field!(Scenario, intervals as usize, "K", "guidance intervals", "", 100,
                Range::count(1, crate::scenario::MAX_INTERVALS), 10.0,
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
        ]
    })
}

/// An actuator's numeric fields (`actuators[i].<key>`), in the editor's order.
pub fn actuator_fields() -> &'static [Field<Actuator>] {
    static TABLE: std::sync::OnceLock<Vec<Field<Actuator>>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        #[allow(unused_mut)]
        let mut table = vec![
            field!(Actuator, start, "ξ_0", "start position", "length", 0.5,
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
            field!(Actuator, target, "ξ_f", "terminal target", "length", 0.5,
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
        detail: "A known z₀ as values on a uniform grid of [0, 1], endpoints included (at least 2), projected onto the modes.",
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
    /// sweep's size is the solver's: [`crate::riccati::check_size`], which [`crate::validate`]
    /// adds to parsing.
    pub fn validate(&self) -> Result<()> {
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

    /// The scenario as JSON, every field written out.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }

    /// The initial condition's N mode coefficients, if one is given.
    pub fn initial_coefficients(&self) -> Option<Vec<f64>> {
        self.initial_condition.as_ref().map(|ic| match ic {
            InitialCondition::Coefficients(c) => c.clone(),
            InitialCondition::Samples(s) => crate::galerkin::project_samples(s, self.modes),
        })
    }
}
