//! The scenario format as the page reads it (the wasm binding's `scenarioSchema`, and
//! `diffusion-guidance schema`): the field tables of [`crate::format::scenario`] (key, symbol,
//! meaning, unit, default, allowed range, step), the ways of giving z₀, the size limits and
//! the sweep's grid. A field with `per_axis: true` (`advection`, an actuator's `start` and
//! `target`) is a number in 1D and a list `[x, y]` in 2D (`dimension`). The page's editor inputs, labels, placeholders, About table, share-link
//! diff and sweep checks are built from it, so it writes no default or limit of its own.
//!
//! A field added to a table (with its place in [`Scenario`] or [`Actuator`]) is parsed,
//! validated, written, edited, linked and documented with no other change; the `probe-field`
//! feature adds one, so that the tests can show it (`tests/e2e/schema.test.mjs`).

use serde::Serialize;

use crate::format::field::Field;
use crate::format::scenario::{
    actuator_fields, top_fields, Actuator, IcField, Scenario, FORMAT_VERSION, IC_KINDS,
    MAX_ACTUATORS, MAX_SAMPLES, MAX_SCENARIO_BYTES,
};

/// Largest share-link text the page decodes (the part after `#`), in characters: well above
/// any scenario within the format's bounds once compressed, and far below what would hold up
/// a tab.
pub const MAX_LINK_CHARS: usize = 64 * 1024;

/// The format's size limits.
#[derive(Debug, Clone, Serialize)]
pub struct Limits {
    /// Largest scenario text, in UTF-8 bytes.
    pub scenario_bytes: usize,
    /// Largest result file the page imports, in bytes ([`crate::format::scenario::MAX_RESULT_BYTES`]).
    pub result_bytes: usize,
    /// Largest share-link text, in characters ([`MAX_LINK_CHARS`]).
    pub link_chars: usize,
    /// Most actuators.
    pub actuators: usize,
    /// Most initial-condition samples.
    pub samples: usize,
    /// Most modes per axis in 2D ([`crate::format::scenario::MAX_MODES_2D`]; N = modes²).
    pub modes_2d: usize,
}

/// How finely the page samples what it draws and paints: each count once, here, beside the
/// limits it must stay within (the closed loop's [`crate::format::scenario::MAX_GRID_POINTS`] and
/// [`crate::format::scenario::MAX_GRID_POINTS_2D`], the format's [`MAX_SAMPLES`]).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Sampling {
    /// Points of [0, 1] at which a shown 1D result's field z(x, t) is drawn.
    pub field_points: usize,
    /// Points per axis of [0, 1]² at which a shown 2D result's field z(x, y, t) is drawn.
    pub field_points_2d: usize,
    /// The fewest points a closed loop takes: for a simulation whose field is not drawn.
    pub fewest_points: usize,
    /// Points of [0, 1] of a 1D z₀ profile (the worst case, the given one).
    pub profile_points: usize,
    /// Samples of [0, 1], ends included, of a z₀ painted on the interval.
    pub painted_points: usize,
    /// Samples per axis of [0, 1]², edges included, of a z₀ painted on the square.
    pub painted_side: usize,
}

/// The page's sampling ([`Sampling`]).
pub const SAMPLING: Sampling = Sampling {
    field_points: 101,
    field_points_2d: 41,
    fewest_points: 2,
    profile_points: 201,
    painted_points: 101,
    painted_side: 41,
};

impl Sampling {
    /// The field's points (per axis in 2D) for a scenario of `dimension`.
    pub fn field_points_for(&self, dimension: usize) -> usize {
        if dimension == 2 {
            self.field_points_2d
        } else {
            self.field_points
        }
    }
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
    /// Figure 1's sweep ([`crate::format::grid`]): its default grid and bounds.
    pub sweep: crate::format::grid::SweepSpec,
    /// How finely the page samples what it draws and paints.
    pub sampling: Sampling,
}

/// The format's description (see the module documentation).
pub fn schema() -> Schema {
    Schema {
        version: FORMAT_VERSION,
        top: top_fields(),
        actuator: actuator_fields(),
        initial_condition: IC_KINDS,
        limits: Limits {
            scenario_bytes: MAX_SCENARIO_BYTES,
            link_chars: MAX_LINK_CHARS,
            result_bytes: crate::format::scenario::MAX_RESULT_BYTES,
            actuators: MAX_ACTUATORS,
            samples: MAX_SAMPLES,
            modes_2d: crate::format::scenario::MAX_MODES_2D,
        },
        sweep: crate::format::grid::SweepSpec::get(),
        sampling: SAMPLING,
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
        let mut top = crate::format::scenario::top_keys();
        for k in written.as_object().unwrap().keys() {
            assert!(top.contains(&k.as_str()), "{k} is written but not read");
        }
        let acts = crate::format::scenario::actuator_keys();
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
        assert_eq!(top.len(), crate::format::scenario::top_keys().len());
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

    #[test]
    fn the_schema_describes_the_2d_fields_and_which_are_per_axis() {
        let v = serde_json::to_value(schema()).unwrap();
        let top = v["top"].as_array().unwrap();
        let find = |list: &[serde_json::Value], key: &str| {
            list.iter().find(|f| f["key"] == key).cloned().unwrap()
        };
        assert_eq!(
            find(top, "dimension")["allowed"],
            "a whole number in [1, 2]"
        );
        assert_eq!(find(top, "advection")["per_axis"], true);
        assert!(find(top, "modes").get("per_axis").is_none());
        let act = v["actuator"].as_array().unwrap();
        assert_eq!(find(act, "start")["per_axis"], true);
        assert_eq!(find(act, "target")["per_axis"], true);
        assert!(find(act, "gain").get("per_axis").is_none());
        assert_eq!(
            v["limits"]["modes_2d"],
            crate::format::scenario::MAX_MODES_2D
        );
    }

    #[test]
    fn the_pages_sampling_is_within_what_the_library_takes() {
        use crate::format::scenario::{MAX_GRID_POINTS, MAX_GRID_POINTS_2D};
        let s = SAMPLING;
        assert!((2..=MAX_GRID_POINTS).contains(&s.field_points));
        assert!((2..=MAX_GRID_POINTS_2D).contains(&s.field_points_2d));
        assert_eq!(s.fewest_points, 2, "the closed loop's least grid");
        assert!((2..=MAX_SAMPLES).contains(&s.profile_points));
        assert!((2..=MAX_SAMPLES).contains(&s.painted_points));
        assert!(s.painted_side * s.painted_side <= MAX_SAMPLES && s.painted_side >= 2);
        let v = serde_json::to_value(schema()).unwrap();
        assert_eq!(v["sampling"]["painted_side"], s.painted_side);
        assert_eq!(
            (s.field_points_for(1), s.field_points_for(2)),
            (s.field_points, s.field_points_2d)
        );
    }
}
