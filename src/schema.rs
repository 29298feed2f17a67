//! The scenario format's fields, written once: for each numeric field its key, symbol, meaning,
//! unit, default and allowed range. The parser ([`crate::scenario`]) reads and checks every
//! field through this table, [`Scenario::default`] is its defaults, and [`schema`] hands the
//! same table to the page (the wasm binding's `scenarioSchema`), whose editor inputs, labels,
//! placeholders, About table, share-link diff and sweep checks are built from it.
//!
//! A field added here (with its place in [`Scenario`] or [`Actuator`]) is parsed, validated,
//! written, edited, linked and documented with no other change; the `probe-field` feature adds
//! one, so that the tests can show it (`tests/e2e/schema.test.mjs`).

use serde::Serialize;

use crate::scenario::{
    Actuator, Scenario, FORMAT_VERSION, MAX_ACTUATORS, MAX_DRIFT_HORIZON, MAX_SAMPLES,
    MAX_SCENARIO_BYTES,
};

/// Largest share-link text the page decodes (the part after `#`), in characters: well above
/// any scenario within the format's bounds once compressed, and far below what would hold up
/// a tab.
pub const MAX_LINK_CHARS: usize = 64 * 1024;

/// The allowed values of a numeric field: `[min, max]`, or `(min, max]` when `min_open`;
/// `whole` for a count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end (always included).
    pub max: f64,
    /// The lower end is excluded.
    pub min_open: bool,
    /// Only whole numbers.
    pub whole: bool,
}

impl Range {
    const fn closed(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_open: false,
            whole: false,
        }
    }
    const fn left_open(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_open: true,
            whole: false,
        }
    }
    const fn count(min: usize, max: usize) -> Range {
        Range {
            min: min as f64,
            max: max as f64,
            min_open: false,
            whole: true,
        }
    }

    /// Whether `x` is allowed.
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite()
            && (if self.min_open {
                x > self.min
            } else {
                x >= self.min
            })
            && x <= self.max
            && (!self.whole || x.fract() == 0.0)
    }

    /// The range in words, as every error message gives it: "a number in (0, 1]", "a whole
    /// number in [1, 64]".
    pub fn describe(&self) -> String {
        format!(
            "a {}number in {}{}, {}]",
            if self.whole { "whole " } else { "" },
            if self.min_open { "(" } else { "[" },
            fmt_num(self.min),
            fmt_num(self.max)
        )
    }
}

/// A number as people write it: 0.005, 1e300, -1.
pub fn fmt_num(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e6 || x.abs() < 1e-4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// One numeric field of an object of type `T` ([`Scenario`] or [`Actuator`]).
#[derive(Serialize)]
pub struct Field<T: 'static> {
    /// The JSON key.
    pub key: &'static str,
    /// The paper's symbol, `_` for a subscript and `^` for a superscript (`a_IC^2`).
    pub symbol: &'static str,
    /// A short label (the editor's).
    pub meaning: &'static str,
    /// One or two sentences (the About panel's).
    pub detail: &'static str,
    /// The unit, in the problem's nondimensional terms ("" for a count).
    pub unit: &'static str,
    /// The value when the field is left out.
    pub default: f64,
    /// The allowed values.
    pub range: Range,
    /// The allowed values in words ([`Range::describe`]).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub allowed: String,
    /// The step of the editor's arrow keys.
    pub step: f64,
    #[serde(skip)]
    get: fn(&T) -> f64,
    #[serde(skip)]
    set: fn(&mut T, f64),
}

impl<T> Field<T> {
    /// The field's value in `target`.
    pub fn get(&self, target: &T) -> f64 {
        (self.get)(target)
    }
    /// Sets the field in `target` (a count is given as a whole number).
    pub fn set(&self, target: &mut T, x: f64) {
        (self.set)(target, x)
    }
}

/// A field table entry; `$t` the struct, `$f` its member, `$ty` the member's type (f64 or usize).
macro_rules! field {
    ($t:ty, $f:ident as usize, $sym:expr, $meaning:expr, $unit:expr, $default:expr, $range:expr, $step:expr, $detail:expr) => {
        Field::<$t> {
            key: stringify!($f),
            symbol: $sym,
            meaning: $meaning,
            detail: $detail,
            unit: $unit,
            default: $default as f64,
            range: $range,
            allowed: String::new(),
            step: $step,
            get: |s| s.$f as f64,
            set: |s, x| s.$f = x as usize,
        }
    };
    ($t:ty, $f:ident, $sym:expr, $meaning:expr, $unit:expr, $default:expr, $range:expr, $step:expr, $detail:expr) => {
        Field::<$t> {
            key: stringify!($f),
            symbol: $sym,
            meaning: $meaning,
            detail: $detail,
            unit: $unit,
            default: $default,
            range: $range,
            allowed: String::new(),
            step: $step,
            get: |s| s.$f,
            set: |s, x| s.$f = x,
        }
    };
}

/// The scenario's numeric fields, in the editor's order.
pub fn top_fields() -> &'static [Field<Scenario>] {
    static TABLE: std::sync::OnceLock<Vec<Field<Scenario>>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        with_allowed(vec![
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
        ])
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
        with_allowed(table)
    })
}

fn with_allowed<T>(mut table: Vec<Field<T>>) -> Vec<Field<T>> {
    for f in &mut table {
        f.allowed = f.range.describe();
    }
    table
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

/// The two ways of giving a known initial condition.
pub const IC_FIELDS: &[IcField] = &[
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

/// The format's size limits.
#[derive(Debug, Clone, Serialize)]
pub struct Limits {
    /// Largest scenario text, in UTF-8 bytes.
    pub scenario_bytes: usize,
    /// Largest share-link text, in characters ([`MAX_LINK_CHARS`]).
    pub link_chars: usize,
    /// Most actuators.
    pub actuators: usize,
    /// Most initial-condition samples.
    pub samples: usize,
}

/// The whole format, as the page reads it (`scenarioSchema()` in the browser).
#[derive(Serialize)]
pub struct Schema {
    /// The format version ([`FORMAT_VERSION`]).
    pub version: u32,
    /// The scenario's numeric fields.
    pub top: &'static [Field<Scenario>],
    /// An actuator's numeric fields.
    pub actuator: &'static [Field<Actuator>],
    /// The ways of giving z₀.
    pub initial_condition: &'static [IcField],
    /// The size limits.
    pub limits: Limits,
    /// Figure 1's sweep ([`crate::grid`]): its default grid and bounds.
    pub sweep: crate::grid::SweepSpec,
}

/// The format's description (see the module documentation).
pub fn schema() -> Schema {
    Schema {
        version: FORMAT_VERSION,
        top: top_fields(),
        actuator: actuator_fields(),
        initial_condition: IC_FIELDS,
        limits: Limits {
            scenario_bytes: MAX_SCENARIO_BYTES,
            link_chars: MAX_LINK_CHARS,
            actuators: MAX_ACTUATORS,
            samples: MAX_SAMPLES,
        },
        sweep: crate::grid::SweepSpec::get(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_defaults_are_the_papers_example_and_read_back_through_the_table() {
        let s = Scenario::default();
        for f in top_fields() {
            assert_eq!(f.get(&s), f.default, "{}", f.key);
            assert!(f.range.contains(f.default), "{}", f.key);
        }
        for f in actuator_fields() {
            assert_eq!(f.get(&s.actuators[0]), f.default, "{}", f.key);
            assert!(f.range.contains(f.default), "{}", f.key);
        }
        assert_eq!((s.modes, s.intervals, s.diffusivity), (14, 100, 0.01));
        assert_eq!(s.actuators[0].half_width, 0.005);
    }

    #[test]
    fn every_key_of_the_format_is_in_the_table_once() {
        // Every key the struct writes is read by the table (or is one of the structured ones),
        // and no key is listed twice.
        let written = serde_json::to_value(Scenario::default()).unwrap();
        let mut top = crate::scenario::top_keys();
        for k in written.as_object().unwrap().keys() {
            assert!(top.contains(&k.as_str()), "{k} is written but not read");
        }
        let acts = crate::scenario::actuator_keys();
        let written = serde_json::to_value(Actuator::default()).unwrap();
        let mut written: Vec<&str> = written
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        let mut read = acts.clone();
        written.sort_unstable();
        read.sort_unstable();
        assert_eq!(written, read);
        top.sort_unstable();
        top.dedup();
        assert_eq!(top.len(), crate::scenario::top_keys().len());
    }

    #[test]
    fn the_schema_serialises_with_ranges_in_words() {
        let v = serde_json::to_value(schema()).unwrap();
        assert_eq!(v["version"], FORMAT_VERSION);
        assert_eq!(v["top"][0]["key"], "modes");
        assert_eq!(v["top"][0]["allowed"], "a whole number in [1, 64]");
        assert_eq!(v["top"][2]["allowed"], "a number in (0, 1]");
        assert_eq!(v["actuator"][1]["default"], 0.005);
        assert_eq!(v["limits"]["actuators"], MAX_ACTUATORS);
    }
}
