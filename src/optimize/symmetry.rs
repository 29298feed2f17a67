//! Which starts of a multistart are images of earlier ones under the scenario's symmetries
//! ([`crate::model::symmetry`]): the multistart runs one start of each orbit and derives the others'
//! runs by mapping.

use crate::format::scenario::Scenario;
pub use crate::model::symmetry::{of, Symmetry};

use super::Start;

/// Which starts of a list are images of earlier ones: for start j, `None` when it is run, or
/// the earlier start r (itself run) and the symmetry that maps r's start onto j's, bit for
/// bit. The starts that are run are the orbits' first members.
pub type Orbits = Vec<Option<(usize, Symmetry)>>;

/// The [`Orbits`] of `starts` under `symmetries`.
pub fn orbits(s: &Scenario, symmetries: &[Symmetry], starts: &[Start]) -> Orbits {
    let mut out: Orbits = Vec::with_capacity(starts.len());
    for (j, start) in starts.iter().enumerate() {
        let image = (0..j).filter(|&r| out[r].is_none()).find_map(|r| {
            symmetries
                .iter()
                .find(|sym| sym.guidance(s, &starts[r].guidance) == start.guidance)
                .map(|sym| (r, sym.clone()))
        });
        out.push(image);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objective::Criterion;
    use crate::optimize::default_starts;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_paper_example_is_its_own_mirror_image_and_runs_five_starts_of_nine() {
        let s = Scenario::default();
        let syms = of(&s, &Criterion::WorstCase);
        assert_eq!(syms.len(), 1);
        let starts = default_starts(&s);
        let o = orbits(&s, &syms, &starts);
        let run: Vec<&str> = starts
            .iter()
            .zip(&o)
            .filter(|(_, o)| o.is_none())
            .map(|(s, _)| s.label.as_str())
            .collect();
        assert_eq!(
            run,
            ["parked", "constant +", "sine 1 +", "sine 2 +", "sine 3 +"]
        );
        assert_eq!(o[2].as_ref().map(|(r, _)| *r), Some(1), "constant − of +");
        assert!(of(&s, &Criterion::Known(vec![1.0; 14])).is_empty(), "P1");
    }

    #[test]
    fn the_centre_of_the_square_runs_four_orbits_of_the_thirteen_starts() {
        let s = Scenario::from_json(
            r#"{"dimension": 2, "modes": 3, "intervals": 4,
            "actuators": [{"start": [0.5, 0.5], "target": [0.5, 0.5]}]}"#,
        )
        .unwrap();
        // parked, constant, sine 1, sine 2
        let starts = default_starts(&s);
        let o = orbits(&s, &of(&s, &Criterion::WorstCase), &starts);
        assert_eq!(o.iter().filter(|o| o.is_none()).count(), 4);
    }
}
