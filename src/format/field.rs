//! A numeric field of the scenario format, described once: its key, symbol, meaning, unit,
//! default, allowed range and editor step, and how to read and write it in its struct. The
//! tables themselves are in [`crate::format::scenario`]; the parser ([`crate::format::parse`]) reads through
//! them, and [`crate::format::schema`] hands them to the page.

use serde::Serialize;

/// The allowed values of a numeric field: `[min, max]`, or `(min, max]` when `min_open`;
/// `whole` for a count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end (always included).
    pub max: f64,
    /// The lower end is excluded.
    pub min_open: bool,
    /// Only whole numbers.
    pub whole: bool,
}

impl Range {
    pub(crate) const fn closed(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_open: false,
            whole: false,
        }
    }
    pub(crate) const fn left_open(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_open: true,
            whole: false,
        }
    }
    pub(crate) const fn count(min: usize, max: usize) -> Range {
        Range {
            min: min as f64,
            max: max as f64,
            min_open: false,
            whole: true,
        }
    }

    /// Whether `x` is allowed.
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite()
            && (if self.min_open {
                x > self.min
            } else {
                x >= self.min
            })
            && x <= self.max
            && (!self.whole || x.fract() == 0.0)
    }

    /// The range in words, as every error message gives it: "a number in (0, 1]", "a whole
    /// number in [1, 64]".
    pub fn describe(&self) -> String {
        format!(
            "a {}number in {}{}, {}]",
            if self.whole { "whole " } else { "" },
            if self.min_open { "(" } else { "[" },
            fmt_num(self.min),
            fmt_num(self.max)
        )
    }
}

/// A number as people write it: 0.005, 1e300, -1.
pub fn fmt_num(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e6 || x.abs() < 1e-4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A getter and a setter of one number of `T`.
pub(crate) type Accessors<T> = (fn(&T) -> f64, fn(&mut T, f64));

/// One numeric field of an object of type `T` ([`crate::Scenario`] or [`crate::Actuator`]).
#[derive(Serialize)]
pub struct Field<T: 'static> {
    /// The JSON key.
    pub key: &'static str,
    /// The paper's symbol, `_` for a subscript and `^` for a superscript (`a_IC^2`).
    pub symbol: &'static str,
    /// A short label (the editor's).
    pub meaning: &'static str,
    /// One or two sentences (the About panel's).
    pub detail: &'static str,
    /// The unit, in the problem's nondimensional terms ("" for a count).
    pub unit: &'static str,
    /// The value when the field is left out.
    pub default: f64,
    /// The allowed values.
    pub range: Range,
    /// The allowed values in words ([`Range::describe`]).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub allowed: String,
    /// The step of the editor's arrow keys.
    pub step: f64,
    /// One value per axis: a number in 1D, `[x, y]` in 2D, each component in `range`
    /// (`advection`, and the actuator's `start` and `target`, whose y components live in
    /// [`crate::Scenario::actuators_y`]).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub per_axis: bool,
    #[serde(skip)]
    pub(crate) get: fn(&T) -> f64,
    #[serde(skip)]
    pub(crate) set: fn(&mut T, f64),
    /// The y component of a per-axis field.
    #[serde(skip)]
    pub(crate) y: Option<Accessors<T>>,
}

impl<T> Field<T> {
    /// The field's value in `target`.
    pub fn get(&self, target: &T) -> f64 {
        (self.get)(target)
    }
    /// Sets the field in `target` (a count is given as a whole number).
    pub fn set(&self, target: &mut T, x: f64) {
        (self.set)(target, x)
    }
    /// The y component of a per-axis field (`None` for a scalar field).
    pub fn get_y(&self, target: &T) -> Option<f64> {
        self.y.map(|(g, _)| g(target))
    }
    /// Sets the y component of a per-axis field (nothing for a scalar field).
    pub fn set_y(&self, target: &mut T, x: f64) {
        if let Some((_, s)) = self.y {
            s(target, x)
        }
    }
}

/// A field table entry: `$t` the struct, `$f` its member (`$f as usize` for a count,
/// `$f / $fy` for a per-axis field whose y component is the member `$fy`, `$f per_axis` for a
/// per-axis actuator field whose y component is the same member of the actuator's y twin,
/// [`crate::Scenario::actuators_y`]).
macro_rules! field {
    ($t:ty, $f:ident as usize, $($rest:expr),+) => {
        $crate::format::field::field!(@entry $t, $f, |s| s.$f as f64, |s, x| s.$f = x as usize, None::<(fn(&$t) -> f64, fn(&mut $t, f64))>, $($rest),+)
    };
    ($t:ty, $f:ident per_axis, $($rest:expr),+) => {{
        let mut f = $crate::format::field::field!(@entry $t, $f, |s| s.$f, |s, x| s.$f = x, None::<(fn(&$t) -> f64, fn(&mut $t, f64))>, $($rest),+);
        f.per_axis = true;
        f
    }};
    ($t:ty, $f:ident / $fy:ident, $($rest:expr),+) => {
        $crate::format::field::field!(@entry $t, $f, |s| s.$f, |s, x| s.$f = x,
            Some::<(fn(&$t) -> f64, fn(&mut $t, f64))>((|s: &$t| s.$fy, |s: &mut $t, x| s.$fy = x)), $($rest),+)
    };
    ($t:ty, $f:ident, $($rest:expr),+) => {
        $crate::format::field::field!(@entry $t, $f, |s| s.$f, |s, x| s.$f = x, None::<(fn(&$t) -> f64, fn(&mut $t, f64))>, $($rest),+)
    };
    (@entry $t:ty, $f:ident, $get:expr, $set:expr, $y:expr, $sym:expr, $meaning:expr, $unit:expr, $default:expr, $range:expr, $step:expr, $detail:expr) => {
        Field::<$t> {
            key: stringify!($f),
            symbol: $sym,
            meaning: $meaning,
            detail: $detail,
            unit: $unit,
            default: $default as f64,
            allowed: $range.describe(),
            range: $range,
            step: $step,
            per_axis: $y.is_some(),
            get: $get,
            set: $set,
            y: $y,
        }
    };
}

pub(crate) use field;
