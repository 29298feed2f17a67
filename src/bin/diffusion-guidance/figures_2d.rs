//! `figures` on a 2D scenario: AP solved on the scenario as it is (its starts, its a_IC², any
//! number of actuators; the multistart of `solve`), its closed loop from the worst-case initial
//! condition a_IC·v, and three panels:
//!
//! - [`PATHS`]: the actuators' paths over the unit square, with their footprints (squares of
//!   half side w) at the start, at t_f/4, t_f/2, 3t_f/4 and at the end, over the worst-case
//!   z0(x, y) as a heat map.
//! - [`FIELD`]: the closed-loop field z(x, y, t) at t = 0, t_f/4, t_f/2, t_f (the nearest steps
//!   of the Riccati grid) on one colour scale, with each actuator's footprint at that time.
//! - [`NORM`]: ‖Z(t)‖ of the closed loop, and the distance each actuator has travelled.
//!
//! Beside them [`RESULT`], the AP result they draw (the file `solve --out` writes), so that
//! `simulate` gives the closed loop's numbers without solving again.

use std::path::PathBuf;
use std::time::Instant;

use diffusion_guidance::analysis::simulate::{simulate, Simulation};
use diffusion_guidance::format::grid::{Grid, DEFAULT_AIC2, DEFAULT_XI0};
use diffusion_guidance::io::result::result_json;
use diffusion_guidance::model::galerkin;
use diffusion_guidance::optimize::{self, Options, Solution};
use diffusion_guidance::Scenario;

use crate::cli::{CliError, CliResult, FiguresArgs, DEFAULT_AT};
use crate::input;
use crate::panel::{norm_axes, palette, range, right_time_axes, write, wrote_line};
use crate::report::round9;
use crate::svg::{colour_bar, legend_row, Axes, Marker, Style, Svg, Ticks};

/// The paths panel's file.
pub const PATHS: &str = "fig2d-paths.svg";
/// The field snapshots' file.
pub const FIELD: &str = "fig2d-field.svg";
/// The ‖Z(t)‖ and distance panel's file.
pub const NORM: &str = "fig2d-norm.svg";
/// The result drawn.
pub const RESULT: &str = "fig2d-result.json";

/// The snapshots' times, as fractions of t_f, with their names.
const SNAPSHOTS: [(f64, &str); 4] = [(0.0, ""), (0.25, "t_f/4"), (0.5, "t_f/2"), (1.0, "t_f")];
/// Where the paths panel draws footprints between the start and the end, as fractions of t_f.
const FOOTPRINTS: [f64; 3] = [0.25, 0.5, 0.75];
/// Cells per axis of the paths panel's heat map, and of each snapshot's.
const CELLS: usize = 160;
const SNAPSHOT_CELLS: usize = 120;

/// The field of the N = n² coefficients `z` on `cells` × `cells` cell centres of the square,
/// rows from the top (y near 1) down, each from x near 0: the order of [`Axes::heatmap`].
fn heat_rows(s: &Scenario, z: &[f64], cells: usize) -> Vec<Vec<f64>> {
    let xs: Vec<f64> = (0..cells)
        .map(|j| (j as f64 + 0.5) / cells as f64)
        .collect();
    let ys: Vec<f64> = xs.iter().rev().copied().collect();
    galerkin::field_2d(z, s.modes, &xs, &ys)
}

/// The largest |value| (at least 1e-300, a colour scale's half range).
fn max_abs<'a>(values: impl Iterator<Item = &'a f64>) -> f64 {
    values.fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300)
}

/// The step of the closed loop's time grid nearest to `fraction`·t_f.
fn step_at(sim: &Simulation, fraction: f64) -> usize {
    let steps = sim.times.len() - 1;
    ((fraction * steps as f64).round() as usize).min(steps)
}

/// Actuator `i`'s position at step `j`.
fn position(sim: &Simulation, j: usize, i: usize) -> (f64, f64) {
    (sim.positions[j][2 * i], sim.positions[j][2 * i + 1])
}

/// A time for a title: at most four decimals.
fn time_label(t: f64) -> String {
    format!("{}", round9((t * 1e4).round() / 1e4))
}

/// The square [0, 1]² as a plot area.
fn square(left: f64, top: f64, size: f64) -> Axes {
    Axes {
        left,
        top,
        width: size,
        height: size,
        x: (0.0, 1.0),
        y: (0.0, 1.0),
    }
}

/// Actuator i's footprint centred at `(x, y)`: the square of half side w (clipped to the
/// frame), stroked over a white halo so that it shows on any colour.
fn footprint(ax: &Axes, svg: &mut Svg, (x, y): (f64, f64), w: f64, style: &Style) {
    let halo = Style {
        width: style.width + 2.0,
        ..Style::solid("#ffffff", 0.0)
    };
    for st in [&halo, style] {
        ax.rect(svg, (x - w, x + w), (y - w, y + w), st);
    }
}

/// Actuator i's number beside its position `(x, y)` (for a team of more than one).
fn number(ax: &Axes, svg: &mut Svg, (x, y): (f64, f64), i: usize) {
    svg.text(
        ax.sx(x) + 7.0,
        ax.sy(y) - 7.0,
        14.0,
        "start",
        &format!("{}", i + 1),
        None,
        Some("bold"),
    );
}

/// [`PATHS`].
fn paths(s: &Scenario, ap: &Solution, sim: &Simulation) -> String {
    let (w, h) = (820.0, 730.0);
    let mut svg = Svg::new(w, h);
    svg.heading(&format!(
        "The actuators' paths under the guidance of (AP) over the worst-case z0, a_IC² = {}",
        round9(s.ic_norm_squared)
    ));
    let sq = square(90.0, 75.0, 540.0);
    let z0 = heat_rows(s, &ap.worst_case_ic, CELLS);
    let zlim = max_abs(z0.iter().flatten());
    sq.heatmap(&mut svg, &z0, zlim);
    sq.title(&mut svg, "worst-case z0(x, y) and the paths ξ_i(t)");
    let ticks = Ticks::nice(0.0, 1.0, 5);
    sq.draw_frame(&mut svg, &ticks, &ticks, "position x", "position y", false);
    let start = Style::solid("#111111", 1.8);
    let end = Style::dashed("#111111", 1.8);
    let between = Style {
        dash: Some("2 3".into()),
        ..Style::solid("#111111", 1.2)
    };
    let m = s.m();
    for i in 0..m {
        let half = s.actuators[i].half_width;
        let path: Vec<(f64, f64)> = (0..sim.times.len()).map(|j| position(sim, j, i)).collect();
        svg.raw(&format!("<g id=\"actuator-{}\">", i + 1));
        sq.series(&mut svg, &path, &Style::solid("#ffffff", 5.0));
        sq.series(&mut svg, &path, &Style::solid("#111111", 2.2));
        for &f in &FOOTPRINTS {
            footprint(
                &sq,
                &mut svg,
                position(sim, step_at(sim, f), i),
                half,
                &between,
            );
        }
        let (first, last) = (path[0], path[path.len() - 1]);
        footprint(&sq, &mut svg, first, half, &start);
        footprint(&sq, &mut svg, last, half, &end);
        sq.markers(
            &mut svg,
            &[first],
            &start.clone().with_marker(Marker::Circle),
        );
        sq.markers(&mut svg, &[last], &end.clone().with_marker(Marker::Square));
        if m > 1 {
            number(&sq, &mut svg, first, i);
        }
        svg.raw("</g>");
    }
    colour_bar(&mut svg, 700.0, 75.0, 20.0, 540.0, zlim, "z0(x, y)");
    let legend = [
        (
            start.clone().with_marker(Marker::Circle),
            "start and its footprint".to_string(),
        ),
        (
            between,
            format!(
                "footprints at t / t_f = {}",
                FOOTPRINTS.map(|f| f.to_string()).join(", ")
            ),
        ),
        (
            end.clone().with_marker(Marker::Square),
            "end, t = t_f".to_string(),
        ),
    ];
    legend_row(&mut svg, &legend, w / 2.0, 682.0);
    svg.text(
        w / 2.0,
        h - 16.0,
        12.5,
        "middle",
        &format!(
            "V(AP) = {:.6} (λ_max = {:.6}); the footprints are squares of half side w, clipped to the square.",
            ap.cost.total, ap.lambda_max
        ),
        None,
        None,
    );
    svg.finish()
}

/// [`FIELD`].
fn field(s: &Scenario, sim: &Simulation) -> String {
    let (size, gap, left) = (270.0, 64.0, 80.0);
    let n = SNAPSHOTS.len() as f64;
    let bar_x = left + n * (size + gap) - 24.0;
    let (w, h) = (bar_x + 90.0, 450.0);
    let mut svg = Svg::new(w, h);
    svg.heading(
        "The PDE state z(x, y, t) under the control and guidance of (AP), from the worst-case z0",
    );
    let steps: Vec<usize> = SNAPSHOTS.iter().map(|&(f, _)| step_at(sim, f)).collect();
    let fields: Vec<Vec<Vec<f64>>> = steps
        .iter()
        .map(|&j| heat_rows(s, &sim.states[j], SNAPSHOT_CELLS))
        .collect();
    let zlim = max_abs(fields.iter().flatten().flatten());
    let ticks = Ticks::nice(0.0, 1.0, 4);
    let mark = Style::solid("#111111", 1.6);
    for (k, ((&j, rows), (_, name))) in steps.iter().zip(&fields).zip(SNAPSHOTS).enumerate() {
        let sq = square(left + k as f64 * (size + gap), 80.0, size);
        svg.raw(&format!(
            "<g class=\"snapshot\" data-t=\"{}\">",
            sim.times[j]
        ));
        sq.heatmap(&mut svg, rows, zlim);
        let t = time_label(sim.times[j]);
        let title = if name.is_empty() {
            format!("t = {t}")
        } else {
            format!("t = {t} ({name})")
        };
        sq.title(&mut svg, &title);
        let ylabel = if k == 0 { "position y" } else { "" };
        sq.draw_frame(&mut svg, &ticks, &ticks, "position x", ylabel, false);
        for i in 0..s.m() {
            let p = position(sim, j, i);
            footprint(&sq, &mut svg, p, s.actuators[i].half_width, &mark);
            sq.markers(&mut svg, &[p], &mark.clone().with_marker(Marker::Circle));
            if s.m() > 1 {
                number(&sq, &mut svg, p, i);
            }
        }
        svg.raw("</g>");
    }
    colour_bar(&mut svg, bar_x, 80.0, 20.0, size, zlim, "z(x, y, t)");
    svg.text(
        w / 2.0,
        h - 22.0,
        12.5,
        "middle",
        &format!(
            "One colour scale for every snapshot (|z| ≤ {zlim:.3}); black: each actuator's position and footprint at that time. ‖Z(0)‖ = {:.3}, ‖Z(t_f)‖ = {:.3}.",
            sim.norms.first().copied().unwrap_or(f64::NAN),
            sim.norms.last().copied().unwrap_or(f64::NAN),
        ),
        None,
        None,
    );
    svg.finish()
}

/// The distance actuator `i` has travelled by each step: the length of its path through the
/// closed loop's time grid.
fn travelled(sim: &Simulation, i: usize) -> Vec<f64> {
    let mut d = 0.0;
    (0..sim.times.len())
        .map(|j| {
            if j > 0 {
                let (a, b) = (position(sim, j - 1, i), position(sim, j, i));
                d += (b.0 - a.0).hypot(b.1 - a.1);
            }
            d
        })
        .collect()
}

/// [`NORM`].
fn norm(s: &Scenario, sim: &Simulation) -> String {
    let (w, h) = (1140.0, 560.0);
    let mut svg = Svg::new(w, h);
    svg.heading("The norm of the PDE state and the distance travelled under (AP)");
    let tf = sim.times.last().copied().unwrap_or(1.0);
    let xt = Ticks::nice(0.0, tf, 5);
    let left = norm_axes(&mut svg, &xt, tf, range(sim.norms.iter().copied()).1);
    let pts: Vec<(f64, f64)> = sim
        .times
        .iter()
        .copied()
        .zip(sim.norms.iter().copied())
        .collect();
    svg.raw("<g id=\"norm\">");
    left.series(&mut svg, &pts, &Style::solid(palette(0), 2.2));
    svg.raw("</g>");

    let distances: Vec<Vec<f64>> = (0..s.m()).map(|i| travelled(sim, i)).collect();
    let dmax = range(distances.iter().flatten().copied()).1;
    let dr = Ticks::padded_range(0.0, dmax.max(1e-3) * 1.03, 5);
    let right = right_time_axes(
        &mut svg,
        &xt,
        tf,
        dr,
        "distance travelled",
        "distance ∫₀ᵗ |ξ_i′(s)| ds",
    );
    let mut legend = vec![(Style::solid(palette(0), 2.2), "‖Z(t)‖".to_string())];
    for (i, d) in distances.iter().enumerate() {
        let st = Style::solid(palette(i + 1), 2.2);
        let pts: Vec<(f64, f64)> = sim.times.iter().copied().zip(d.iter().copied()).collect();
        svg.raw(&format!("<g id=\"distance-{}\">", i + 1));
        right.series(&mut svg, &pts, &st);
        svg.raw("</g>");
        legend.push((st, format!("actuator {}", i + 1)));
    }
    legend_row(&mut svg, &legend, w / 2.0, 505.0);
    svg.text(
        w / 2.0,
        h - 20.0,
        12.5,
        "middle",
        &format!(
            "Closed loop under AP's optimal feedback from its worst-case initial condition a_IC·v; cost {:.6} (Riccati prediction {:.6}).",
            sim.cost, sim.predicted_cost
        ),
        None,
        None,
    );
    svg.finish()
}

/// Refuses the options that only the 1D figures use (the sweep's and Figs. 2–3's).
fn check_options(a: &FiguresArgs, name: &str) -> CliResult<()> {
    let default = |text: &str, parse: fn(&str) -> Result<Grid, String>| {
        parse(text).expect("the default grid parses")
    };
    let given = [
        ("--csv", a.csv.is_some()),
        ("--from-csv", a.from_csv.is_some()),
        ("--xi0", a.xi0 != default(DEFAULT_XI0, Grid::parse_xi0)),
        ("--aic2", a.aic2 != default(DEFAULT_AIC2, Grid::parse_aic2)),
        ("--at", a.at != DEFAULT_AT),
    ];
    match given.iter().find(|(_, g)| *g) {
        Some((flag, _)) => Err(CliError::Input(format!(
            "{flag}: given with a 2D scenario ({name}); allowed: only for a 1D scenario's Figs. 1–3 (the 2D panels solve the scenario's own starts and a_IC², without a sweep)"
        ))),
        None => Ok(()),
    }
}

/// `figures` on a 2D scenario.
pub fn run(a: &FiguresArgs, name: &str, s: &Scenario, t0: Instant) -> CliResult<()> {
    check_options(a, name)?;
    std::fs::create_dir_all(&a.out_dir).map_err(|e| CliError::write(&a.out_dir, e))?;
    let lib = |e| CliError::library(name, e);
    let criterion = optimize::criterion_for(s, false).map_err(lib)?;
    let solved = Instant::now();
    let ms = optimize::solve(s, criterion, &[], Options::default()).map_err(lib)?;
    let seconds = solved.elapsed().as_secs_f64();
    let ap = &ms.best;
    // The smallest field grid: the panels sample the states themselves.
    let sim = simulate(s, &ap.flat_guidance(), &ap.worst_case_ic, 2).map_err(lib)?;
    input::print_stderr(&format!(
        "figures: {name}: V(AP) = {:.8}; closed loop ‖Z(0)‖ = {:.6} → ‖Z(t_f)‖ = {:.6}\n",
        ap.cost.total,
        sim.norms.first().copied().unwrap_or(f64::NAN),
        sim.norms.last().copied().unwrap_or(f64::NAN),
    ));
    let mut wrote: Vec<PathBuf> = Vec::new();
    for (file, text) in [
        (RESULT, result_json(s, &ms, seconds, None)),
        (PATHS, paths(s, ap, &sim)),
        (FIELD, field(s, &sim)),
        (NORM, norm(s, &sim)),
    ] {
        wrote.push(write(&a.out_dir, file, &text)?);
    }
    wrote_line(&wrote, t0);
    Ok(())
}
