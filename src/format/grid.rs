//! The grids of Figure 1's sweep (V(AP) and V(P1) against ξ0 and a_IC²): the CLI's `--xi0`
//! and `--aic2` options and the page's sweep panel read their defaults and bounds here.

use serde::Serialize;

use crate::format::field::Range;

/// Largest number of values a grid may expand to (the CLI's bound).
pub const MAX_GRID_VALUES: usize = 10_000;
/// Largest number of points the page's sweep accepts: at 2–10 s a point on one worker, 200
/// points keep two workers busy for several minutes; a longer sweep is a job for the CLI.
pub const PAGE_MAX_POINTS: usize = 200;
/// The default ξ0 grid, START:STOP:STEP (STOP included).
pub const DEFAULT_XI0: &str = "0.1:0.9:0.05";
/// The default a_IC² values.
pub const DEFAULT_AIC2: &str = "1,10";

/// Rounds to 9 decimals: the grid's values, so that 0.1 + 3·0.05 is written 0.25.
pub fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// A list of values given as START:STOP:STEP or as a comma-separated list.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid(pub Vec<f64>);

impl Grid {
    /// Reads START:STOP:STEP (STOP included, each value rounded by [`round9`]) or a
    /// comma-separated list; the error says what is wrong in words.
    pub fn parse(text: &str) -> Result<Grid, String> {
        let number = |t: &str| -> Result<f64, String> {
            let t = t.trim();
            match t.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(format!("{t:?} is not a finite number")),
            }
        };
        let parts: Vec<&str> = text.split(':').collect();
        let values = match parts.as_slice() {
            [start, stop, step] => {
                let (a, b, h) = (number(start)?, number(stop)?, number(step)?);
                if h <= 0.0 {
                    return Err("STEP must be positive".into());
                }
                if b < a {
                    return Err("STOP must not be below START".into());
                }
                let n = ((b - a) / h + 1e-9).floor() + 1.0;
                if n > MAX_GRID_VALUES as f64 {
                    return Err(format!("more than {MAX_GRID_VALUES} values"));
                }
                (0..n as usize).map(|i| round9(a + i as f64 * h)).collect()
            }
            [list] => list
                .split(',')
                .map(number)
                .collect::<Result<Vec<f64>, String>>()?,
            _ => return Err("expected START:STOP:STEP or a comma-separated list".into()),
        };
        if values.is_empty() {
            return Err("no values".into());
        }
        Ok(Grid(values))
    }

    /// Parser of `--xi0`.
    pub fn parse_xi0(text: &str) -> Result<Grid, String> {
        Grid::parse(text)
    }

    /// Parser of `--aic2`: values allowed for `ic_norm_squared`.
    pub fn parse_aic2(text: &str) -> Result<Grid, String> {
        let g = Grid::parse(text)?;
        let range = aic2_range();
        if let Some(x) = g.0.iter().find(|&&x| !range.contains(x)) {
            return Err(format!("got {x}; allowed: {}", range.describe()));
        }
        Ok(g)
    }
}

/// The range of a_IC²: the scenario field `ic_norm_squared`'s.
fn aic2_range() -> Range {
    crate::format::scenario::top_fields()
        .iter()
        .find(|f| f.key == "ic_norm_squared")
        .expect("the table has ic_norm_squared")
        .range
}

/// The page's sweep panel: its default grid and its bounds.
#[derive(Debug, Clone, Serialize)]
pub struct SweepSpec {
    /// Default first ξ0.
    pub from: f64,
    /// Default last ξ0 (included).
    pub to: f64,
    /// Default ξ0 step.
    pub step: f64,
    /// Allowed ξ0: the domain (outside it an actuator does not act).
    pub xi0: Range,
    /// Default a_IC² values.
    pub aic2: Vec<f64>,
    /// Allowed a_IC² (as `ic_norm_squared`).
    pub aic2_range: Range,
    /// Most points ([`PAGE_MAX_POINTS`]).
    pub max_points: usize,
}

impl SweepSpec {
    /// The spec, from the defaults above.
    pub fn get() -> SweepSpec {
        let xi0: Vec<f64> = DEFAULT_XI0
            .split(':')
            .map(|t| t.parse().expect("DEFAULT_XI0 is START:STOP:STEP"))
            .collect();
        SweepSpec {
            from: xi0[0],
            to: xi0[1],
            step: xi0[2],
            xi0: Range {
                min: 0.0,
                max: 1.0,
                min_open: false,
                whole: false,
            },
            aic2: Grid::parse_aic2(DEFAULT_AIC2)
                .expect("DEFAULT_AIC2 is a list")
                .0,
            aic2_range: aic2_range(),
            max_points: PAGE_MAX_POINTS,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_default_grid_is_figure_1s() {
        let xi0 = Grid::parse_xi0(DEFAULT_XI0).unwrap().0;
        assert_eq!(xi0.len(), 17);
        assert_eq!((xi0[0], xi0[3], xi0[16]), (0.1, 0.25, 0.9));
        assert_eq!(Grid::parse_aic2(DEFAULT_AIC2).unwrap().0, vec![1.0, 10.0]);
        let spec = SweepSpec::get();
        assert_eq!((spec.from, spec.to, spec.step), (0.1, 0.9, 0.05));
    }

    #[test]
    fn bad_grids_say_what_is_wrong() {
        assert_eq!(Grid::parse("0:1:0").unwrap_err(), "STEP must be positive");
        assert_eq!(
            Grid::parse("1:0:0.1").unwrap_err(),
            "STOP must not be below START"
        );
        assert!(Grid::parse("0:1:1e-9").unwrap_err().contains("more than"));
        assert!(Grid::parse("1,x")
            .unwrap_err()
            .contains("not a finite number"));
        assert!(Grid::parse_aic2("1,0")
            .unwrap_err()
            .contains("got 0; allowed: a number in (0, 1e6]"));
    }
}
