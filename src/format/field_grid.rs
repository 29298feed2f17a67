//! A sweep over any fields: `PATH=START:STOP:STEP` or `PATH=a,b,c` grids (the CLI's
//! `sweep --grid`), several at once, their points the Cartesian product (the first grid
//! outermost). Each point is the base scenario, complete, with each path set to its value
//! ([`super::edit::set`]) and validated anew: a point outside a field's range gets the field's
//! own error, naming the point. Teams (`actuators[1].start`), starts on the square
//! (`actuators[0].start[1]`) and any numeric field (`modes`, `advection[0]`) are grids alike.

use super::edit;
use super::grid::{Grid, MAX_GRID_VALUES};
use super::scenario::Scenario;
use crate::error::{Error, Result};

/// The most points a sweep over fields may have (the product of its grids' lengths).
pub const MAX_FIELD_GRID_POINTS: usize = MAX_GRID_VALUES;

/// One grid: a field path and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldGrid {
    /// The field's path, as `--set` writes it (`actuators[0].start`).
    pub path: String,
    /// Its values, in order.
    pub values: Vec<f64>,
}

impl FieldGrid {
    /// Reads `PATH=START:STOP:STEP` (STOP included) or `PATH=a,b,c`.
    pub fn parse(text: &str) -> std::result::Result<FieldGrid, String> {
        let (path, spec) = text
            .split_once('=')
            .ok_or_else(|| format!("got {text:?}; allowed: PATH=START:STOP:STEP or PATH=a,b,c"))?;
        let path = path.trim();
        if path.is_empty() {
            return Err(format!("got {text:?}: no path before '='"));
        }
        let values = Grid::parse(spec).map_err(|e| format!("{path}: {e}"))?.0;
        Ok(FieldGrid {
            path: path.to_string(),
            values,
        })
    }
}

/// The points of `grids`, in the order they are computed and written (the first grid
/// outermost, the last innermost), each one value per grid. Refuses more than
/// [`MAX_FIELD_GRID_POINTS`] points and a path given twice.
pub fn points(grids: &[FieldGrid]) -> Result<Vec<Vec<f64>>> {
    for (i, g) in grids.iter().enumerate() {
        if grids[..i].iter().any(|h| h.path == g.path) {
            return Err(Error::invalid(
                format!("--grid {}", g.path),
                "got the path twice",
                "each path in one --grid",
            ));
        }
    }
    let total = grids
        .iter()
        .try_fold(1usize, |n, g| n.checked_mul(g.values.len()))
        .filter(|&n| n <= MAX_FIELD_GRID_POINTS);
    if total.is_none() {
        let sizes: Vec<String> = grids.iter().map(|g| g.values.len().to_string()).collect();
        return Err(Error::invalid(
            "--grid",
            format!("got {} points", sizes.join(" × ")),
            format!("at most {MAX_FIELD_GRID_POINTS} points in all"),
        ));
    }
    let mut out: Vec<Vec<f64>> = vec![Vec::new()];
    for g in grids {
        out = out
            .iter()
            .flat_map(|head| {
                g.values.iter().map(move |&v| {
                    let mut p = head.clone();
                    p.push(v);
                    p
                })
            })
            .collect();
    }
    Ok(out)
}

/// A point in words: `actuators[0].start = 0.3, modes = 6`.
pub fn describe(grids: &[FieldGrid], values: &[f64]) -> String {
    grids
        .iter()
        .zip(values)
        .map(|(g, v)| format!("{} = {v}", g.path))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The scenario of the point `values` of `grids`: `base` complete (every default written
/// out, so that `actuators[0].start[1]` exists on the square), each path set to its value,
/// validated. An error names the point.
pub fn point_scenario(base: &Scenario, grids: &[FieldGrid], values: &[f64]) -> Result<Scenario> {
    let mut v: serde_json::Value =
        serde_json::from_str(&base.to_json()).expect("a scenario's JSON reads back");
    let within = |e: Error| e.under(&format!("grid point {}: ", describe(grids, values)));
    for (g, x) in grids.iter().zip(values) {
        edit::set(&mut v, &format!("{}={}", g.path, serde_json::json!(x))).map_err(within)?;
    }
    crate::validate_value(&v).map_err(within)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn grids_multiply_first_outermost_and_set_their_fields() {
        let grids = [
            FieldGrid::parse("actuators[1].start=0.6:0.8:0.1").unwrap(),
            FieldGrid::parse("modes=4,6").unwrap(),
        ];
        let pts = points(&grids).unwrap();
        assert_eq!(
            pts,
            vec![
                vec![0.6, 4.0],
                vec![0.6, 6.0],
                vec![0.7, 4.0],
                vec![0.7, 6.0],
                vec![0.8, 4.0],
                vec![0.8, 6.0]
            ]
        );
        let s = point_scenario(&Scenario::default(), &grids, &pts[3]).unwrap();
        assert_eq!((s.m(), s.actuators[1].start, s.modes), (2, 0.7, 6));
        assert_eq!(s.actuators[0], Scenario::default().actuators[0]);
        // a start on the square, one axis at a time
        let square = crate::validate(r#"{"dimension": 2, "modes": 3}"#).unwrap();
        let y = [FieldGrid::parse("actuators[0].start[1]=0.25").unwrap()];
        let s = point_scenario(&square, &y, &[0.25]).unwrap();
        assert_eq!(s.start_of(0), vec![0.5, 0.25]);
    }

    #[test]
    fn a_bad_grid_or_point_says_which() {
        assert!(FieldGrid::parse("modes")
            .unwrap_err()
            .contains("PATH=START:STOP:STEP"));
        assert!(FieldGrid::parse("modes=4:2:1")
            .unwrap_err()
            .starts_with("modes: STOP"));
        let twice = [
            FieldGrid::parse("modes=4").unwrap(),
            FieldGrid::parse("modes=6").unwrap(),
        ];
        assert!(points(&twice)
            .unwrap_err()
            .to_string()
            .contains("the path twice"));
        let big = [
            FieldGrid::parse("modes=1:100:1").unwrap(),
            FieldGrid::parse("intervals=1:101:1").unwrap(),
        ];
        let e = points(&big).unwrap_err().to_string();
        assert!(
            e.contains("100 × 101 points") && e.contains("at most 10000"),
            "{e}"
        );
        let g = [FieldGrid::parse("modes=0,6").unwrap()];
        let e = point_scenario(&Scenario::default(), &g, &[0.0])
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("grid point modes = 0: modes: got 0; allowed: a whole number in [1, 64]"),
            "{e}"
        );
    }
}
