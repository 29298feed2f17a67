//! `solve` and `compare`: result JSON and readable summaries.

use std::fmt::Write as _;
use std::time::Instant;

use diffusion_guidance::analysis;
use diffusion_guidance::analysis::accuracy::{self, ErrorEstimate};
use diffusion_guidance::io::result::result_value;
use diffusion_guidance::optimize::{self, Multistart, Options};
use diffusion_guidance::Scenario;
use serde_json::{json, Value};

use crate::cli::{CliError, CliResult, CompareArgs, SolveArgs};
use crate::input;

/// The scenario as a JSON object, every field written out.
pub fn scenario_value(s: &Scenario) -> Value {
    serde_json::from_str(&s.to_json()).expect("a scenario serialises to a JSON object")
}

/// A short description of the scenario.
pub fn describe_scenario(name: &str, s: &Scenario) -> String {
    if s.is_extended() {
        let starts: Vec<String> = (0..s.m())
            .map(|i| {
                let p: Vec<String> = s
                    .start_of(i)
                    .iter()
                    .map(|x| format!("{}", round9(*x)))
                    .collect();
                if s.dimension == 2 {
                    format!("({})", p.join(", "))
                } else {
                    p.join(", ")
                }
            })
            .collect();
        let v = if s.dimension == 2 {
            format!("({}, {})", s.advection, s.advection_y)
        } else {
            format!("{}", s.advection)
        };
        return format!(
            "{name}: d = {}, n = {} modes per axis (N = {}), v = {v}, K = {} intervals, m = {} actuator{}, ξ0 = {}, a_IC² = {}",
            s.dimension,
            s.modes,
            s.n_modes(),
            s.intervals,
            s.m(),
            if s.m() == 1 { "" } else { "s" },
            starts.join(", "),
            s.ic_norm_squared
        );
    }
    let starts: Vec<String> = s
        .actuators
        .iter()
        .map(|a| format!("{}", round9(a.start)))
        .collect();
    format!(
        "{name}: N = {} modes, K = {} intervals, m = {} actuator{}, ξ0 = {}, a_IC² = {}",
        s.modes,
        s.intervals,
        s.m(),
        if s.m() == 1 { "" } else { "s" },
        starts.join(", "),
        s.ic_norm_squared
    )
}

pub use diffusion_guidance::format::grid::round9;

/// The readable summary of one multistart.
pub fn summary(title: &str, ms: &Multistart, seconds: Option<f64>) -> String {
    let b = &ms.best;
    let mut t = String::new();
    let _ = writeln!(t, "{title}");
    let _ = writeln!(
        t,
        "  cost        {:.10} = PDE {:.10} + mobility {:.10}",
        b.cost.total, b.cost.pde, b.cost.mobility
    );
    let rel = if b.lambda_max != 0.0 {
        b.eigen_gap / b.lambda_max.abs()
    } else {
        f64::NAN
    };
    let _ = writeln!(
        t,
        "  λ_max       {:.10}   eigen-gap λ1 − λ2 = {:.4e} ({:.2e} relative)",
        b.lambda_max, b.eigen_gap, rel
    );
    let _ = writeln!(
        t,
        "  optimiser   {} iterations, {} evaluations, stopped by {}{}; best of {} starts{} (\"{}\")",
        b.iterations,
        b.evaluations,
        b.termination.as_str(),
        match (b.crossing, b.smoothed) {
            (true, true) => ", smoothing λ_max, then the crossing step",
            (true, false) => ", then the crossing step",
            (false, true) => ", after smoothing λ_max",
            (false, false) => "",
        },
        ms.runs.len(),
        match ms.runs.iter().filter(|r| r.image_of.is_some()).count() {
            0 => String::new(),
            k => format!(", {k} of them images of others by symmetry"),
        },
        b.start
    );
    if let Some(c) = &b.certificate {
        let _ = writeln!(
            t,
            "  certificate {}: multiplicity {}, stationarity {:.2e} ({:.1e} of {:.3e}; dual Y eigenvalues {})",
            if c.converged {
                "converged"
            } else {
                "NOT converged"
            },
            c.multiplicity,
            c.stationarity,
            c.relative,
            c.scale,
            dual_eigenvalues(&c.dual)
        );
    }
    let finals: Vec<String> = b
        .trajectory
        .last()
        .map(|r| r.iter().map(|x| format!("{x:.4}")).collect())
        .unwrap_or_default();
    let _ = writeln!(t, "  ξ(t_f)      {}", finals.join(", "));
    let minima: Vec<String> = ms
        .minima
        .iter()
        .map(|m| {
            let last: Vec<String> = m
                .trajectory
                .last()
                .map(|r| r.iter().map(|x| format!("{x:.4}")).collect())
                .unwrap_or_default();
            let image = m
                .image_of
                .as_ref()
                .map(|r| format!(", the image of \"{r}\" by symmetry"))
                .unwrap_or_default();
            format!(
                "{:.8} (ξ(t_f) = {}, from \"{}\"{image})",
                m.cost.total,
                last.join(", "),
                m.start
            )
        })
        .collect();
    let _ = writeln!(
        t,
        "  minima      {} distinct:\n                {}",
        ms.minima.len(),
        minima.join("\n                ")
    );
    if let Some(seconds) = seconds {
        let _ = writeln!(t, "  time        {seconds:.2} s");
    }
    t
}

/// The summary's line on the cost's discretisation errors (and, with `--converged`, the mode
/// counts solved).
/// (`dimension` 2 counts modes per axis: `modes` n, N = n².)
fn accuracy_line(e: &ErrorEstimate, tried: &[usize], dimension: usize) -> String {
    let rel = |x: f64| x / e.cost.abs();
    let (symbol, per) = if dimension == 2 {
        ("n", " per axis")
    } else {
        ("N", "")
    };
    let modes = match e.modes {
        Some(m) => format!(
            "modes ±{m:.1e} ({:.1e} relative, {symbol} → {}{per})",
            rel(m),
            e.refined_modes
        ),
        None => format!(
            "modes not estimated ({symbol} = {}{per} is the most)",
            e.refined_modes
        ),
    };
    let mut t = format!(
        "  accuracy    {modes}, time ±{:.1e} ({:.1e} relative)\n",
        e.time,
        rel(e.time)
    );
    if tried.len() > 1 {
        let list: Vec<String> = tried.iter().map(|n| n.to_string()).collect();
        let _ = writeln!(t, "  converged   modes {}{per}", list.join(" → "));
    }
    t
}

/// The start of `--warm-start PATH` ([`diffusion_guidance::io::result::warm_start`]), its
/// error naming the flag and the file.
fn warm_start(path: &str, s: &Scenario, known_ic: bool) -> CliResult<optimize::Start> {
    let input = input::read_json(Some(path), &[])?;
    diffusion_guidance::io::result::warm_start(&input.value, s, known_ic).map_err(|e| match e {
        diffusion_guidance::Error::InvalidField {
            field,
            problem,
            allowed,
        } if field == "warm_start" => CliError::Input(format!(
            "--warm-start {path}: {problem}; allowed: {allowed}"
        )),
        other => CliError::library(&format!("--warm-start {path}"), other),
    })
}

/// `solve`.
pub fn solve(a: &SolveArgs) -> CliResult<()> {
    let (name, s) = input::scenario(a.scenario.as_deref(), &a.edits.set)?;
    if let Some(out) = &a.out {
        input::check_output(out)?;
    }
    let criterion =
        optimize::criterion_for(&s, a.known_ic).map_err(|e| CliError::library(&name, e))?;
    let problem = if a.known_ic {
        "P1 (known initial condition)"
    } else {
        "AP (unknown initial condition, worst case)"
    };
    let t0 = Instant::now();
    let lib = |e| CliError::library(&name, e);
    // The library names the option's field (`max_iterations`); the CLI its flag.
    let stopping = Options::with_stopping(a.tolerance, a.max_iterations).map_err(|e| match e {
        diffusion_guidance::Error::InvalidField {
            field,
            problem,
            allowed,
        } => CliError::Input(format!(
            "--{}: {problem}; allowed: {allowed}",
            field.replace('_', "-")
        )),
        other => CliError::library("solve", other),
    })?;
    let options = Options {
        symmetry: !a.every_start,
        ..stopping
    };
    let warm = match &a.warm_start {
        Some(path) => vec![warm_start(path, &s, a.known_ic)?],
        None => Vec::new(),
    };
    if a.converged && !warm.is_empty() {
        return Err(CliError::Input(
            "--warm-start: not with --converged (each doubling of the modes solves anew)".into(),
        ));
    }
    let (s, ms, estimate, tried) = if a.converged {
        let c =
            accuracy::solve_converged(&s, a.known_ic, a.mode_tolerance, options).map_err(lib)?;
        (c.scenario, c.result, c.estimate, c.modes_tried)
    } else {
        let ms = optimize::solve(&s, criterion.clone(), &warm, options).map_err(lib)?;
        let e = accuracy::error_estimate(&s, &criterion, &ms.best.flat_guidance()).map_err(lib)?;
        let modes = s.modes;
        (s, ms, e, vec![modes])
    };
    let seconds = t0.elapsed().as_secs_f64();
    let mut text = format!("{}\n", describe_scenario(&name, &s));
    text += &summary(&format!("problem {problem}"), &ms, Some(seconds));
    text += &accuracy_line(&estimate, &tried, s.dimension);
    let to_stdout = a.out.as_deref().is_some_and(|p| p.as_os_str() == "-");
    if let Some(out) = &a.out {
        let extra = json!({
            "error_estimate": estimate,
            "provenance": diffusion_guidance::io::result::provenance(&s, &options, seconds),
        });
        let json = diffusion_guidance::io::result::result_json(&s, &ms, seconds, Some(extra));
        input::write_output(out, &json)?;
        if !to_stdout {
            text += &format!("  wrote       {}\n", out.display());
        }
    }
    if to_stdout {
        input::print_stderr(&text);
    } else {
        input::print_stdout(&text);
    }
    Ok(())
}

/// `compare`.
pub fn compare(a: &CompareArgs) -> CliResult<()> {
    let (name, s) = input::scenario(a.scenario.as_deref(), &a.edits.set)?;
    if let Some(out) = &a.out {
        input::check_output(out)?;
    }
    let t0 = Instant::now();
    let (ap, p1) =
        analysis::compare(&s, Options::default()).map_err(|e| CliError::library(&name, e))?;
    let seconds = t0.elapsed().as_secs_f64();
    let gap = ap.best.cost.total - p1.best.cost.total;
    let relative = gap / ap.best.cost.total.abs();
    let mut text = format!("{}\n", describe_scenario(&name, &s));
    text += &summary("AP (unknown initial condition, worst case)", &ap, None);
    text += &summary(
        "P1 (known initial condition: AP's worst case a_IC·v)",
        &p1,
        None,
    );
    text += &format!(
        "V(AP) = {:.10}   V(P1) = {:.10}   gap V(AP) − V(P1) = {:.4e} ({:.3e} relative)   {seconds:.2} s\n",
        ap.best.cost.total, p1.best.cost.total, gap, relative
    );
    let to_stdout = a.out.as_deref().is_some_and(|p| p.as_os_str() == "-");
    if let Some(out) = &a.out {
        let mut p1_scenario = s.clone();
        p1_scenario.initial_condition = Some(diffusion_guidance::InitialCondition::Coefficients(
            ap.best.worst_case_ic.clone(),
        ));
        let mut apv = result_value(&s, &ap, f64::NAN, None);
        let mut p1v = result_value(&p1_scenario, &p1, f64::NAN, None);
        for v in [&mut apv, &mut p1v] {
            if let Some(o) = v.as_object_mut() {
                o.remove("seconds");
                o.remove("provenance");
            }
        }
        let v = json!({
            "scenario": scenario_value(&s),
            "ap": apv,
            "p1": p1v,
            "v_ap": ap.best.cost.total,
            "v_p1": p1.best.cost.total,
            "gap": gap,
            "relative_gap": relative,
            "seconds": seconds,
            "provenance": diffusion_guidance::io::result::provenance(&s, &Options::default(), seconds),
        });
        let json = serde_json::to_string_pretty(&v).expect("a result serialises");
        input::write_output(out, &(json + "\n"))?;
        if !to_stdout {
            text += &format!("wrote {}\n", out.display());
        }
    }
    if to_stdout {
        input::print_stderr(&text);
    } else {
        input::print_stdout(&text);
    }
    Ok(())
}

/// The eigenvalues of the certificate's dual matrix Y, largest first (how the worst case
/// spreads over the top eigenspace).
fn dual_eigenvalues(y: &[Vec<f64>]) -> String {
    let r = y.len();
    let m = nalgebra::DMatrix::from_fn(r, r, |a, b| y[a][b]);
    let mut v: Vec<f64> = m.symmetric_eigen().eigenvalues.iter().copied().collect();
    v.sort_by(|a, b| b.total_cmp(a));
    v.iter()
        .map(|x| format!("{x:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}
