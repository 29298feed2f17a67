//! What the figures share (`figures.rs` for the paper's Figs. 1–3, `figures_2d.rs` for the
//! square's panels): the palette, a value range, the pair of time panels (‖Z(t)‖ and a time
//! series beside it), writing a figure and the closing line.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::cli::{CliError, CliResult};
use crate::input;
use crate::progress::clock;
use crate::svg::{Axes, Svg, Ticks};

/// Colours of the a_IC² values (1D) or the actuators (2D), in order.
const PALETTE: [&str; 6] = [
    "#1f5fa8", "#c8332c", "#2a8c3f", "#7d4ea3", "#d47b12", "#444444",
];

/// The `i`-th colour of [`PALETTE`], cycling.
pub fn palette(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// The range of the values, or (0, 1) when there are none.
pub fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if lo.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

/// The left of the two time panels of Fig. 2 and the 2D norm figure (a 1140-wide canvas):
/// ‖Z(t)‖ over [0, t_f] with the time ticks `xt`, up to `norm_max`, drawn with its title and
/// labels.
pub(crate) fn norm_axes(svg: &mut Svg, xt: &Ticks, tf: f64, norm_max: f64) -> Axes {
    let nr = Ticks::padded_range(0.0, norm_max * 1.03, 6);
    let left = Axes {
        left: 90.0,
        top: 75.0,
        width: 440.0,
        height: 360.0,
        x: (0.0, tf),
        y: nr,
    };
    left.title(svg, "‖Z(t)‖");
    left.draw(
        svg,
        xt,
        &Ticks::nice(nr.0, nr.1, 6),
        "time t",
        "norm of the PDE state ‖Z(t)‖",
    );
    left
}

/// The right of the two time panels beside [`norm_axes`]: `y` over [0, t_f].
pub(crate) fn right_time_axes(
    svg: &mut Svg,
    xt: &Ticks,
    tf: f64,
    y: (f64, f64),
    title: &str,
    label: &str,
) -> Axes {
    let right = Axes {
        left: 660.0,
        top: 75.0,
        width: 440.0,
        height: 360.0,
        x: (0.0, tf),
        y,
    };
    right.title(svg, title);
    right.draw(svg, xt, &Ticks::nice(y.0, y.1, 5), "time t", label);
    right
}

/// Writes `text` to `dir`/`name`.
pub fn write(dir: &Path, name: &str, text: &str) -> CliResult<PathBuf> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| CliError::write(&path, e))?;
    Ok(path)
}

/// The closing line: the files written and the time since `t0`.
pub fn wrote_line(wrote: &[PathBuf], t0: Instant) {
    let names: Vec<String> = wrote.iter().map(|p| p.display().to_string()).collect();
    input::print_stdout(&format!(
        "wrote {} in {}\n",
        names.join(", "),
        clock(t0.elapsed().as_secs_f64())
    ));
}
