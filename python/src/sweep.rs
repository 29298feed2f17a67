//! Figure 1's sweep, one point at a time, for the Python layer to schedule (a thread pool,
//! or one Dask task a point): the grid and each point's row are the library's
//! (`format::grid`, `io::csv::SweepRow::solve`), exactly what `diffusion-guidance sweep`
//! computes.

use diffusion_guidance::format::field_grid::{self, FieldGrid};
use diffusion_guidance::format::grid::{self, Grid, Point};
use diffusion_guidance::io::csv::{self, GridRow, SweepRow};
use diffusion_guidance::io::result;
use diffusion_guidance::optimize::Options;
use diffusion_guidance::Scenario;
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::convert;
use crate::errors::{self, to_py};

/// The default grid, as the CLI's `--xi0` and `--aic2` take it: `(xi0, aic2)` text.
#[pyfunction]
pub fn sweep_defaults() -> (&'static str, &'static str) {
    (grid::DEFAULT_XI0, grid::DEFAULT_AIC2)
}

/// A grid given as text (START:STOP:STEP or a list) or as a list of numbers, read by the
/// library's parser for `option` (`--xi0` or `--aic2`); None: the default.
fn read_grid(
    given: Option<&Bound<'_, PyAny>>,
    default: &str,
    option: &str,
    parse: fn(&str) -> Result<Grid, String>,
) -> PyResult<Vec<f64>> {
    let text = match given {
        None => default.to_string(),
        Some(g) if g.is_instance_of::<PyString>() => g.extract::<String>()?,
        Some(g) => {
            let values: Vec<f64> = match g.extract::<f64>() {
                Ok(x) => vec![x],
                Err(_) => g.extract()?,
            };
            // Rust's shortest round-trip form, which the parser reads back exactly.
            values
                .iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(",")
        }
    };
    parse(&text)
        .map(|g| g.0)
        .map_err(|e| errors::option(option, &e, None))
}

/// The point scenario of `p`, its error naming the point as the CLI's does.
fn point_scenario(base: &Scenario, p: &Point) -> PyResult<Scenario> {
    grid::point_scenario(base, p)
        .map_err(|e| errors::to_py_in(&format!("sweep point {}", p.describe()), e))
}

/// The points of a sweep of `scenario` (JSON text; one actuator) over `xi0` and `aic2` (text
/// or lists; None: the CLI's defaults), a_IC² outer, as the CLI computes and writes them:
/// a list of dicts `{xi0, yi0?, aic2}`. Every point's scenario is checked first, as the
/// CLI does before the first solve.
#[pyfunction]
#[pyo3(signature = (scenario, xi0 = None, aic2 = None))]
pub fn sweep_grid<'py>(
    py: Python<'py>,
    scenario: &str,
    xi0: Option<&Bound<'py, PyAny>>,
    aic2: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = crate::read_scenario(scenario)?;
    grid::check_base(&base).map_err(to_py)?;
    let xi0 = read_grid(xi0, grid::DEFAULT_XI0, "xi0", Grid::parse_xi0)?;
    let aic2 = read_grid(aic2, grid::DEFAULT_AIC2, "aic2", Grid::parse_aic2)?;
    let points = grid::points(base.dimension, &xi0, &aic2);
    for p in &points {
        point_scenario(&base, p)?;
    }
    convert::to_object(py, &points)
}

/// One point's row (`SweepRow::solve` on the calling thread, as the CLI's `sweep` solves
/// each point, with the GIL released): `{xi0, yi0?, aic2, v_ap, v_p1, v_stationary,
/// iterations, seconds}`. `point` is a dict of `sweep_grid`'s.
#[pyfunction]
pub fn sweep_point<'py>(
    py: Python<'py>,
    scenario: &str,
    point: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = crate::read_scenario(scenario)?;
    grid::check_base(&base).map_err(to_py)?;
    let p: Point = serde_json::from_str(&convert::to_json(point)?)
        .map_err(|e| errors::option("point", &e.to_string(), Some("{xi0, yi0?, aic2}")))?;
    let s = point_scenario(&base, &p)?;
    let row = py
        .detach(|| SweepRow::solve(&p, &s, Options::default(), false))
        .map_err(to_py)?;
    convert::to_object(py, &row)
}

/// Rows (dicts as `sweep_point` gives them) as the CSV `diffusion-guidance sweep --out`
/// writes.
#[pyfunction]
pub fn sweep_csv(rows: &Bound<'_, PyAny>) -> PyResult<String> {
    let rows: Vec<SweepRow> = serde_json::from_str(&convert::to_json(rows)?)
        .map_err(|e| errors::option("rows", &e.to_string(), None))?;
    Ok(csv::sweep(&rows))
}

/// A sweep CSV's rows (`io::csv::parse_sweep`), as dicts.
#[pyfunction]
pub fn parse_sweep<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let rows = csv::parse_sweep(text).map_err(|e| errors::option("csv", &e, None))?;
    convert::to_object(py, &rows)
}

/// The sweep CSV's columns for a scenario of `dimension` (`io::csv::sweep_columns`).
#[pyfunction]
pub fn sweep_header(dimension: usize) -> Vec<String> {
    csv::sweep_columns(dimension)
}

/// Given points (dicts `{xi0, yi0?, aic2}`) of a sweep of `scenario`, each point's scenario
/// checked as in [`sweep_grid`]: the points as dicts.
#[pyfunction]
pub fn sweep_check<'py>(
    py: Python<'py>,
    scenario: &str,
    points: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = crate::read_scenario(scenario)?;
    grid::check_base(&base).map_err(to_py)?;
    let points: Vec<Point> = serde_json::from_str(&convert::to_json(points)?)
        .map_err(|e| errors::option("grid", &e.to_string(), Some("a list of {xi0, yi0?, aic2}")))?;
    for p in &points {
        point_scenario(&base, p)?;
    }
    convert::to_object(py, &points)
}

/// A sweep over fields for Python: its paths, its CSV's columns and its points.
type FieldSweep = (Vec<String>, Vec<String>, Vec<Vec<f64>>);

/// The grids of a sweep over fields, each `PATH=START:STOP:STEP` or `PATH=a,b,c` as the CLI's
/// `--grid` takes it (`format::field_grid::FieldGrid::parse`), the error naming `fields`.
fn field_grids(grids: &[String]) -> PyResult<Vec<FieldGrid>> {
    grids
        .iter()
        .map(|g| FieldGrid::parse(g).map_err(|e| errors::option("fields", &e, None)))
        .collect()
}

/// The points of a sweep of `scenario` over fields (`grids` as [`field_grids`] reads them),
/// the first grid outermost, as `diffusion-guidance sweep --grid` computes them: `(paths,
/// columns, points)`, the CSV's columns (`io::csv::grid_columns`) and each point one value per
/// path. Every point's scenario is checked first.
#[pyfunction]
pub fn field_sweep(scenario: &str, grids: Vec<String>) -> PyResult<FieldSweep> {
    let base = crate::read_scenario(scenario)?;
    let grids = field_grids(&grids)?;
    let points = field_grid::points(&grids).map_err(to_py)?;
    for v in &points {
        field_grid::point_scenario(&base, &grids, v).map_err(to_py)?;
    }
    let paths: Vec<String> = grids.into_iter().map(|g| g.path).collect();
    let columns = csv::grid_columns(&paths);
    Ok((paths, columns, points))
}

/// One point of a sweep over fields (`GridRow::solve` on the calling thread, as the CLI's
/// `sweep --grid` solves it, with the GIL released): `{values, v_ap, v_p1, v_stationary,
/// iterations, seconds}`.
#[pyfunction]
pub fn field_point<'py>(
    py: Python<'py>,
    scenario: &str,
    grids: Vec<String>,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = crate::read_scenario(scenario)?;
    let grids = field_grids(&grids)?;
    let s = field_grid::point_scenario(&base, &grids, &values).map_err(to_py)?;
    let row = py
        .detach(|| GridRow::solve(&values, &s, Options::default(), false))
        .map_err(to_py)?;
    convert::to_object(py, &row)
}

/// Rows of a sweep over `paths` (dicts as `field_point` gives them) as the CSV
/// `diffusion-guidance sweep --grid --out` writes.
#[pyfunction]
pub fn field_csv(paths: Vec<String>, rows: &Bound<'_, PyAny>) -> PyResult<String> {
    let rows: Vec<GridRow> = serde_json::from_str(&convert::to_json(rows)?)
        .map_err(|e| errors::option("rows", &e.to_string(), None))?;
    Ok(csv::grid_sweep(&paths, &rows))
}

/// A sweep-over-fields CSV's rows (`io::csv::parse_grid_sweep`), as dicts.
#[pyfunction]
pub fn parse_field_sweep<'py>(
    py: Python<'py>,
    paths: Vec<String>,
    text: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let rows = csv::parse_grid_sweep(&paths, text).map_err(|e| errors::option("csv", &e, None))?;
    convert::to_object(py, &rows)
}

/// The provenance file of a sweep of `scenario` (`io::result::sweep_provenance`, what the
/// CLI writes beside `sweep --out F.csv` as F.provenance.json), as JSON text; and its path
/// for the CSV `out` (`io::result::sweep_provenance_path`).
#[pyfunction]
pub fn sweep_provenance(
    scenario: &str,
    axes: Vec<(String, Vec<f64>)>,
    columns: Vec<String>,
    rows: usize,
    seconds: f64,
    out: &str,
) -> PyResult<(String, String)> {
    let base = crate::read_scenario(scenario)?;
    let v = result::sweep_provenance(&base, &Options::default(), &axes, &columns, rows, seconds);
    let text = serde_json::to_string_pretty(&v).expect("provenance serialises") + "\n";
    let path = result::sweep_provenance_path(std::path::Path::new(out));
    Ok((text, path.to_string_lossy().into_owned()))
}
