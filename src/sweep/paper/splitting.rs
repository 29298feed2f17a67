//! Strang splitting of the Riccati equation and its discrete adjoint (Stillfjord, "Low-rank
//! second-order splitting of large-scale differential Riccati equations", IEEE TAC 2015; and
//! "Adaptive high-order splitting schemes for large-scale differential Riccati equations",
//! Numer. Algorithms 2018).
//!
//! In reversed time τ = t_f − t the equation dS/dτ = AS + SA + Q − S G S, G = B R⁻¹ Bᵀ, is
//! split into two flows that are both solved exactly:
//!
//! ```text
//! linear     dS/dτ = AS + SA + Q:   L_h(S)_ac = e^{(λ_a+λ_c)h} S_ac + δ_ac q (e^{2λ_a h} − 1)/(2λ_a)
//! quadratic  dS/dτ = −S G S, G frozen at the step midpoint:
//!            Q_h(S) = (S⁻¹ + hG)⁻¹ = S − Y M⁻¹ Yᵀ,   Y = S B,  M = R/h + Bᵀ S B  (m×m)
//! ```
//!
//! One step is S_j = L_{h/2}(Q_h(L_{h/2}(S_{j+1}))): symmetric, second order, and stable for
//! any h (L contracts since λ < 0, Q maps S ⪰ 0 to 0 ⪯ Q_h(S) ⪯ S). Its error expands in even
//! powers of h, so the tape combines a sweep at h with one at 2h as (4 S_h − S_2h)/3 (fourth
//! order; [`crate::sweep::paper::Tape`]). A step costs one pass over S plus the rank-m product:
//! O(N²m), against four such passes for an RK4 step.
//!
//! Where the stiffness comes from, measured on the N = 64, K = 200 benchmark scenario
//! (defaults otherwise, zero guidance; `cargo test --release --lib stiffness_comes_from --
//! --nocapture`): the diffusion's 2a(Nπ)² is 8.09e2; the quadratic term's bound 2‖S‖‖G‖ of
//! [`stiffness`](fn@crate::sweep::plan::stiffness) is 2.96e3, and its actual largest value along the
//! sweep, max_t 2‖S(t)‖‖G(t)‖ (spectral norms; ‖S‖ ≤ 1.15, ‖G‖ = ‖B‖²/R ≤ 5.74e2), is 1.31e3:
//! the narrow footprint makes the quadratic term the stiffer part (1.6× the diffusion), and
//! the bound overstates it 2.3×. RK4 at h·ρ ≤ 2.4 takes 8 steps per interval there; both
//! parts are exact flows here, so the step is left to accuracy.
//!
//! The adjoint of one step, for S̄ = ∂φ/∂S_j (symmetric): Ū = e^{Λh/2}∘S̄, then with
//! T = U P⁻¹ = I − Y M⁻¹ Bᵀ (P the input of Q, U its output), dU = T dP Tᵀ − h U dG U, so
//!
//! ```text
//! P̄ = Tᵀ Ū T = Ū − C Wᵀ − W Cᵀ + C (Yᵀ W) Cᵀ,   W = Ū Y,  C = B M⁻¹
//! ∂φ/∂ξ_i = −2h/R_i (U B'_i)·(Ū U B_i) = −2 (U B'_i)·(W M⁻¹)_i,   U B' = Z − Y M⁻¹ (Yᵀ B')
//! ```
//!
//! (U B = Y M⁻¹ R/h), and S̄_{j+1} = e^{Λh/2}∘P̄. The tape keeps Y, Z = P B' and M⁻¹ for each
//! step: O(N m) a step, no N×N matrix.

use crate::error::{Error, Result};
use crate::linalg::packed;
use crate::linalg::vector::phi1;

/// One Strang sweep with its record.
#[derive(Debug, Clone)]
pub struct Strang {
    steps: usize,
    h: f64,
    /// Node of step j's midpoint is `stride·j + stride/2` (nodes are at half the finest step).
    stride: usize,
    m: usize,
    /// e^{(λ_a+λ_c)h/2} and e^{(λ_a+λ_c)h}, packed (for the reverse sweep), and the first
    /// as a whole N×N matrix (for the forward one).
    e: Vec<f64>,
    e2: Vec<f64>,
    ef: Vec<f64>,
    /// E² = E∘E as a whole matrix, and D₂ = E∘D + D (the diagonal of two half-step sources).
    e2f: Vec<f64>,
    d2: Vec<f64>,
    /// q (e^{λ_a h} − 1)/(2λ_a): the source term of L_{h/2}.
    d: Vec<f64>,
    /// e^{λ_a h/2} and e^{λ_a h}: E∘X = D X D, for the factored reverse sweep.
    dh: Vec<f64>,
    df: Vec<f64>,
    /// Y = P B and Z = P B' of step j, `y[j·nm]`; M⁻¹ of step j, `minv[j·m²]`.
    y: Vec<f64>,
    z: Vec<f64>,
    minv: Vec<f64>,
    p: Vec<f64>,
    s_end: Vec<f64>,
    row: Vec<f64>,
    srow: Vec<f64>,
    ym: Vec<f64>,
    c: Vec<f64>,
    f: Vec<f64>,
    w: Vec<f64>,
    w_next: Vec<f64>,
    mm: Vec<f64>,
    mm2: Vec<f64>,
    /// Factored reverse: u_k·(Y M⁻¹)_l and Y_l·u_k, r·m each.
    ak: Vec<f64>,
    ytu: Vec<f64>,
}

impl Strang {
    /// A sweep of `steps` steps of size h, for eigenvalues `lam` and state weight q.
    pub fn new(lam: &[f64], q: f64, steps: usize, h: f64, stride: usize, m: usize) -> Strang {
        let n = lam.len();
        let np = packed::len(n);
        let (mut e, mut e2) = (Vec::with_capacity(np), Vec::with_capacity(np));
        for a in 0..n {
            for c in a..n {
                let l = lam[a] + lam[c];
                e.push((0.5 * h * l).exp());
                e2.push((h * l).exp());
            }
        }
        let mut ef = vec![0.0; n * n];
        for a in 0..n {
            for c in 0..n {
                ef[a * n + c] = (0.5 * h * (lam[a] + lam[c])).exp();
            }
        }
        let e2f = ef.iter().map(|e| e * e).collect();
        // ∫_0^{h/2} q e^{2λ s} ds
        let d: Vec<f64> = lam.iter().map(|&l| q * 0.5 * h * phi1(l * h)).collect();
        let d2 = (0..n).map(|a| ef[a * n + a] * d[a] + d[a]).collect();
        let dh = lam.iter().map(|&l| (0.5 * h * l).exp()).collect();
        let df = lam.iter().map(|&l| (h * l).exp()).collect();
        let nm = n * m;
        Strang {
            steps,
            h,
            stride,
            m,
            e,
            e2,
            ef,
            e2f,
            d,
            d2,
            dh,
            df,
            y: vec![0.0; steps * nm],
            z: vec![0.0; steps * nm],
            minv: vec![0.0; steps * m * m],
            p: vec![0.0; n * n],
            s_end: vec![0.0; np],
            row: vec![0.0; n],
            srow: vec![0.0; n],
            ym: vec![0.0; nm],
            c: vec![0.0; nm],
            f: vec![0.0; nm],
            w: vec![0.0; nm],
            w_next: vec![0.0; nm],
            mm: vec![0.0; m * m],
            mm2: vec![0.0; m * m],
            ak: Vec::new(),
            ytu: Vec::new(),
        }
    }

    /// S at the end of the sweep (t = 0), packed.
    pub fn s_end(&self) -> &[f64] {
        &self.s_end
    }

    /// The sweep from S(t_f) = q_f I, with B (and B' if `derivative`) at the nodes;
    /// `trajectory`, if given, receives S_j packed for j = 0..=steps.
    ///
    /// The step works on whole rows of P (N×N, both halves): at N = 14 rows of 14 vectorise
    /// where the triangle's rows of 14 … 1 do not, as in RK4's stage pass. Row a of
    /// U = P − (Y M⁻¹) Yᵀ, of S_j = E∘U + D and of the next P = E∘S_j + D depends on row a of
    /// P alone, so each row is finished, and its share of the next Y = P B and Z = P B'
    /// added, in one pass.
    #[allow(clippy::too_many_arguments)]
    pub fn sweep(
        &mut self,
        n: usize,
        qf: f64,
        rinv: &[f64],
        b: &[f64],
        db: &[f64],
        derivative: bool,
        mut trajectory: Option<&mut [f64]>,
    ) -> Result<()> {
        let (m, h, steps) = (self.m, self.h, self.steps);
        let (nm, np) = (n * m, packed::len(n));
        let Strang {
            ef,
            e2f,
            d,
            d2,
            y,
            z,
            minv,
            p,
            s_end,
            row,
            srow,
            ym,
            mm,
            mm2,
            ..
        } = self;
        // P = L_{h/2}(q_f I) for the last step, and its products.
        p.fill(0.0);
        for (a, &da) in d.iter().enumerate() {
            p[a * n + a] = ef[a * n + a] * qf + da;
        }
        if let Some(tr) = trajectory.as_deref_mut() {
            let last = &mut tr[steps * np..];
            last.fill(0.0);
            for a in 0..n {
                last[packed::row_start(n, a)] = qf;
            }
        }
        let node_last = self.stride * (steps - 1) + self.stride / 2;
        {
            let bn = &b[node_last * nm..(node_last + 1) * nm];
            let dbn = &db[node_last * nm..(node_last + 1) * nm];
            let yl = &mut y[(steps - 1) * nm..steps * nm];
            let zl = &mut z[(steps - 1) * nm..steps * nm];
            for a in 0..n {
                let pr = &p[a * n..(a + 1) * n];
                for i in 0..m {
                    yl[i * n + a] = crate::linalg::vector::dot(pr, &bn[i * n..(i + 1) * n]);
                    zl[i * n + a] = if derivative {
                        crate::linalg::vector::dot(pr, &dbn[i * n..(i + 1) * n])
                    } else {
                        0.0
                    };
                }
            }
        }
        for j in (0..steps).rev() {
            let node = self.stride * j + self.stride / 2;
            let bj = &b[node * nm..(node + 1) * nm];
            let (y_lo, y_hi) = y.split_at_mut(j * nm);
            let (z_lo, _) = z.split_at_mut(j * nm);
            let yj = &y_hi[..nm];
            // M = R/h + Bᵀ Y, then M⁻¹.
            for i in 0..m {
                for k in 0..m {
                    mm[i * m + k] = crate::linalg::vector::dot(
                        &bj[i * n..(i + 1) * n],
                        &yj[k * n..(k + 1) * n],
                    ) + if i == k { 1.0 / (h * rinv[i]) } else { 0.0 };
                }
            }
            let mi = &mut minv[j * m * m..(j + 1) * m * m];
            invert_spd(m, mm, mm2, mi);
            // Y M⁻¹ (N×m), column k = Σ_i Y_i (M⁻¹)_ik.
            times_minv(n, m, mi, yj, ym);
            let (y_next, z_next) = if j > 0 {
                (&mut y_lo[(j - 1) * nm..], &mut z_lo[(j - 1) * nm..])
            } else {
                (&mut [][..], &mut [][..])
            };
            let node_next = if j > 0 {
                self.stride * (j - 1) + self.stride / 2
            } else {
                0
            };
            let b_next = &b[node_next * nm..(node_next + 1) * nm];
            let db_next = &db[node_next * nm..(node_next + 1) * nm];
            // Row a of U = P − (Y M⁻¹) Yᵀ, then S_j = E∘U + D where it is wanted (the end, or
            // a recorded trajectory) and the next P = E²∘U + D₂ (D₂ = E∘D + D); the next
            // Y = P B and Z = P B' are accumulated a row at a time as Σ_a P_a B_ai (P is
            // symmetric), which vectorises where dot products of 14 would not.
            y_next.fill(0.0);
            if derivative {
                z_next.fill(0.0);
            }
            let mut trace = 0.0;
            let record = j == 0 || trajectory.is_some();
            for a in 0..n {
                let pr = &mut p[a * n..(a + 1) * n];
                let e2r = &e2f[a * n..(a + 1) * n];
                if !record {
                    // Nothing to record: U's rank-one terms but the last in place, then the
                    // last, E², and the first actuator's products in one loop (the whole row
                    // when m = 1, as in the paper's example), then the other products.
                    for k in 0..m - 1 {
                        let t = ym[k * n + a];
                        for (pc, &yc) in pr.iter_mut().zip(&yj[k * n..(k + 1) * n]) {
                            *pc -= t * yc;
                        }
                    }
                    let last = m - 1;
                    let t = ym[last * n + a];
                    let yl = &yj[last * n..(last + 1) * n];
                    let (ba, da) = (b_next[a], db_next[a]);
                    let (yn, zn) = (&mut y_next[..n], &mut z_next[..n]);
                    if derivative {
                        for ((((pc, &yc), &ec), ync), znc) in pr
                            .iter_mut()
                            .zip(yl)
                            .zip(e2r)
                            .zip(yn.iter_mut())
                            .zip(zn.iter_mut())
                        {
                            let v = ec * (*pc - t * yc);
                            *pc = v;
                            *ync += ba * v;
                            *znc += da * v;
                        }
                    } else {
                        for (((pc, &yc), &ec), ync) in
                            pr.iter_mut().zip(yl).zip(e2r).zip(yn.iter_mut())
                        {
                            let v = ec * (*pc - t * yc);
                            *pc = v;
                            *ync += ba * v;
                        }
                    }
                    // the diagonal's source (its share of the first products is added after
                    // the last row: a lone store into Y here would stall the next row's loads
                    // of the same pair of entries)
                    pr[a] += d2[a];
                    trace += pr[a];
                    if m > 1 {
                        let next = (b_next, db_next, derivative);
                        add_row_products(a, pr, 1..m, next, y_next, z_next);
                    }
                    continue;
                }
                let ur = &mut row[..n];
                let t = ym[a];
                for ((u, &pc), &yc) in ur.iter_mut().zip(pr.iter()).zip(&yj[..n]) {
                    *u = pc - t * yc;
                }
                for k in 1..m {
                    let t = ym[k * n + a];
                    for (u, &yc) in ur.iter_mut().zip(&yj[k * n..(k + 1) * n]) {
                        *u -= t * yc;
                    }
                }
                // S_j = E∘U + D, recorded (packed)
                let o = packed::row_start(n, a);
                let er = &ef[a * n + a..(a + 1) * n];
                let sr = &mut srow[..n - a];
                for ((s, &u), &ec) in sr.iter_mut().zip(&ur[a..]).zip(er) {
                    *s = ec * u;
                }
                sr[0] += d[a];
                if let Some(tr) = trajectory.as_deref_mut() {
                    tr[j * np + o..j * np + o + n - a].copy_from_slice(sr);
                }
                if j == 0 {
                    s_end[o..o + n - a].copy_from_slice(sr);
                }
                if j == 0 {
                    continue;
                }
                for ((pc, &u), &ec) in pr.iter_mut().zip(ur.iter()).zip(e2r) {
                    *pc = ec * u;
                }
                pr[a] += d2[a];
                trace += pr[a];
                add_row_products(a, pr, 0..m, (b_next, db_next, derivative), y_next, z_next);
            }
            if !record {
                for ((yc, &bc), &dc) in y_next[..n].iter_mut().zip(&b_next[..n]).zip(d2.iter()) {
                    *yc += bc * dc;
                }
                if derivative {
                    let zn = z_next[..n].iter_mut().zip(&db_next[..n]);
                    for ((zc, &bc), &dc) in zn.zip(d2.iter()) {
                        *zc += bc * dc;
                    }
                }
            }
            if j == 0 {
                trace = s_end.iter().sum();
            }
            if !trace.is_finite() {
                return Err(Error::NonFinite {
                    stage: "Riccati sweep",
                    time: j as f64 * h,
                });
            }
        }
        Ok(())
    }

    /// Reverse sweep: from `sbar` = ∂φ/∂S_0 (packed, symmetric), adds ∂φ/∂ξ at the midpoint
    /// nodes into `g_nodes[node·m + i]`. The sweep must have been run with derivatives.
    pub fn reverse(&mut self, n: usize, b: &[f64], db: &[f64], sbar: &[f64], g_nodes: &mut [f64]) {
        let (m, steps) = (self.m, self.steps);
        let nm = n * m;
        let stride = self.stride;
        let Strang {
            e,
            e2,
            y,
            z,
            minv,
            p: ub,
            ym,
            c,
            f,
            w,
            w_next,
            mm,
            ..
        } = self;
        // Ū = E∘S̄ and W = Ū Y for step 0.
        for ((u, &s), &ec) in ub.iter_mut().zip(sbar).zip(e.iter()) {
            *u = ec * s;
        }
        for i in 0..m {
            packed::sym_times(n, ub, &y[i * n..(i + 1) * n], &mut w[i * n..(i + 1) * n]);
        }
        for j in 0..steps {
            let rec = recorded(j, stride, n, m, b, db, y, z, minv);
            let (node, bj, dbj, yj, zj, mi) = (rec.node, rec.b, rec.db, rec.y, rec.z, rec.minv);
            // C = B M⁻¹, W M⁻¹ (into ym), Y M⁻¹ (into f, for now).
            times_minv(n, m, mi, bj, c);
            times_minv(n, m, mi, w, ym);
            times_minv(n, m, mi, yj, f);
            // ∂φ/∂ξ_i = −2 (Z_i − (Y M⁻¹)(Yᵀ B'_i))·(W M⁻¹)_i
            for i in 0..m {
                let dbi = &dbj[i * n..(i + 1) * n];
                if dbi.iter().all(|&v| v == 0.0) {
                    continue;
                }
                let mut g =
                    crate::linalg::vector::dot(&zj[i * n..(i + 1) * n], &ym[i * n..(i + 1) * n]);
                for k in 0..m {
                    let ytb = crate::linalg::vector::dot(&yj[k * n..(k + 1) * n], dbi);
                    g -= ytb
                        * crate::linalg::vector::dot(
                            &f[k * n..(k + 1) * n],
                            &ym[i * n..(i + 1) * n],
                        );
                }
                g_nodes[node * m + i] -= 2.0 * g;
            }
            // Ω = Yᵀ W (m×m), F = W − C Ω.
            for i in 0..m {
                for k in 0..m {
                    mm[i * m + k] =
                        crate::linalg::vector::dot(&yj[i * n..(i + 1) * n], &w[k * n..(k + 1) * n]);
                }
            }
            f.copy_from_slice(w);
            for k in 0..m {
                for i in 0..m {
                    let v = mm[i * m + k];
                    for a in 0..n {
                        f[k * n + a] -= c[i * n + a] * v;
                    }
                }
            }
            let y_next = if j + 1 < steps {
                w_next.fill(0.0);
                Some(&y[(j + 1) * nm..(j + 2) * nm])
            } else {
                None
            };
            // P̄_ac = Ū_ac − Σ_i (C_ai W_ci + F_ai C_ci), then the next Ū = E²∘P̄ and its W.
            let mut o = 0;
            for a in 0..n {
                let len = n - a;
                let ur = &mut ub[o..o + len];
                for i in 0..m {
                    let (ca, fa) = (c[i * n + a], f[i * n + a]);
                    let (wi, ci) = (&w[i * n + a..(i + 1) * n], &c[i * n + a..(i + 1) * n]);
                    for ((u, &wc), &cc) in ur.iter_mut().zip(wi).zip(ci) {
                        *u -= ca * wc + fa * cc;
                    }
                }
                for (u, &ec) in ur.iter_mut().zip(&e2[o..o + len]) {
                    *u *= ec;
                }
                if let Some(yn) = y_next {
                    for i in 0..m {
                        packed::add_row_times(
                            a,
                            ur,
                            &yn[i * n..(i + 1) * n],
                            &mut w_next[i * n..(i + 1) * n],
                        );
                    }
                }
                o += len;
            }
            std::mem::swap(w, w_next);
        }
    }

    /// The reverse sweep of [`Strang::reverse`] for a factored S̄ = Σ_k σ_k u_k u_kᵀ
    /// (`u[k·N..]`, overwritten): the same derivative, at O(N m (m + r)) a step instead of
    /// O(N² m). Each map of the reverse step is a congruence, so the rank r never grows:
    /// Ū = E∘S̄ = D S̄ D (D = e^{Λh/2}) and P̄ = Tᵀ Ū T map each u_k to D u_k and to
    /// Tᵀ u = u − C (Yᵀ u), and with a_kl = u_k·(Y M⁻¹)_l the gradient above is
    ///
    /// ```text
    /// ∂φ/∂ξ_i = −2 Σ_k σ_k a_ki (u_k·Z_i − Σ_l a_kl (Y_l·B'_i))
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn reverse_factored(
        &mut self,
        n: usize,
        b: &[f64],
        db: &[f64],
        u: &mut [f64],
        sigma: &[f64],
        g_nodes: &mut [f64],
    ) {
        let (m, steps, stride) = (self.m, self.steps, self.stride);
        let r = sigma.len();
        let Strang {
            dh,
            df,
            y,
            z,
            minv,
            c,
            f,
            mm,
            ak: a,
            ytu,
            ..
        } = self;
        a.resize(r * m, 0.0);
        ytu.resize(r * m, 0.0);
        for uk in u.chunks_exact_mut(n) {
            for (v, &d) in uk.iter_mut().zip(dh.iter()) {
                *v *= d;
            }
        }
        for j in 0..steps {
            let rec = recorded(j, stride, n, m, b, db, y, z, minv);
            let (node, bj, dbj, yj, zj, mi) = (rec.node, rec.b, rec.db, rec.y, rec.z, rec.minv);
            // C = B M⁻¹ and F = Y M⁻¹.
            times_minv(n, m, mi, bj, c);
            times_minv(n, m, mi, yj, f);
            for (k, uk) in u.chunks_exact(n).enumerate() {
                for l in 0..m {
                    a[k * m + l] = crate::linalg::vector::dot(uk, &f[l * n..(l + 1) * n]);
                    ytu[k * m + l] = crate::linalg::vector::dot(uk, &yj[l * n..(l + 1) * n]);
                }
            }
            for i in 0..m {
                let dbi = &dbj[i * n..(i + 1) * n];
                if dbi.iter().all(|&v| v == 0.0) {
                    continue;
                }
                // Y_l·B'_i into mm[l].
                for l in 0..m {
                    mm[l] = crate::linalg::vector::dot(&yj[l * n..(l + 1) * n], dbi);
                }
                let zi = &zj[i * n..(i + 1) * n];
                let mut g = 0.0;
                for (k, uk) in u.chunks_exact(n).enumerate() {
                    let mut t = crate::linalg::vector::dot(uk, zi);
                    for l in 0..m {
                        t -= a[k * m + l] * mm[l];
                    }
                    g += sigma[k] * a[k * m + i] * t;
                }
                g_nodes[node * m + i] -= 2.0 * g;
            }
            // u_k ← D² (u_k − C Yᵀ u_k) (the D² of this step's S̄_{j+1} and the next Ū).
            let last = j + 1 == steps;
            for (k, uk) in u.chunks_exact_mut(n).enumerate() {
                for i in 0..m {
                    let t = ytu[k * m + i];
                    for (v, &cc) in uk.iter_mut().zip(&c[i * n..(i + 1) * n]) {
                        *v -= t * cc;
                    }
                }
                if !last {
                    for (v, &d) in uk.iter_mut().zip(df.iter()) {
                        *v *= d;
                    }
                }
            }
        }
    }
}

/// Adds row a of the symmetric P (`row`, all N entries) into Y = P B and, if `next.2`, into
/// Z = P B', for the actuators in `actuators`: Y_i += B_ai P_a (`next` = (B, B', derivative)).
fn add_row_products(
    a: usize,
    row: &[f64],
    actuators: std::ops::Range<usize>,
    next: (&[f64], &[f64], bool),
    y: &mut [f64],
    z: &mut [f64],
) {
    let n = row.len();
    let (b, db, derivative) = next;
    for i in actuators {
        let ba = b[i * n + a];
        for (yc, &pc) in y[i * n..(i + 1) * n].iter_mut().zip(row) {
            *yc += ba * pc;
        }
        if derivative {
            let da = db[i * n + a];
            for (zc, &pc) in z[i * n..(i + 1) * n].iter_mut().zip(row) {
                *zc += da * pc;
            }
        }
    }
}

/// out = X M⁻¹ for an N×m X (its m columns one after the other) and the m×m `minv`.
fn times_minv(n: usize, m: usize, minv: &[f64], x: &[f64], out: &mut [f64]) {
    if m == 1 {
        let v = minv[0];
        for (o, &xa) in out[..n].iter_mut().zip(&x[..n]) {
            *o = v * xa;
        }
        return;
    }
    out[..n * m].fill(0.0);
    for k in 0..m {
        for i in 0..m {
            let v = minv[i * m + k];
            for (o, &xa) in out[k * n..(k + 1) * n]
                .iter_mut()
                .zip(&x[i * n..(i + 1) * n])
            {
                *o += v * xa;
            }
        }
    }
}

/// What a reverse step reads of forward step j: its midpoint node, B and B' there, and the
/// tape's Y, Z and M⁻¹.
struct Recorded<'a> {
    node: usize,
    b: &'a [f64],
    db: &'a [f64],
    y: &'a [f64],
    z: &'a [f64],
    minv: &'a [f64],
}

#[allow(clippy::too_many_arguments)]
fn recorded<'a>(
    j: usize,
    stride: usize,
    n: usize,
    m: usize,
    b: &'a [f64],
    db: &'a [f64],
    y: &'a [f64],
    z: &'a [f64],
    minv: &'a [f64],
) -> Recorded<'a> {
    let (node, nm) = (stride * j + stride / 2, n * m);
    Recorded {
        node,
        b: &b[node * nm..(node + 1) * nm],
        db: &db[node * nm..(node + 1) * nm],
        y: &y[j * nm..(j + 1) * nm],
        z: &z[j * nm..(j + 1) * nm],
        minv: &minv[j * m * m..(j + 1) * m * m],
    }
}

/// inv = A⁻¹ for a symmetric positive definite m×m A (Gauss–Jordan, no pivoting needed);
/// `a` and `work` are overwritten.
fn invert_spd(m: usize, a: &mut [f64], work: &mut [f64], inv: &mut [f64]) {
    if m == 1 {
        inv[0] = 1.0 / a[0];
        return;
    }
    let _ = work;
    inv.fill(0.0);
    for i in 0..m {
        inv[i * m + i] = 1.0;
    }
    for col in 0..m {
        let piv = 1.0 / a[col * m + col];
        for k in 0..m {
            a[col * m + k] *= piv;
            inv[col * m + k] *= piv;
        }
        for r in 0..m {
            if r != col {
                let f = a[r * m + col];
                if f != 0.0 {
                    for k in 0..m {
                        a[r * m + k] -= f * a[col * m + k];
                        inv[r * m + k] -= f * inv[col * m + k];
                    }
                }
            }
        }
    }
}
