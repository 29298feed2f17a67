//! The result of a solve (`dg.Result`) and of the paper's experiment (`dg.Comparison`).

use diffusion_guidance::analysis::accuracy::ErrorEstimate;
use diffusion_guidance::io::result::{provenance, read_guided, result_value};
use diffusion_guidance::optimize::{Multistart, Options};
use diffusion_guidance::{Criterion, Objective, Scenario};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::json;

use crate::convert;
use crate::errors::to_py;

/// A solve's result: the library's multistart with its scenario. `json()` is the text
/// `diffusion-guidance solve --out` writes; the attributes are its fields, the guidance and
/// trajectory as NumPy arrays.
#[pyclass(name = "Result", module = "diffusion_guidance", frozen)]
pub struct Solved {
    scenario: Scenario,
    ms: Multistart,
    seconds: f64,
    estimate: Option<ErrorEstimate>,
    options: Options,
}

impl Solved {
    /// A result of `ms` for `scenario` (complete), solved with `options`; `seconds` its wall
    /// time (NaN for a half of a comparison, whose part of the file has neither a time nor a
    /// provenance of its own, as the CLI's `compare` writes it).
    pub fn new(
        scenario: Scenario,
        ms: Multistart,
        seconds: f64,
        estimate: Option<ErrorEstimate>,
        options: Options,
    ) -> Solved {
        Solved {
            scenario,
            ms,
            seconds,
            estimate,
            options,
        }
    }

    /// What `solve --out` adds to the library's result: the error bars and the provenance
    /// under the options solved with.
    fn extra(&self) -> Option<serde_json::Value> {
        self.estimate.map(|e| {
            json!({
                "error_estimate": e,
                "provenance": provenance(&self.scenario, &self.options, self.seconds),
            })
        })
    }

    fn value(&self) -> serde_json::Value {
        let mut v = result_value(&self.scenario, &self.ms, self.seconds, self.extra());
        if self.seconds.is_nan() {
            if let Some(o) = v.as_object_mut() {
                o.remove("seconds");
                o.remove("provenance");
            }
        }
        v
    }
}

#[pymethods]
impl Solved {
    /// The result file's text, as `diffusion-guidance solve --out` writes it.
    fn json(&self) -> String {
        if self.seconds.is_nan() {
            return serde_json::to_string_pretty(&self.value()).expect("a result serialises")
                + "\n";
        }
        diffusion_guidance::io::result::result_json(
            &self.scenario,
            &self.ms,
            self.seconds,
            self.extra(),
        )
    }

    /// The result as a dict (the JSON file's content).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_object(py, &self.value())
    }

    /// "AP" or "P1".
    #[getter]
    fn problem<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_object(py, &self.ms.best.problem)
    }

    /// The complete scenario (every default filled in), a dict.
    #[getter]
    fn scenario<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.scenario.to_json(),))
    }

    /// The guidance p: shape (K, m), or (K, m, 2) on the square.
    #[getter]
    fn guidance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::rows(py, &self.ms.best.guidance, self.scenario.dimension)
    }

    /// The positions ξ at the K + 1 interval boundaries: shape (K + 1, m), or (K + 1, m, 2).
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::rows(py, &self.ms.best.trajectory, self.scenario.dimension)
    }

    /// `{total, pde, mobility}`.
    #[getter]
    fn cost<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_object(py, &self.ms.best.cost)
    }

    /// λ_max(S_N(0)).
    #[getter]
    fn lambda_max(&self) -> f64 {
        self.ms.best.lambda_max
    }

    /// λ₁ − λ₂ of S_N(0).
    #[getter]
    fn eigen_gap(&self) -> f64 {
        self.ms.best.eigen_gap
    }

    /// AP's certificate of optimality (a dict, as in the result file); None for P1.
    #[getter]
    fn certificate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_object(py, &self.ms.best.certificate)
    }

    /// The worst-case initial condition a_IC·v: N mode coefficients.
    #[getter]
    fn worst_case_ic<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        convert::vector(py, &self.ms.best.worst_case_ic)
    }

    /// Its profile: 101 values on [0, 1], or (21, 21) on the square (rows by y).
    #[getter]
    fn worst_case_profile<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let p = self.ms.best.worst_case_profile.clone();
        if self.scenario.dimension == 2 {
            let side = (p.len() as f64).sqrt().round() as usize;
            convert::shaped(py, p, &[side, side])
        } else {
            Ok(convert::vector(py, &p))
        }
    }

    /// L-BFGS iterations of the best run (all phases).
    #[getter]
    fn iterations(&self) -> usize {
        self.ms.best.iterations
    }

    /// Why the best run's last phase stopped.
    #[getter]
    fn termination(&self) -> &'static str {
        self.ms.best.termination.as_str()
    }

    /// The distinct minima, lowest cost first (dicts, as in the result file).
    #[getter]
    fn minima<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_object(py, &self.value()["minima"])
    }

    /// Per start: `{start, cost, iterations, …}`, in start order.
    #[getter]
    fn runs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_object(py, &self.ms.runs)
    }

    /// The cost's error bars `{cost, time, modes, refined_modes}`; None for a comparison's half.
    #[getter]
    fn error_estimate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_object(py, &self.estimate)
    }

    /// Wall time of the solve and its error bars, in seconds (NaN for a comparison's half).
    #[getter]
    fn seconds(&self) -> f64 {
        self.seconds
    }

    /// The eigenvalues of S_N(0) under the best guidance, largest first (the first is
    /// `lambda_max`).
    fn spectrum<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let guidance = self.ms.best.flat_guidance();
        let s = &self.scenario;
        let values = py
            .detach(|| {
                let mut o = Objective::new(s, Criterion::WorstCase)?;
                o.evaluate_spectrum(&guidance, false)
                    .map(|(_, spec)| spec.values)
            })
            .map_err(to_py)?;
        Ok(convert::vector(py, &values))
    }

    /// The closed loop under the best guidance from the initial condition the library's rule
    /// for a result file gives (`io::result::read_guided`, as `diffusion-guidance simulate`
    /// reads it), the field on `grid_points` per axis (default: the page's sampling): a dict
    /// of arrays (see `dg.simulate`).
    #[pyo3(signature = (grid_points = None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        grid_points: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let g = read_guided(&self.value(), self.ms.best.problem).map_err(to_py)?;
        let points = crate::solve::grid_points(&g.scenario, grid_points);
        let sim = py
            .detach(|| {
                diffusion_guidance::analysis::simulate::simulate(
                    &g.scenario,
                    &g.guidance,
                    &g.z0,
                    points,
                )
            })
            .map_err(to_py)?;
        crate::solve::simulation(py, &g.scenario, &sim)
    }

    /// Where the result came from (software, version, commit, time scheme, tolerances, …), as
    /// the result file's `provenance`; None for a comparison's half.
    #[getter]
    fn provenance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::to_object(py, &self.value().get("provenance"))
    }

    fn __repr__(&self) -> String {
        let b = &self.ms.best;
        format!(
            "<diffusion_guidance.Result {:?}: cost {:.10} (pde {:.6}, mobility {:.6}), λ_max {:.6}, {} iterations, {}>",
            b.problem,
            b.cost.total,
            b.cost.pde,
            b.cost.mobility,
            b.lambda_max,
            b.iterations,
            b.termination.as_str()
        )
    }
}

/// The paper's experiment: AP, then P1 at AP's worst case (`dg.compare`).
#[pyclass(module = "diffusion_guidance", frozen)]
pub struct Comparison {
    /// AP's result.
    #[pyo3(get)]
    ap: Py<Solved>,
    /// P1's result (its scenario's `initial_condition` is AP's worst case).
    #[pyo3(get)]
    p1: Py<Solved>,
    /// V(AP).
    #[pyo3(get)]
    v_ap: f64,
    /// V(P1).
    #[pyo3(get)]
    v_p1: f64,
    /// Wall time of both solves.
    #[pyo3(get)]
    seconds: f64,
}

impl Comparison {
    pub fn new(py: Python<'_>, ap: Solved, p1: Solved, seconds: f64) -> PyResult<Comparison> {
        let (v_ap, v_p1) = (ap.ms.best.cost.total, p1.ms.best.cost.total);
        Ok(Comparison {
            ap: Py::new(py, ap)?,
            p1: Py::new(py, p1)?,
            v_ap,
            v_p1,
            seconds,
        })
    }
}

#[pymethods]
impl Comparison {
    /// V(AP) − V(P1) (≥ 0).
    #[getter]
    fn gap(&self) -> f64 {
        self.v_ap - self.v_p1
    }

    /// The gap relative to |V(AP)|.
    #[getter]
    fn relative_gap(&self) -> f64 {
        (self.v_ap - self.v_p1) / self.v_ap.abs()
    }

    fn __repr__(&self) -> String {
        format!(
            "<diffusion_guidance.Comparison V(AP) = {:.10}, V(P1) = {:.10}, gap {:.4e}>",
            self.v_ap,
            self.v_p1,
            self.v_ap - self.v_p1
        )
    }
}
