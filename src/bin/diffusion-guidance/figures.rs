//! `figures`: the paper's Figures 1–3, recomputed and drawn as SVG.
//!
//! - Fig. 1: V(AP) and V(P1) against ξ0 for each a_IC² (the sweep), and a second panel with
//!   the gap V(AP) − V(P1) on its own, magnified, axis.
//! - Fig. 2: ‖Z(t)‖ and ξ(t) at ξ0 = 0.5 for AP and P1 and each a_IC²; both closed loops
//!   start from AP's worst-case initial condition a_IC·v, the one P1 is solved for.
//! - Fig. 3: z(x, t) under AP's control and guidance at ξ0 = 0.5 (the first a_IC²) as a heat
//!   map with the actuator's path, the control amplitude u(t) beside it, and a colour bar.
//!
//! A 2D scenario gets its own three panels instead ([`figures_2d`]).

use std::time::Instant;

use diffusion_guidance::analysis;
use diffusion_guidance::analysis::simulate::{simulate, Simulation};
use diffusion_guidance::model::galerkin;
use diffusion_guidance::optimize::{Options, Solution};

use crate::cli::{CliError, CliResult, FiguresArgs};
use crate::figures_2d;
use crate::input;
use crate::panel::{norm_axes, palette, range, right_time_axes, write, wrote_line};
use crate::report::round9;
use crate::svg::{colour_bar, legend_row, Axes, Marker, Style, Svg, Ticks};
use crate::sweep::{self, Row};

/// The solutions and closed loops at ξ0 = `at` for one a_IC².
struct Case {
    aic2: f64,
    ap: Solution,
    sim_ap: Simulation,
    sim_p1: Simulation,
}

/// Formats a_IC² for a legend.
fn aic2_label(a: f64) -> String {
    format!("a_IC² = {}", round9(a))
}

/// The rows of one a_IC² value, by ξ0; the a_IC² values in order of appearance.
fn groups(rows: &[Row]) -> Vec<(f64, Vec<Row>)> {
    let mut out: Vec<(f64, Vec<Row>)> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|(a, _)| *a == r.aic2) {
            Some((_, v)) => v.push(r.clone()),
            None => out.push((r.aic2, vec![r.clone()])),
        }
    }
    for (_, v) in &mut out {
        v.sort_by(|a, b| a.xi0.total_cmp(&b.xi0));
    }
    out
}

/// Fig. 1.
fn fig1(rows: &[Row]) -> String {
    let (w, h) = (860.0, 860.0);
    let mut svg = Svg::new(w, h);
    svg.heading("Fig. 1: optimal costs of (AP) and (P1) against the initial position ξ0");
    let g = groups(rows);
    let (x0, x1) = range(rows.iter().map(|r| r.xi0));
    let xr = Ticks::padded_range(x0, x1, 8);
    let xt = Ticks::nice(xr.0, xr.1, 8);

    let (ylo, yhi) = range(rows.iter().flat_map(|r| [r.v_ap, r.v_p1]));
    let pad = 0.04 * (yhi - ylo).max(1e-12);
    let yr = Ticks::padded_range((ylo - pad).max(0.0), yhi + pad, 8);
    let top = Axes {
        left: 100.0,
        top: 75.0,
        width: 720.0,
        height: 420.0,
        x: xr,
        y: yr,
    };
    let yt = Ticks::nice(yr.0, yr.1, 8);
    top.title(&mut svg, "V(AP) (solid) and V(P1) (dashed)");
    top.draw(&mut svg, &xt, &yt, "initial position ξ0", "optimal cost");
    let mut legend = Vec::new();
    for (i, (a, v)) in g.iter().enumerate() {
        let ap = Style::solid(palette(i), 2.2).with_marker(Marker::Circle);
        let p1 = Style::dashed(palette(i), 2.2).with_marker(Marker::Square);
        top.series(
            &mut svg,
            &v.iter().map(|r| (r.xi0, r.v_ap)).collect::<Vec<_>>(),
            &ap,
        );
        top.series(
            &mut svg,
            &v.iter().map(|r| (r.xi0, r.v_p1)).collect::<Vec<_>>(),
            &p1,
        );
        legend.push((ap, format!("V(AP), {}", aic2_label(*a))));
        legend.push((p1, format!("V(P1), {}", aic2_label(*a))));
    }
    top.legend(&mut svg, &legend, "w");

    let (glo, ghi) = range(rows.iter().map(|r| r.v_ap - r.v_p1));
    let gpad = 0.06 * (ghi - glo).max(1e-12);
    // The gap is ≥ 0 up to rounding: start the axis at 0 unless it is clearly negative.
    let glo = if glo > -1e-6 * ghi.abs().max(1e-300) {
        0.0
    } else {
        glo - gpad
    };
    let gr = Ticks::padded_range(glo, ghi + gpad, 5);
    let bottom = Axes {
        left: 100.0,
        top: 600.0,
        width: 720.0,
        height: 180.0,
        x: xr,
        y: gr,
    };
    let gt = Ticks::nice(gr.0, gr.1, 5);
    bottom.title(
        &mut svg,
        "The gap V(AP) − V(P1) ≥ 0 on a magnified vertical axis",
    );
    bottom.draw(&mut svg, &xt, &gt, "initial position ξ0", "V(AP) − V(P1)");
    let mut legend = Vec::new();
    for (i, (a, v)) in g.iter().enumerate() {
        let st = Style::solid(palette(i), 2.2).with_marker(Marker::Circle);
        bottom.series(
            &mut svg,
            &v.iter()
                .map(|r| (r.xi0, r.v_ap - r.v_p1))
                .collect::<Vec<_>>(),
            &st,
        );
        legend.push((st, aic2_label(*a)));
    }
    bottom.legend(&mut svg, &legend, "nw");
    svg.text(
        w / 2.0,
        h - 18.0,
        12.0,
        "middle",
        "P1 is solved at AP's worst-case initial condition a_IC·v for each ξ0; V(P1) ≤ V(AP) (the paper's suboptimality).",
        None,
        None,
    );
    svg.finish()
}

/// Fig. 2.
fn fig2(cases: &[Case], at: f64) -> String {
    let (w, h) = (1140.0, 560.0);
    let mut svg = Svg::new(w, h);
    svg.heading(&format!(
        "Fig. 2: norm of the PDE state and the optimal trajectory, ξ0 = {}",
        round9(at)
    ));
    let tf = cases
        .first()
        .and_then(|c| c.sim_ap.times.last().copied())
        .unwrap_or(1.0);
    let xt = Ticks::nice(0.0, tf, 5);
    let norms = range(
        cases
            .iter()
            .flat_map(|c| c.sim_ap.norms.iter().chain(&c.sim_p1.norms).copied()),
    );
    let left = norm_axes(&mut svg, &xt, tf, norms.1);
    let pos = range(cases.iter().flat_map(|c| {
        c.sim_ap
            .positions
            .iter()
            .chain(&c.sim_p1.positions)
            .flatten()
            .copied()
    }));
    let pr = (pos.0.min(0.0), pos.1.max(1.0));
    let right = right_time_axes(&mut svg, &xt, tf, pr, "ξ(t)", "actuator position ξ(t)");
    let mut legend = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        let ap = Style::solid(palette(i), 2.2);
        let p1 = Style::dashed(palette(i), 2.2);
        for (sim, st) in [(&c.sim_ap, &ap), (&c.sim_p1, &p1)] {
            let pts: Vec<(f64, f64)> = sim
                .times
                .iter()
                .copied()
                .zip(sim.norms.iter().copied())
                .collect();
            left.series(&mut svg, &pts, st);
            let m = sim.positions.first().map_or(0, Vec::len);
            for k in 0..m {
                let pts: Vec<(f64, f64)> = sim
                    .times
                    .iter()
                    .zip(&sim.positions)
                    .map(|(&t, p)| (t, p[k]))
                    .collect();
                right.series(&mut svg, &pts, st);
            }
        }
        legend.push((ap, format!("AP, {}", aic2_label(c.aic2))));
        legend.push((p1, format!("P1, {}", aic2_label(c.aic2))));
    }
    legend_row(&mut svg, &legend, w / 2.0, 505.0);
    svg.text(
        w / 2.0,
        h - 20.0,
        12.5,
        "middle",
        "Closed loops under the optimal feedback from AP's worst-case initial condition a_IC·v (for both AP's and P1's guidance).",
        None,
        None,
    );
    svg.finish()
}

/// Fig. 3.
fn fig3(case: &Case, at: f64) -> String {
    let sim = &case.sim_ap;
    let (w, h) = (1040.0, 660.0);
    let mut svg = Svg::new(w, h);
    svg.heading(&format!(
        "Fig. 3: the PDE state z(x, t) under the control and guidance of (AP), ξ0 = {}, {}",
        round9(at),
        aic2_label(case.aic2)
    ));
    let tf = sim.times.last().copied().unwrap_or(1.0);
    // The field as an image of NX × NT cells, sampled at the cell centres (z is linear in
    // the state, which is interpolated linearly between the Riccati grid's times) and
    // embedded as a PNG, which viewers smooth when they scale it.
    const NX: usize = 160;
    const NT: usize = 160;
    let xs: Vec<f64> = (0..NX).map(|j| (j as f64 + 0.5) / NX as f64).collect();
    let steps = sim.times.len() - 1;
    let field: Vec<Vec<f64>> = (0..NT)
        .rev()
        .map(|r| {
            let t = (r as f64 + 0.5) / NT as f64 * tf;
            let u = (t / tf * steps as f64).clamp(0.0, steps as f64);
            let j = (u.floor() as usize).min(steps.saturating_sub(1));
            let f = u - j as f64;
            let (a, b) = (&sim.states[j], &sim.states[(j + 1).min(steps)]);
            let z: Vec<f64> = a.iter().zip(b).map(|(p, q)| p + f * (q - p)).collect();
            galerkin::field(&z, &xs)
        })
        .collect();
    // The colour scale covers every value on the Riccati grid, not only the samples.
    let grid: Vec<f64> = (0..=200).map(|j| j as f64 / 200.0).collect();
    let zmax = sim
        .states
        .iter()
        .flat_map(|z| galerkin::field(z, &grid))
        .chain(field.iter().flatten().copied())
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-300);
    let zlim = zmax;
    let heat = Axes {
        left: 80.0,
        top: 75.0,
        width: 560.0,
        height: 480.0,
        x: (0.0, 1.0),
        y: (0.0, tf),
    };
    heat.heatmap(&mut svg, &field, zlim);
    heat.title(&mut svg, "z(x, t) and the actuator's position ξ(t) (black)");
    heat.draw_frame(
        &mut svg,
        &Ticks::nice(0.0, 1.0, 5),
        &Ticks::nice(0.0, tf, 5),
        "position x",
        "time t",
        false,
    );
    let m = sim.positions.first().map_or(0, Vec::len);
    for k in 0..m {
        let path: Vec<(f64, f64)> = sim
            .times
            .iter()
            .zip(&sim.positions)
            .map(|(&t, p)| (p[k], t))
            .collect();
        heat.series(&mut svg, &path, &Style::solid("#ffffff", 5.0));
        heat.series(&mut svg, &path, &Style::solid("#111111", 2.2));
    }

    // The control amplitude against the same time axis.
    let ur = range(sim.controls.iter().flatten().copied());
    let ur = Ticks::padded_range(ur.0.min(0.0), ur.1.max(0.0), 3);
    let side = Axes {
        left: 690.0,
        top: 75.0,
        width: 170.0,
        height: 480.0,
        x: ur,
        y: (0.0, tf),
    };
    side.title(&mut svg, "control u(t)");
    side.draw(
        &mut svg,
        &Ticks::nice(ur.0, ur.1, 3),
        &Ticks::nice(0.0, tf, 5),
        "amplitude u",
        "",
    );
    svg.line(
        side.sx(0.0),
        side.top,
        side.sx(0.0),
        side.top + side.height,
        "#888888",
        1.0,
    );
    for k in 0..m {
        let pts: Vec<(f64, f64)> = sim
            .times
            .iter()
            .zip(&sim.controls)
            .map(|(&t, u)| (u[k], t))
            .collect();
        side.series(&mut svg, &pts, &Style::solid(palette(k + 3), 2.2));
    }

    colour_bar(&mut svg, 930.0, 75.0, 20.0, 480.0, zlim, "z(x, t)");
    svg.text(
        w / 2.0,
        h - 30.0,
        12.5,
        "middle",
        &format!(
            "From AP's worst-case initial condition a_IC·v; ‖Z(0)‖ = {:.3}, ‖Z(t_f)‖ = {:.3}; closed-loop cost {:.6} (V(AP) = {:.6} with the mobility cost).",
            sim.norms.first().copied().unwrap_or(f64::NAN),
            sim.norms.last().copied().unwrap_or(f64::NAN),
            sim.cost,
            case.ap.cost.total
        ),
        None,
        None,
    );
    svg.finish()
}

/// `figures`.
pub fn run(a: &FiguresArgs) -> CliResult<()> {
    let t0 = Instant::now();
    let (name, base) = input::scenario(a.scenario.as_deref(), &a.edits.set)?;
    if base.dimension == 2 {
        return figures_2d::run(a, &name, &base, t0);
    }
    sweep::check_base(&name, &base)?;
    // Validate every point (and read a given CSV) before the first solve.
    let mut at_points = Vec::new();
    for &aic2 in &a.aic2.0 {
        at_points.push((
            aic2,
            sweep::point_scenario(
                &base,
                &diffusion_guidance::format::grid::Point {
                    xi0: a.at,
                    yi0: None,
                    aic2,
                },
            )?,
        ));
    }
    let given = match &a.from_csv {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| CliError::Input(format!("cannot read {}: {e}", p.display())))?;
            Some(sweep::parse_csv(&p.display().to_string(), &text)?)
        }
        None => None,
    };
    let csv_path = a.csv.clone().unwrap_or_else(|| a.out_dir.join("sweep.csv"));
    std::fs::create_dir_all(&a.out_dir).map_err(|e| CliError::write(&a.out_dir, e))?;
    let mut wrote = Vec::new();
    let rows = match given {
        Some(rows) => rows,
        None => {
            input::check_output(&csv_path)?;
            let rows = sweep::compute(&base, &a.xi0.0, &a.aic2.0, sweep::cores())?;
            input::write_output(&csv_path, &diffusion_guidance::io::csv::sweep(&rows))?;
            wrote.push(csv_path.clone());
            rows
        }
    };
    wrote.push(write(&a.out_dir, "fig1.svg", &fig1(&rows))?);

    let mut cases = Vec::new();
    for (aic2, s) in at_points {
        let what = format!("ξ0 = {}, a_IC² = {aic2}", a.at);
        let lib = |e| CliError::library(&what, e);
        let (ap, p1) = analysis::compare(&s, Options::default()).map_err(lib)?;
        let z0 = ap.best.worst_case_ic.clone();
        let sim_ap = simulate(&s, &ap.best.flat_guidance(), &z0, 101).map_err(lib)?;
        let sim_p1 = simulate(&s, &p1.best.flat_guidance(), &z0, 101).map_err(lib)?;
        input::print_stderr(&format!(
            "figures: ξ0 = {}, a_IC² = {aic2}: V(AP) = {:.8}, V(P1) = {:.8}\n",
            a.at, ap.best.cost.total, p1.best.cost.total
        ));
        cases.push(Case {
            aic2,
            ap: ap.best,
            sim_ap,
            sim_p1,
        });
    }
    wrote.push(write(&a.out_dir, "fig2.svg", &fig2(&cases, a.at))?);
    wrote.push(write(&a.out_dir, "fig3.svg", &fig3(&cases[0], a.at))?);
    wrote_line(&wrote, t0);
    Ok(())
}
