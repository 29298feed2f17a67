//! The 2D preset of issue 15, which the benchmark and the 2D examples time: n = 8 modes per
//! axis (N = 64), K = 50 intervals, two actuators of footprint half width 0.1 starting at
//! (0.3, 0.5) and (0.7, 0.5), in a cross flow v = (0.3, 0). Included with `#[path]`.

/// The preset as scenario JSON (for the time scheme's table, which lists JSON scenarios).
pub const PRESET_2D: &str = r#"{"dimension": 2, "modes": 8, "intervals": 50, "advection": [0.3, 0],
    "actuators": [{"start": [0.3, 0.5], "half_width": 0.1},
                  {"start": [0.7, 0.5], "half_width": 0.1}]}"#;

/// The preset, validated.
#[allow(dead_code)]
pub fn preset_2d() -> diffusion_guidance::Scenario {
    diffusion_guidance::validate(PRESET_2D).expect("the 2D preset is valid")
}
