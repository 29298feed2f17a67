//! The grids of Figure 1's sweep (V(AP) and V(P1) against ξ0 and a_IC²): the CLI's `--xi0`
//! and `--aic2` options and the page's sweep panel read their defaults and bounds here, the
//! page's grid inputs are checked here ([`page_grid`]), and a grid becomes its points and
//! each point its scenario here ([`points`], [`point_scenario`]), for the CLI and the page
//! alike. Also the painted initial condition's norm ([`sample_norm`]): samples on a uniform
//! grid of [0, 1] or [0, 1]².

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::format::field::{fmt_num, Range};
use crate::format::scenario::Scenario;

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

/// One point of a sweep: the actuator's start (x, and y on the square) and a_IC².
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// The start's x (in 1D, the initial position ξ0).
    pub xi0: f64,
    /// The start's y on the square (the grid of starts is the ξ0 grid on both axes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yi0: Option<f64>,
    /// a_IC² (the scenario's `ic_norm_squared`).
    pub aic2: f64,
}

impl Point {
    /// The start: `[ξ0]` or `[ξ0, η0]`.
    pub fn start(&self) -> Vec<f64> {
        match self.yi0 {
            Some(y) => vec![self.xi0, y],
            None => vec![self.xi0],
        }
    }

    /// The point in words: `ξ0 = 0.3, a_IC² = 1` or `(ξ0, η0) = (0.3, 0.5), a_IC² = 1`.
    pub fn describe(&self) -> String {
        match self.yi0 {
            Some(y) => format!("(ξ0, η0) = ({}, {y}), a_IC² = {}", self.xi0, self.aic2),
            None => format!("ξ0 = {}, a_IC² = {}", self.xi0, self.aic2),
        }
    }
}

/// The points of a sweep over `xi0` and `aic2`, in the order they are computed and written:
/// a_IC² outer, then (on the square, `dimension` 2, where the starts are `xi0` × `xi0`) η0,
/// then ξ0.
pub fn points(dimension: usize, xi0: &[f64], aic2: &[f64]) -> Vec<Point> {
    let mut out = Vec::new();
    for &a in aic2 {
        if dimension == 2 {
            for &y in xi0 {
                out.extend(xi0.iter().map(|&x| Point {
                    xi0: x,
                    yi0: Some(y),
                    aic2: a,
                }));
            }
        } else {
            out.extend(xi0.iter().map(|&x| Point {
                xi0: x,
                yi0: None,
                aic2: a,
            }));
        }
    }
    out
}

/// A sweep's base scenario must have one actuator, the one whose start is swept.
pub fn check_base(base: &Scenario) -> crate::Result<()> {
    if base.m() != 1 {
        return Err(Error::invalid(
            "actuators",
            format!("got {} actuators", base.m()),
            "exactly 1 for a sweep over ξ0",
        ));
    }
    Ok(())
}

/// The base scenario with actuator 0 started at the point's start and `ic_norm_squared` =
/// a_IC², validated for solving (so an out-of-range value is reported with the field's range).
pub fn point_scenario(base: &Scenario, p: &Point) -> crate::Result<Scenario> {
    let mut v: serde_json::Value =
        serde_json::from_str(&base.to_json()).expect("a scenario is a JSON object");
    v["actuators"][0]["start"] = if base.dimension == 2 {
        serde_json::json!(p.start())
    } else {
        serde_json::json!(p.xi0)
    };
    v["ic_norm_squared"] = serde_json::json!(p.aic2);
    crate::validate_value(&v)
}

/// Which of the page's sweep inputs a [`GridError`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Input {
    /// The first ξ0.
    From,
    /// The last ξ0.
    To,
    /// The ξ0 step.
    Step,
    /// The a_IC² values.
    Aic2,
}

/// A refused sweep grid: the input to blame and why, in words (`ξ0 step: got 0; allowed: …`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridError {
    /// The input to blame.
    pub input: Input,
    /// The message, naming the input as the panel labels it.
    pub message: String,
}

/// The page's sweep grid: the ξ0 values, the a_IC² values and the points ([`points`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PageGrid {
    /// ξ0 from, from + step, … up to `to` (included), each rounded by [`round9`].
    pub xi0: Vec<f64>,
    /// a_IC², in the order typed.
    pub aic2: Vec<f64>,
    /// The points, at most [`PAGE_MAX_POINTS`].
    pub points: Vec<Point>,
    /// Each point in words ([`Point::describe`]), for the page's progress line.
    pub labels: Vec<String>,
}

/// Reads the page's sweep inputs (as typed: ξ0 from, to and step, and a list of a_IC²
/// separated by commas, semicolons or spaces) for a scenario of `dimension`, within
/// [`SweepSpec`]'s bounds: ξ0 in the domain, `to` not below `from`, a positive step, each
/// a_IC² in `ic_norm_squared`'s range and listed once, and at most [`PAGE_MAX_POINTS`] points
/// (on the square ξ0 × ξ0 starts per a_IC²).
pub fn page_grid(
    from: &str,
    to: &str,
    step: &str,
    aic2: &str,
    dimension: usize,
) -> Result<PageGrid, GridError> {
    let spec = SweepSpec::get();
    let refuse = |input, message| GridError { input, message };
    let number = |input: Input, name: &str, text: &str, r: Range| {
        let text = text.trim();
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() && r.contains(x) => Ok(x),
            _ => Err(refuse(
                input,
                format!(
                    "{name}: got {}; allowed: {}",
                    if text.is_empty() { "nothing" } else { text },
                    r.describe()
                ),
            )),
        }
    };
    let first = number(Input::From, "ξ0 from", from, spec.xi0)?;
    let last = number(
        Input::To,
        "ξ0 to",
        to,
        Range {
            min: first,
            ..spec.xi0
        },
    )?;
    let h = number(
        Input::Step,
        "ξ0 step",
        step,
        Range {
            min: 0.0,
            min_open: true,
            ..spec.xi0
        },
    )?;
    let range = spec.aic2_range;
    let allowed = format!(
        "allowed: numbers in {}{}, {}], comma separated",
        if range.min_open { "(" } else { "[" },
        fmt_num(range.min),
        fmt_num(range.max)
    );
    let mut values = Vec::new();
    for text in aic2
        .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
        .filter(|t| !t.is_empty())
    {
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() && range.contains(x) => {
                if values.contains(&x) {
                    return Err(refuse(
                        Input::Aic2,
                        format!("a_IC² values: {text} is listed twice; {allowed}, each once"),
                    ));
                }
                values.push(x);
            }
            _ => {
                return Err(refuse(
                    Input::Aic2,
                    format!("a_IC² values: got {text}; {allowed}"),
                ))
            }
        }
    }
    if values.is_empty() {
        return Err(refuse(
            Input::Aic2,
            format!("a_IC² values: got nothing; {allowed}"),
        ));
    }
    let n = ((last - first) / h + 1e-9).floor() as usize + 1;
    let k = values.len();
    let total = if dimension == 2 { n * n * k } else { n * k };
    if total > spec.max_points {
        let step = step.trim();
        let makes = if dimension == 2 {
            format!("{n} × {n} starts × {k} a_IC² values = {total} points on the square")
        } else {
            format!("{n} positions × {k} a_IC² values = {total} points")
        };
        return Err(refuse(
            Input::Step,
            format!(
                "ξ0 step: got {step}, which makes {makes}; allowed: at most {} points in all",
                spec.max_points
            ),
        ));
    }
    let xi0: Vec<f64> = (0..n).map(|i| round9(first + i as f64 * h)).collect();
    let points = points(dimension, &xi0, &values);
    Ok(PageGrid {
        labels: points.iter().map(Point::describe).collect(),
        points,
        xi0,
        aic2: values,
    })
}

// ∫ û v̂ for the piecewise-linear interpolants of samples u, v on a uniform grid of [0, 1]:
// Σ h (u_j v_j + (u_j v_{j+1} + u_{j+1} v_j)/2 + u_{j+1} v_{j+1}) / 3.
fn hat_inner(u: &[f64], v: &[f64]) -> f64 {
    let sum: f64 = (0..u.len().saturating_sub(1))
        .map(|j| {
            (u[j] * v[j] + (u[j] * v[j + 1] + u[j + 1] * v[j]) / 2.0 + u[j + 1] * v[j + 1]) / 3.0
        })
        .sum();
    sum / (u.len() - 1) as f64
}

/// The L² norm of the interpolant of samples on a uniform grid: piecewise linear on [0, 1]
/// for one row (z_j = z(j/(S−1))), bilinear on [0, 1]² for several rows (row b at
/// y = b/(R−1), first row y = 0): the same rule along y with the rows' inner products in x.
/// This is the norm of the function [`crate::format::projection::project_samples`] projects, so a
/// painted z₀ scaled to norm a_IC has ‖Z₀‖ ≤ a_IC on the modes. Fewer than 2 samples (or
/// rows) have norm 0.
pub fn sample_norm(rows: &[Vec<f64>]) -> f64 {
    match rows {
        [] => 0.0,
        [row] if row.len() < 2 => 0.0,
        [row] => hat_inner(row, row).max(0.0).sqrt(),
        _ if rows.iter().any(|r| r.len() < 2) => 0.0,
        _ => {
            let sum: f64 = rows
                .windows(2)
                .map(|w| {
                    (hat_inner(&w[0], &w[0]) + hat_inner(&w[0], &w[1]) + hat_inner(&w[1], &w[1]))
                        / 3.0
                })
                .sum();
            (sum / (rows.len() - 1) as f64).max(0.0).sqrt()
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

    #[test]
    fn the_pages_grid_names_the_input_to_blame_in_the_librarys_words() {
        let e = |from, to, step, aic2, d| page_grid(from, to, step, aic2, d).unwrap_err();
        let g = e("0.1", "0.9", "0", "1", 1);
        assert_eq!(
            (g.input, g.message.as_str()),
            (Input::Step, "ξ0 step: got 0; allowed: a number in (0, 1]")
        );
        assert_eq!(
            e("abc", "1", "0.1", "1", 1).message,
            "ξ0 from: got abc; allowed: a number in [0, 1]"
        );
        let g = e("0.5", "0.2", "0.1", "1", 1);
        assert_eq!(
            (g.input, g.message.as_str()),
            (Input::To, "ξ0 to: got 0.2; allowed: a number in [0.5, 1]")
        );
        let g = e("0", "1", "0.1", "1, -2", 1);
        assert_eq!(g.input, Input::Aic2);
        assert_eq!(
            g.message,
            "a_IC² values: got -2; allowed: numbers in (0, 1e6], comma separated"
        );
        assert!(e("0", "1", "0.1", " ", 1)
            .message
            .starts_with("a_IC² values: got nothing"));
        assert!(e("0", "1", "0.1", "1;1", 1)
            .message
            .contains("1 is listed twice"));
        assert_eq!(
            e("0", "1", "0.001", "1 10", 1).message,
            "ξ0 step: got 0.001, which makes 1001 positions × 2 a_IC² values = 2002 points; allowed: at most 200 points in all"
        );
        // 11 positions are 121 starts on the square: within the bound in 1D, not in 2D for two a_IC².
        assert_eq!(
            page_grid("0", "1", "0.1", "1,10", 1).unwrap().points.len(),
            22
        );
        assert_eq!(
            e("0", "1", "0.1", "1,10", 2).message,
            "ξ0 step: got 0.1, which makes 11 × 11 starts × 2 a_IC² values = 242 points on the square; allowed: at most 200 points in all"
        );
        let g = page_grid("0.1", "0.25", "0.05", "10, 1", 1).unwrap();
        assert_eq!(g.xi0, [0.1, 0.15, 0.2, 0.25]);
        assert_eq!(g.aic2, [10.0, 1.0]);
        assert_eq!(
            g.points[4],
            Point {
                xi0: 0.1,
                yi0: None,
                aic2: 1.0
            }
        );
    }

    #[test]
    fn a_2d_sweeps_points_run_x_inner_then_y_then_aic2_and_each_is_the_base_moved() {
        let p = points(2, &[0.2, 0.4], &[1.0, 10.0]);
        let at = |k: usize| (p[k].xi0, p[k].yi0.unwrap(), p[k].aic2);
        assert_eq!(p.len(), 8);
        assert_eq!(
            (at(0), at(1), at(2), at(4)),
            (
                (0.2, 0.2, 1.0),
                (0.4, 0.2, 1.0),
                (0.2, 0.4, 1.0),
                (0.2, 0.2, 10.0)
            )
        );
        let base = Scenario::from_json(
            r#"{"dimension": 2, "modes": 2, "intervals": 3, "diffusivity": 0.02}"#,
        )
        .unwrap();
        let s = point_scenario(&base, &p[1]).unwrap();
        assert_eq!((s.start_of(0), s.ic_norm_squared), (vec![0.4, 0.2], 1.0));
        assert_eq!(s.diffusivity, 0.02, "the rest of the base is kept");
        let e = point_scenario(
            &base,
            &Point {
                xi0: 0.2,
                yi0: Some(0.2),
                aic2: -1.0,
            },
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("ic_norm_squared: got -1"), "{e}");
        let two = Scenario::from_json(r#"{"actuators": [{}, {}]}"#).unwrap();
        assert_eq!(
            check_base(&two).unwrap_err().to_string(),
            "actuators: got 2 actuators; allowed: exactly 1 for a sweep over ξ0"
        );
    }

    #[test]
    fn the_sample_norm_is_exact_for_interpolants_of_known_norm() {
        // z = x on [0, 1]: ‖z‖² = 1/3 on any grid (the interpolant is z itself).
        let line: Vec<f64> = (0..=10).map(|j| j as f64 / 10.0).collect();
        assert!((sample_norm(std::slice::from_ref(&line)) - (1.0f64 / 3.0).sqrt()).abs() < 1e-15);
        // The hat at the middle of 3 samples: ∫ = 2·∫₀^½ (2x)² = 1/3.
        assert!((sample_norm(&[vec![0.0, 1.0, 0.0]]) - (1.0f64 / 3.0).sqrt()).abs() < 1e-15);
        // z = x·y on [0, 1]² (bilinear, so exact): ‖z‖² = 1/9.
        let rows: Vec<Vec<f64>> = (0..=4)
            .map(|b| line.iter().map(|x| x * b as f64 / 4.0).collect())
            .collect();
        assert!((sample_norm(&rows) - 1.0 / 3.0).abs() < 1e-15);
        // A smooth z: the norm of sin πx converges to 1/√2 at second order.
        let sine = |s: usize| -> Vec<f64> {
            (0..s)
                .map(|j| (std::f64::consts::PI * j as f64 / (s - 1) as f64).sin())
                .collect()
        };
        let err = |s| (sample_norm(&[sine(s)]) - 0.5f64.sqrt()).abs();
        assert!(
            err(101) < 1e-4 && err(201) < err(101) / 3.5,
            "{} {}",
            err(101),
            err(201)
        );
        assert_eq!(sample_norm(&[]), 0.0);
    }
}
