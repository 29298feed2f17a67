//! The symmetries of a scenario: the maps of the domain and of the team under which its
//! worst-case objective is unchanged (a multistart derives the runs of starts that are images
//! of earlier ones, [`crate::optimize::symmetry`]; the time scheme's error estimate skips
//! reference guidances that are images of earlier ones, [`crate::sweep::plan::TimeScheme`]).
//!
//! A symmetry maps the domain onto itself — in 1D the mirror x ↦ 1 − x; in 2D the eight maps
//! of the square, made of the swap (x, y) ↦ (y, x) followed by the mirror of either axis — and
//! the actuators onto each other, so that the AP objective of the mapped guidance equals that
//! of the guidance. It maps actuator i's path ξᵢ(t) to actuator π(i)'s path σ(ξᵢ(t)), and so
//! its guidance pᵢ to p̃_π(i) = σ̄ pᵢ (σ̄ the map's linear part: the swap and the sign of each
//! mirrored axis). It is one of the scenario's when the mapped scenario is the scenario:
//!
//! - the flow is mapped to itself (v = 0 on a mirrored axis, v_x = v_y under the swap);
//! - on a mirrored axis, no actuator drifts (α = 0) or pays for its position (q = 0), since
//!   ξ' = αξ + βp and ∫qξ² dt are not mirror images of themselves otherwise;
//! - each actuator, its start and target mapped, equals actuator π(i) in every field (starts
//!   and targets within [`POSITION_TOLERANCE`]; the target only where q_f ≠ 0);
//! - the problem is AP: the worst case over all z0 of a norm is mapped to itself (a known z0
//!   would have to be as well, which this does not check).
//!
//! The sine modes are mapped to ± themselves (and in 2D permuted by the swap), so S_N(0) is
//! mapped by a signed permutation, λ_max and the mobility cost are unchanged, and L-BFGS from
//! the mapped start takes the mapped steps: the run of a start that is the image of an earlier
//! start's is that run mapped ([`crate::optimize::symmetry::Orbits`]). On the paper's example
//! (ξ0 = 0.5) the mirror maps each `±` start of the documented set to its `∓` twin, so a
//! multistart runs 5 starts of 9.

use crate::format::scenario::{Actuator, Scenario};
use crate::model::Criterion;

/// How far a mapped start or target may be from the actuator it is matched with (length).
pub const POSITION_TOLERANCE: f64 = 1e-12;

/// One symmetry of a scenario (never the identity).
#[derive(Debug, Clone, PartialEq)]
pub struct Symmetry {
    /// 2D: the swap (x, y) ↦ (y, x), applied first.
    pub swap: bool,
    /// The mirror of each axis (x ↦ 1 − x), applied after the swap; only `flip[0]` in 1D.
    pub flip: [bool; 2],
    /// Actuator i is mapped onto actuator `to[i]`.
    pub to: Vec<usize>,
}

impl Symmetry {
    /// The image of a point of the domain (d coordinates).
    fn point(&self, p: &[f64]) -> Vec<f64> {
        self.apply(p, |c| 1.0 - c)
    }

    /// The image of a velocity (the map's linear part).
    fn vector(&self, v: &[f64]) -> Vec<f64> {
        self.apply(v, |c| -c)
    }

    /// The swap, then `mirror` on each mirrored coordinate.
    fn apply(&self, p: &[f64], mirror: impl Fn(f64) -> f64) -> Vec<f64> {
        let mut q = p.to_vec();
        if self.swap && q.len() == 2 {
            q.swap(0, 1);
        }
        for (c, &f) in q.iter_mut().zip(&self.flip) {
            if f {
                *c = mirror(*c);
            }
        }
        q
    }

    /// The image of a guidance (K rows of m·d values, actuator-major within a row).
    pub fn guidance(&self, s: &Scenario, g: &[f64]) -> Vec<f64> {
        let d = s.dimension;
        let width = s.width();
        let mut out = vec![0.0; g.len()];
        for (row, new) in g.chunks(width).zip(out.chunks_mut(width)) {
            for (i, &j) in self.to.iter().enumerate() {
                let p = self.vector(&row[i * d..(i + 1) * d]);
                new[j * d..(j + 1) * d].copy_from_slice(&p);
            }
        }
        out
    }
}

/// Actuator i's start and target as points (d coordinates).
fn start_and_target(s: &Scenario, i: usize) -> (Vec<f64>, Vec<f64>) {
    let a = &s.actuators[i];
    match s.actuators_y.get(i).filter(|_| s.dimension == 2) {
        Some(y) => (vec![a.start, y.start], vec![a.target, y.target]),
        None => (vec![a.start], vec![a.target]),
    }
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= POSITION_TOLERANCE)
}

/// Whether actuators i and j agree in every field that is not a position.
fn same_but_positions(a: &Actuator, b: &Actuator) -> bool {
    let mut b = b.clone();
    b.start = a.start;
    b.target = a.target;
    *a == b
}

/// The symmetry with this swap and these mirrors, if it is one of the scenario's.
fn check(s: &Scenario, swap: bool, flip: [bool; 2]) -> Option<Symmetry> {
    check_between(s, s, swap, flip, POSITION_TOLERANCE).map(|(sym, _)| sym)
}

/// The map with this swap and these mirrors, if it is a symmetry of the model (flow, drift,
/// position cost) that takes scenario `a` onto one that differs from `b` at most in the
/// actuators' starts, each by at most `reach`: with the largest such difference. Actuator i
/// of `a` goes to the nearest free actuator of `b` that it matches.
fn check_between(
    a: &Scenario,
    b: &Scenario,
    swap: bool,
    flip: [bool; 2],
    reach: f64,
) -> Option<(Symmetry, f64)> {
    let mut sym = Symmetry {
        swap,
        flip,
        to: Vec::new(),
    };
    let velocity: Vec<f64> = if a.dimension == 2 {
        vec![a.advection, a.advection_y]
    } else {
        vec![a.advection]
    };
    if sym.vector(&velocity) != velocity || a.m() != b.m() {
        return None;
    }
    // every field but the actuators the same (the flow too, mapped to itself above)
    let mut rest = a.clone();
    rest.actuators.clone_from(&b.actuators);
    rest.actuators_y.clone_from(&b.actuators_y);
    if rest != *b {
        return None;
    }
    let mirrors = flip.iter().any(|&f| f);
    if mirrors
        && a.actuators
            .iter()
            .any(|x| x.drift != 0.0 || x.position_weight != 0.0)
    {
        return None;
    }
    let mut taken = vec![false; b.m()];
    let mut furthest = 0.0_f64;
    for i in 0..a.m() {
        let (start, target) = start_and_target(a, i);
        let (start, target) = (sym.point(&start), sym.point(&target));
        let distance = |j: usize| {
            let (sj, _) = start_and_target(b, j);
            start
                .iter()
                .zip(&sj)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        let x = &a.actuators[i];
        let j = (0..b.m())
            .filter(|&j| {
                let (_, tj) = start_and_target(b, j);
                !taken[j]
                    && same_but_positions(x, &b.actuators[j])
                    && distance(j) <= reach
                    && (x.terminal_position_weight == 0.0 || close(&target, &tj))
            })
            .min_by(|&j, &k| distance(j).total_cmp(&distance(k)))?;
        furthest = furthest.max(distance(j));
        taken[j] = true;
        sym.to.push(j);
    }
    Some((sym, furthest))
}

/// The maps a symmetry of the domain may be: in 1D the mirror; in 2D the seven maps of the
/// square other than the identity, as (swap, mirrors).
fn candidate_maps(dimension: usize) -> Vec<(bool, [bool; 2])> {
    if dimension == 2 {
        (1..8)
            .map(|k| (k & 4 != 0, [k & 1 != 0, k & 2 != 0]))
            .collect()
    } else {
        vec![(false, [true, false])]
    }
}

/// A symmetry of the model that takes scenario `a` to within `reach` of scenario `b`: onto a
/// scenario that differs from `b` only in the actuators' starts, each by at most `reach`
/// (the identity of the domain excluded). Under it the AP optimum of `a` is mapped to the
/// optimum of that scenario, so a re-solve of `b` can start from the image of `a`'s (a drag
/// past the middle of the paper's example starts from the mirror image of the optimum it
/// passed on the other side). The nearest one, with how far it lands (the largest start
/// difference); `None` for P1 or when no map lands within `reach`.
pub fn nearly_between(
    a: &Scenario,
    b: &Scenario,
    criterion: &Criterion,
    reach: f64,
) -> Option<(Symmetry, f64)> {
    if !matches!(criterion, Criterion::WorstCase) || a.dimension != b.dimension {
        return None;
    }
    candidate_maps(a.dimension)
        .into_iter()
        .filter_map(|(swap, flip)| check_between(a, b, swap, flip, reach))
        .min_by(|x, y| x.1.total_cmp(&y.1))
}

/// The symmetries of the scenario for this criterion (none for P1), identity excluded.
pub fn of(s: &Scenario, criterion: &Criterion) -> Vec<Symmetry> {
    if !matches!(criterion, Criterion::WorstCase) {
        return Vec::new();
    }
    candidate_maps(s.dimension)
        .into_iter()
        .filter_map(|(swap, flip)| check(s, swap, flip))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn scenario(json: &str) -> Scenario {
        Scenario::from_json(json).unwrap()
    }

    fn count(json: &str) -> usize {
        of(&scenario(json), &Criterion::WorstCase).len()
    }

    #[test]
    fn a_scenario_is_mapped_near_another_that_differs_in_the_starts() {
        let wc = Criterion::WorstCase;
        let (sym, d) = nearly_between(
            &scenario(r#"{"actuators": [{"start": 0.46}]}"#),
            &scenario(r#"{"actuators": [{"start": 0.541}]}"#),
            &wc,
            0.05,
        )
        .expect("the mirror");
        assert_eq!((sym.flip, sym.to.as_slice()), ([true, false], &[0][..]));
        assert!((d - 0.001).abs() < 1e-12, "{d}");
        let near =
            |a: &str, b: &str, c: &Criterion| nearly_between(&scenario(a), &scenario(b), c, 0.05);
        // too far, another field, P1, a drift
        assert!(near(
            r#"{"actuators": [{"start": 0.46}]}"#,
            r#"{"actuators": [{"start": 0.6}]}"#,
            &wc
        )
        .is_none());
        assert!(near(
            r#"{"actuators": [{"start": 0.46}]}"#,
            r#"{"diffusivity": 0.02, "actuators": [{"start": 0.54}]}"#,
            &wc
        )
        .is_none());
        assert!(near(
            r#"{"actuators": [{"start": 0.46}]}"#,
            r#"{"actuators": [{"start": 0.54}]}"#,
            &Criterion::Known(vec![1.0; 14])
        )
        .is_none());
        assert!(near(
            r#"{"actuators": [{"start": 0.46, "drift": -0.1}]}"#,
            r#"{"actuators": [{"start": 0.54, "drift": -0.1}]}"#,
            &wc
        )
        .is_none());
        // a team: 0.2 ↦ 0.8 lands on the second actuator, 0.7 ↦ 0.3 on the first
        let (team, d) = near(
            r#"{"actuators": [{"start": 0.2}, {"start": 0.7}]}"#,
            r#"{"actuators": [{"start": 0.31}, {"start": 0.79}]}"#,
            &wc,
        )
        .expect("the mirror of the team");
        assert_eq!(team.to, [1, 0]);
        assert!((d - 0.01).abs() < 1e-12, "{d}");
        // a scenario is its own mirror image exactly when the symmetry of `of` is one
        let s = Scenario::default();
        assert_eq!(
            nearly_between(&s, &s, &wc, POSITION_TOLERANCE).map(|(m, _)| m),
            of(&s, &wc).first().cloned()
        );
    }

    #[test]
    fn a_symmetry_needs_every_condition() {
        assert_eq!(count(r#"{"actuators": [{"start": 0.3}]}"#), 0);
        assert_eq!(count(r#"{"actuators": [{"drift": -0.1}]}"#), 0);
        assert_eq!(count(r#"{"actuators": [{"position_weight": 1}]}"#), 0);
        assert_eq!(count(r#"{"advection": 0.1}"#), 0);
        // the target is mirrored with the start
        assert_eq!(
            count(r#"{"actuators": [{"terminal_position_weight": 1, "target": 0.2}]}"#),
            0
        );
        assert_eq!(
            count(r#"{"actuators": [{"terminal_position_weight": 1, "target": 0.5}]}"#),
            1
        );
        // a team mapped onto itself, and one whose actuators differ
        let team = scenario(r#"{"actuators": [{"start": 0.25}, {"start": 0.75}]}"#);
        assert_eq!(of(&team, &Criterion::WorstCase)[0].to, [1, 0]);
        assert_eq!(
            count(r#"{"actuators": [{"start": 0.25}, {"start": 0.75, "gain": 2}]}"#),
            0
        );
    }

    #[test]
    fn the_square_has_its_eight_maps_where_the_scenario_has_them() {
        let centre = r#"{"dimension": 2, "modes": 3, "intervals": 4,
            "actuators": [{"start": [0.5, 0.5], "target": [0.5, 0.5]}]}"#;
        assert_eq!(count(centre), 7);
        let off = r#"{"dimension": 2, "modes": 3, "intervals": 4,
            "actuators": [{"start": [0.4, 0.3]}]}"#;
        assert_eq!(count(off), 0);
        let pulled = r#"{"dimension": 2, "modes": 3, "intervals": 4,
            "actuators": [{"start": [0.5, 0.5], "target": [0.5, 0.3],
                           "terminal_position_weight": 1}]}"#;
        assert_eq!(
            count(pulled),
            1,
            "the target, which counts, is on the x mirror only"
        );
        let x_only = r#"{"dimension": 2, "modes": 3, "intervals": 4,
            "actuators": [{"start": [0.5, 0.3]}]}"#;
        let s = scenario(x_only);
        let syms = of(&s, &Criterion::WorstCase);
        assert_eq!(syms.len(), 1);
        assert_eq!((syms[0].swap, syms[0].flip), (false, [true, false]));
        // a cross flow along y leaves the x mirror; along the diagonal, the swap
        let flow_y = r#"{"dimension": 2, "modes": 3, "intervals": 4, "advection": [0, 0.3],
            "actuators": [{"start": [0.5, 0.5], "target": [0.5, 0.5]}]}"#;
        assert_eq!(count(flow_y), 1);
        let diagonal = r#"{"dimension": 2, "modes": 3, "intervals": 4, "advection": [0.3, 0.3],
            "actuators": [{"start": [0.5, 0.5], "target": [0.5, 0.5]}]}"#;
        let s = scenario(diagonal);
        let syms = of(&s, &Criterion::WorstCase);
        assert_eq!(syms.len(), 1);
        assert!(syms[0].swap && syms[0].flip == [false, false]);
    }

    #[test]
    fn a_guidance_is_mapped_actuator_by_actuator() {
        let s = scenario(
            r#"{"dimension": 2, "modes": 3, "intervals": 2,
            "actuators": [{"start": [0.2, 0.5], "target": [0.2, 0.5]},
                          {"start": [0.8, 0.5], "target": [0.8, 0.5]}]}"#,
        );
        let syms = of(&s, &Criterion::WorstCase);
        let mirror_x = syms
            .iter()
            .find(|m| !m.swap && m.flip == [true, false])
            .unwrap();
        assert_eq!(mirror_x.to, [1, 0]);
        // rows: (p_x0, p_y0, p_x1, p_y1)
        let g = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
        assert_eq!(
            mirror_x.guidance(&s, &g),
            [-3.0, 4.0, -1.0, 2.0, -7.0, 8.0, -5.0, 6.0]
        );
    }
}
