//! The box plan: wavenumber grid, low-wavenumber correction, expected covariances, and the FFT
//! synthesis (Eq. 11).

#[allow(unused_imports)]
use super::*;

mod synth;

/// A synthesis plan: the grid, the spectrum and the FFT plans, built once.
///
/// ## Low-wavenumber correction
/// The plain synthesis gives each wavenumber cell the tensor at its centre times the cell volume,
/// `Φ(k) Δk1 Δk2 Δk3`. Where a box is narrow across (N2Δ2 or N3Δ3 of the order of L), the cells near the
/// origin are wide compared with |k| and Φ varies strongly over them, so this midpoint rule is badly off:
/// at N3 = 16, Δ = 20 m, L = 300 m the plain w variance is 1.42 σ² (u: 0.88 σ²), where the continuum holds
/// σ². With [`BoxSpec::low_wavenumber_correction`] every cell whose centre lies within 4 Δk_max of the
/// origin (Δk_max the largest cell side) takes instead the tensor averaged over the cell,
/// `Φ̄ = (1/Δk³) ∫_cell Φ d³k` (a midpoint rule with points 0.05/L apart along every axis, at most 32 per
/// axis), factored by Cholesky (M4: Φ̄ has full rank, so those cells draw three complex normals and are
/// divergence-free only on average) or by square roots of its diagonal (M3). The discrete variance then
/// approaches the band-limited integral of Φ whatever the box's width, the k = 0 cell included (a narrow
/// box's mean is itself random). Mann (1998, "Wind field simulation", Probabilistic Engineering
/// Mechanics 13) discusses the same low-wavenumber deficit of FFT boxes. The default, `Auto`, corrects a
/// box where the correction moves a component's variance by more than 1 % of σ²; corrected, the interior
/// M4 modes draw three normals instead of two, and [`BoxPlan::expected_covariance`] uses Φ̄ too.
pub struct BoxPlan {
    pub(super) spec: BoxSpec,
    /// The closed-form factor's constants.
    pub(super) fc: FactorConstants,
    /// Cell sides Δk_j = 1/(N_j Δ_j), cycles/m.
    pub(super) dk: [f64; 3],
    /// Cells with |k|² below this are averaged (0 without the correction).
    pub(super) corrected_k2: f64,
    /// Whether the low-wavenumber correction is applied (after resolving `Auto`).
    pub(super) corrected: bool,
    /// Index reach of the corrected region along each axis: |m_a| ≤ reach_a for
    /// k_a = m_a Δk_a.
    pub(super) reach: [usize; 3],
    /// The averaged cells' factors, computed once (index [`BoxPlan::averaged_index`]);
    /// empty without the correction.
    pub(super) averaged: Vec<[[f64; 3]; 3]>,
    /// Midpoint-rule points per axis for the cell average: 4 Δk_j/Δk_min (rounded up to a
    /// multiple of 4), so the sub-grid is as fine as Δk_min/4 along every axis.
    pub(super) sub_points: [usize; 3],
    /// k2 of every i2, cycles/m.
    pub(super) k2_axis: Vec<f64>,
    pub(super) fft1: Arc<dyn rustfft::Fft<f32>>,
    pub(super) fft2: Arc<dyn rustfft::Fft<f32>>,
    pub(super) c2r3: Arc<dyn realfft::ComplexToReal<f32>>,
}

impl std::fmt::Debug for BoxPlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BoxPlan").field("spec", &self.spec).finish_non_exhaustive()
    }
}

/// The master seed spread over all 64 bits (SplitMix64, a bijection) before it is combined
/// with structured keys (row and mode indices): XOR-ing the raw seed with a small row index
/// made seeds n and n ^ i share rows (seeds 0…23 reused each other's noise, found by the
/// odd-grid covariance test).
#[inline]
pub(super) fn mix_seed(seed: u64) -> u64 {
    let mut s = seed;
    crate::rng::splitmix64(&mut s)
}

/// The noise stream of row (`i3`, `i1`) of the spectrum, `tag` telling the interior
/// planes from the Hermitian ones: Xoshiro256++ seeded by SplitMix64 from the mixed master
/// seed XOR the hashed row key.
pub(super) fn row_stream(seed: u64, tag: u64, i3: usize, i1: usize) -> crate::rng::NoiseRng {
    use rand::SeedableRng;
    let key = ((i3 as u64) << 32 | i1 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut st = mix_seed(seed) ^ key ^ (tag << 48);
    let mut bytes = [0u8; 32];
    for ch in bytes.chunks_exact_mut(8) {
        ch.copy_from_slice(&crate::rng::splitmix64(&mut st).to_le_bytes());
    }
    crate::rng::NoiseRng::from_seed(bytes)
}

impl BoxPlan {
    /// Plan a box (FFT plans for the three axes).
    pub fn new(spec: BoxSpec) -> Result<Self> {
        spec.validate()?;
        crate::limits::check_memory(
            &format!("a {}×{}×{} box (planned peak of BoxPlan::realise)", spec.n[0], spec.n[1], spec.n[2]),
            Self::peak_bytes(&spec),
        )?;
        let mut p = FftPlanner::<f32>::new();
        let fft1 = p.plan_fft_inverse(spec.n[0]);
        let fft2 = p.plan_fft_inverse(spec.n[1]);
        let c2r3 = RealFftPlanner::<f32>::new().plan_fft_inverse(spec.n[2]);
        let k2_axis = (0..spec.n[1]).map(|i| freq(i, spec.n[1], spec.spacing_m[1])).collect();
        let dk = [0, 1, 2].map(|a| 1.0 / (spec.n[a] as f64 * spec.spacing_m[a]));
        let dk_max = dk.iter().cloned().fold(0.0, f64::max);
        let h = 0.05 / spec.length_scale_m;
        let sub_points = dk.map(|d| (d / h).ceil().clamp(1.0, 32.0) as usize);
        let corrected_k2 = 16.0 * dk_max * dk_max;
        let reach = [0, 1, 2].map(|a| ((corrected_k2.sqrt() / dk[a]).ceil() as usize).min(spec.n[a] / 2));
        let mut plan = Self {
            spec,
            fc: FactorConstants::of(&spec),
            dk,
            corrected_k2,
            corrected: false,
            reach,
            averaged: Vec::new(),
            sub_points,
            k2_axis,
            fft1,
            fft2,
            c2r3,
        };
        if spec.low_wavenumber_correction == LowWavenumberCorrection::Off {
            plan.corrected_k2 = 0.0;
            return Ok(plan);
        }
        // the averaged cells, once (parallel over k1, in index order)
        let [r1, r2, r3] = reach.map(|r| r as isize);
        let averaged: Vec<Vec<[[f64; 3]; 3]>> = (-r1..=r1)
            .into_par_iter()
            .map(|m1| {
                let mut row = Vec::with_capacity(((2 * r2 + 1) * (2 * r3 + 1)) as usize);
                for m2 in -r2..=r2 {
                    for m3 in -r3..=r3 {
                        let k = plan.signed_k([m1, m2, m3]);
                        row.push(if plan.is_corrected(k) { plan.cell_average_factor(k) } else { [[0.0; 3]; 3] });
                    }
                }
                row
            })
            .collect();
        plan.averaged = averaged.into_iter().flatten().collect();
        plan.corrected = match spec.low_wavenumber_correction {
            LowWavenumberCorrection::Auto => {
                let s2 = spec.sigma_m_s * spec.sigma_m_s;
                plan.correction_shift().iter().any(|d| d.abs() > AUTO_CORRECTION_THRESHOLD * s2)
            }
            _ => true,
        };
        if !plan.corrected {
            plan.corrected_k2 = 0.0;
            plan.averaged = Vec::new();
        }
        Ok(plan)
    }

    /// Whether this plan applies the low-wavenumber correction ([`BoxSpec::low_wavenumber_correction`]
    /// with `Auto` resolved).
    pub fn low_wavenumber_corrected(&self) -> bool {
        self.corrected
    }

    /// The change the correction makes to each component's variance, m²/s²:
    /// `Σ (Φ̄_ii − Φ_ii(k_cell)) Δk³` over the averaged cells.
    pub(super) fn correction_shift(&self) -> [f64; 3] {
        let dk3: f64 = self.dk.iter().product();
        // each grid mode once: for an even N reaching its Nyquist index, −N/2 is +N/2
        let lo = [0, 1, 2].map(|a| {
            let r = self.reach[a] as isize;
            if 2 * self.reach[a] == self.spec.n[a] { 1 - r } else { -r }
        });
        let [r1, r2, r3] = self.reach.map(|r| r as isize);
        let mut total = [0.0; 3];
        for m1 in lo[0]..=r1 {
            for m2 in lo[1]..=r2 {
                for m3 in lo[2]..=r3 {
                    let k = self.signed_k([m1, m2, m3]);
                    if !self.is_corrected(k) {
                        continue;
                    }
                    let (g, g0) = (self.averaged_factor(k), self.fc.factor(k));
                    for (c, v) in total.iter_mut().enumerate() {
                        *v += (0..3).map(|d| g[c][d] * g[c][d] - g0[c][d] * g0[c][d]).sum::<f64>();
                    }
                }
            }
        }
        total.map(|v| v * dk3)
    }

    /// The wavenumber (cycles/m) of signed mode indices `m`, `m_a/(N_a Δ_a)`: bit for bit
    /// what `fftfreq` and the special planes' k3 give for the same mode.
    pub(super) fn signed_k(&self, m: [isize; 3]) -> [f64; 3] {
        let s = &self.spec;
        [0, 1, 2].map(|a| m[a] as f64 / (s.n[a] as f64 * s.spacing_m[a]))
    }

    /// Index into `averaged` of the cell centred on `k` (inside the corrected region).
    #[inline]
    pub(super) fn averaged_index(&self, k: [f64; 3]) -> usize {
        let m = [0, 1, 2].map(|a| ((k[a] / self.dk[a]).round() as isize + self.reach[a] as isize) as usize);
        let w = self.reach.map(|r| 2 * r + 1);
        (m[0] * w[1] + m[1]) * w[2] + m[2]
    }

    /// Factor of the cell-averaged tensor `Φ̄` for the cell centred on `k` (computed in
    /// [`BoxPlan::new`]).
    #[inline]
    pub(super) fn averaged_factor(&self, k: [f64; 3]) -> [[f64; 3]; 3] {
        self.averaged[self.averaged_index(k)]
    }

    /// True when the cell centred on `k` takes the cell-averaged tensor.
    #[inline(always)]
    pub(super) fn is_corrected(&self, k: [f64; 3]) -> bool {
        k[0] * k[0] + k[1] * k[1] + k[2] * k[2] < self.corrected_k2
    }

    /// The factor the synthesis uses for the cell centred on `k` (cycles/m): the closed
    /// form, or with the low-wavenumber correction near the origin the factor of the
    /// cell-averaged tensor.
    pub(super) fn cell_factor(&self, k: [f64; 3]) -> [[f64; 3]; 3] {
        if self.is_corrected(k) { self.averaged_factor(k) } else { self.fc.factor(k) }
    }

    /// Factor of `Φ̄`, Φ averaged over the cell centred on `k` by the midpoint rule on
    /// `sub_points` per axis: lower Cholesky (M4) or the square roots of the diagonal (M3).
    pub(super) fn cell_average_factor(&self, k: [f64; 3]) -> [[f64; 3]; 3] {
        let q = self.sub_points;
        let off = |i: usize, n: usize| (i as f64 + 0.5) / n as f64 - 0.5;
        let mut phi = [[0.0; 3]; 3];
        for a in 0..q[0] {
            for b in 0..q[1] {
                for c in 0..q[2] {
                    let kp = [
                        k[0] + off(a, q[0]) * self.dk[0],
                        k[1] + off(b, q[1]) * self.dk[1],
                        k[2] + off(c, q[2]) * self.dk[2],
                    ];
                    let kk2 = kp[0] * kp[0] + kp[1] * kp[1] + kp[2] * kp[2];
                    if kk2 == 0.0 {
                        continue; // Φ(0) = 0
                    }
                    let e =
                        energy_spectrum(self.spec.spectrum, kk2.sqrt(), self.spec.sigma_m_s, self.spec.length_scale_m)
                            / (4.0 * PI * kk2 * kk2);
                    for (i, row) in phi.iter_mut().enumerate() {
                        for (j, v) in row.iter_mut().enumerate() {
                            *v += e * (if i == j { kk2 } else { 0.0 } - kp[i] * kp[j]);
                        }
                    }
                }
            }
        }
        let w = 1.0 / (q[0] * q[1] * q[2]) as f64;
        let mut g = [[0.0; 3]; 3];
        match self.spec.components {
            BoxComponents::Uncorrelated => {
                for (i, row) in g.iter_mut().enumerate() {
                    row[i] = (phi[i][i] * w).max(0.0).sqrt();
                }
            }
            BoxComponents::Correlated => {
                // 3 × 3 Cholesky of the (positive definite) average; a pivot lost to
                // round-off is taken as zero
                for i in 0..3 {
                    for j in 0..=i {
                        let mut v = phi[i][j] * w;
                        for m in 0..j {
                            v -= g[i][m] * g[j][m];
                        }
                        g[i][j] = if i == j {
                            v.max(0.0).sqrt()
                        } else if g[j][j] > 0.0 {
                            v / g[j][j]
                        } else {
                            0.0
                        };
                    }
                }
            }
        }
        g
    }

    /// The specification.
    pub fn spec(&self) -> &BoxSpec {
        &self.spec
    }

    /// Planned peak memory of [`BoxPlan::realise`], bytes: the output (which holds the spectrum in place),
    /// the three side planes for the special k3 planes (one per component), the column batches, and —
    /// unless the correction is off — the plan's cell-averaged factors of the low-wavenumber correction
    /// (72 bytes for each cell within its reach, which for a very elongated box can be many). Saturates
    /// at `u64::MAX` for a box too large to exist.
    pub fn peak_bytes(spec: &BoxSpec) -> u64 {
        let [n1, n2, n3] = spec.n.map(|n| n as u64);
        let mul = |a: u64, b: u64| a.saturating_mul(b);
        let batch = (mul(n2, n3) / 16).max(1);
        let averaged = if spec.low_wavenumber_correction == LowWavenumberCorrection::Off {
            0
        } else {
            let dk = [0, 1, 2].map(|a| 1.0 / (spec.n[a] as f64 * spec.spacing_m[a]));
            let dk_max = dk.iter().cloned().fold(0.0, f64::max);
            (0..3)
                .map(|a| 2 * ((4.0 * dk_max / dk[a]).ceil() as u64).min(spec.n[a] as u64 / 2) + 1)
                .fold(std::mem::size_of::<[[f64; 3]; 3]>() as u64, mul)
        };
        mul(mul(mul(12, n1), n2), n3)
            .saturating_add(mul(mul(24, n1), n2))
            .saturating_add(mul(mul(8, batch), n1))
            .saturating_add(averaged)
    }

    /// Exact expected covariance `E[u_i(x) u_j(x + r)] = Σ_k Φ_ij(k) cos(2πk·r) Δk³` of the
    /// discrete box, m²/s² (the full k-grid, each mode once).
    pub fn expected_covariance(&self, i: usize, j: usize, r_m: [f64; 3]) -> f64 {
        let s = &self.spec;
        let dk3: f64 = (0..3).map(|a| 1.0 / (s.n[a] as f64 * s.spacing_m[a])).product();
        // per-x1 partial sums in parallel, added in index order (the same result for any
        // thread count)
        let partial: Vec<f64> = (0..s.n[0])
            .into_par_iter()
            .map(|i1| {
                let mut sum = 0.0;
                for i2 in 0..s.n[1] {
                    for i3 in 0..s.n[2] {
                        let k = [
                            freq(i1, s.n[0], s.spacing_m[0]),
                            freq(i2, s.n[1], s.spacing_m[1]),
                            freq(i3, s.n[2], s.spacing_m[2]),
                        ];
                        let g = self.cell_factor(k);
                        let phi: f64 = (0..3).map(|d| g[i][d] * g[j][d]).sum();
                        let ph = 2.0 * PI * (k[0] * r_m[0] + k[1] * r_m[1] + k[2] * r_m[2]);
                        sum += phi * ph.cos();
                    }
                }
                sum
            })
            .collect();
        partial.iter().sum::<f64>() * dk3
    }

    /// Exact expected variances `E[u_c²] = Σ_k Φ_cc(k) Δk³` of the three components of the
    /// discrete box, m²/s² (every mode once, with the tensor the synthesis uses); divided by
    /// σ² they are the fractions of the continuum's variance that the box holds
    /// ([`BoxPlan::captured_fractions`]).
    ///
    /// `Φ_cc` is even in each of k1, k2, k3 (Eq. 9 holds the k_i in squares on the diagonal), and so is its
    /// cell average (sub-points placed symmetrically in each cell), so the sum runs over the indices
    /// `0 ≤ m ≤ N/2` of each axis only, each standing for its mirror images: weight 2 for `0 < m < N/2`,
    /// 1 for `m = 0` and, for an even N, the Nyquist index (one mode, taken at the −N/2 that `fftfreq`
    /// and the synthesis use) — an eighth of the modes, equal to the full sum to rounding. Summed per x1
    /// row in parallel and added in index order.
    pub fn expected_variances(&self) -> [f64; 3] {
        let s = &self.spec;
        let dk3: f64 = self.dk.iter().product();
        let weight = |m: usize, n: usize| if m == 0 || 2 * m == n { 1.0 } else { 2.0 };
        let partial: Vec<[f64; 3]> = (0..=s.n[0] / 2)
            .into_par_iter()
            .map(|i1| {
                let mut sum = [0.0; 3];
                let k1 = freq(i1, s.n[0], s.spacing_m[0]);
                for i2 in 0..=s.n[1] / 2 {
                    let w12 = weight(i1, s.n[0]) * weight(i2, s.n[1]);
                    for i3 in 0..=s.n[2] / 2 {
                        let g = self.cell_factor([k1, self.k2_axis[i2], freq(i3, s.n[2], s.spacing_m[2])]);
                        let w = w12 * weight(i3, s.n[2]);
                        for (c, v) in sum.iter_mut().enumerate() {
                            *v += w * (g[c][0] * g[c][0] + g[c][1] * g[c][1] + g[c][2] * g[c][2]);
                        }
                    }
                }
                sum
            })
            .collect();
        let mut total = [0.0; 3];
        for p in &partial {
            for c in 0..3 {
                total[c] += p[c];
            }
        }
        total.map(|v| v * dk3)
    }

    /// [`BoxPlan::expected_variances`] by the plain sum over every mode of the grid, for the
    /// test that the symmetric sum equals it.
    #[doc(hidden)]
    pub fn expected_variances_every_mode(&self) -> [f64; 3] {
        let s = &self.spec;
        let dk3: f64 = self.dk.iter().product();
        let mut total = [0.0; 3];
        for i1 in 0..s.n[0] {
            let k1 = freq(i1, s.n[0], s.spacing_m[0]);
            for i2 in 0..s.n[1] {
                for i3 in 0..s.n[2] {
                    let g = self.cell_factor([k1, self.k2_axis[i2], freq(i3, s.n[2], s.spacing_m[2])]);
                    for (c, v) in total.iter_mut().enumerate() {
                        *v += g[c][0] * g[c][0] + g[c][1] * g[c][1] + g[c][2] * g[c][2];
                    }
                }
            }
        }
        total.map(|v| v * dk3)
    }

    /// The fraction of σ² each component of the box holds in expectation (u, v, w):
    /// [`BoxPlan::expected_variances`] over σ². Below 1 by the energy at wavelengths shorter
    /// than two cells and, for a box narrow across, at scales it cannot hold; far above 1
    /// only for a narrow box synthesised without the low-wavenumber correction.
    pub fn captured_fractions(&self) -> [f64; 3] {
        let s2 = self.spec.sigma_m_s * self.spec.sigma_m_s;
        self.expected_variances().map(|v| v / s2)
    }

    /// Row `i1` of a special k3 plane (`i3` = 0 or the Nyquist index), all three
    /// components (`rows[c]`), Hermitian-completed: on these planes the mode at (−k1, −k2)
    /// is the conjugate of the one at (k1, k2), the one with the larger linear index taking
    /// its partner's value, and self-conjugate modes are real. Noise: one Xoshiro256++
    /// stream per (plane, canonical row) — a row and its partner row (−k1) draw the same
    /// numbers — three complex normals per k2 index, shared by the three components.
    pub(super) fn special_row(
        &self,
        seed: u64,
        i1: usize,
        i3: usize,
        dk: f64,
        noise: &mut Vec<[(f64, f64); 3]>,
        rows: [&mut [f32]; 3],
    ) {
        let s = &self.spec;
        let (n1, n2, n3) = (s.n[0], s.n[1], s.n[2]);
        let p1 = (n1 - i1) % n1;
        let canon = i1.min(p1);
        let mut rng = row_stream(seed, 0x5e1f, i3, canon);
        noise.clear();
        for _ in 0..n2 {
            let mut z = [(0.0, 0.0); 3];
            for zd in z.iter_mut() {
                *zd = (crate::rng::standard_normal(&mut rng), crate::rng::standard_normal(&mut rng));
            }
            noise.push(z);
        }
        let k1 = freq(canon, n1, s.spacing_m[0]);
        let k3 = i3 as f64 / (n3 as f64 * s.spacing_m[2]);
        let [r0, r1, r2] = rows;
        for i2 in 0..n2 {
            let p2 = (n2 - i2) % n2;
            let (own, partner) = (i1 * n2 + i2, p1 * n2 + p2);
            // (j1, j2): the canonical mode; j1 is always `canon`
            let (j2, conj, real) = if partner < own { (p2, true, false) } else { (i2, false, partner == own) };
            let g = self.cell_factor([k1, self.k2_axis[j2], k3]);
            let z = noise[j2].map(|(a, b)| {
                if real { Complex::new(a, 0.0) } else { Complex::new(a, b) * std::f64::consts::FRAC_1_SQRT_2 }
            });
            for (c, row) in [&mut *r0, &mut *r1, &mut *r2].into_iter().enumerate() {
                let u = (z[0] * g[c][0] + z[1] * g[c][1] + z[2] * g[c][2]) * dk;
                let u = if conj { u.conj() } else { u };
                row[2 * i2] = u.re as f32;
                row[2 * i2 + 1] = u.im as f32;
            }
        }
    }

    /// Synthesise the box for `seed`; `progress` is called with the fraction done.
    pub fn realise_with_progress(&self, seed: u64, progress: &(dyn Fn(f64) + Sync)) -> TurbulenceBox {
        self.synthesise(Some(seed), progress)
    }

    /// [`BoxPlan::realise_with_progress`], calling `sink(c, values)` with each component
    /// (c = 0, 1, 2 for u, v, w; the N1·N2·N3 values in the box's order) as soon as it is
    /// final, on a thread of its own while the next one is transformed — so a file can be
    /// written while the box is still being made. The box is the same, bit for bit; an error
    /// of `sink` stops the hand-over and is returned.
    pub fn realise_streaming<E: Send>(
        &self,
        seed: u64,
        progress: &(dyn Fn(f64) + Sync),
        sink: impl FnMut(usize, &[f32]) -> std::result::Result<(), E> + Send,
    ) -> std::result::Result<TurbulenceBox, E> {
        self.synthesise_streaming(Some(seed), progress, sink)
    }

    /// The same transforms as [`BoxPlan::realise`] on an all-zero spectrum, with the same
    /// memory: the bare-FFT floor that the synthesis is benchmarked against.
    #[doc(hidden)]
    pub fn fft_floor(&self) -> TurbulenceBox {
        self.synthesise(None, &|_| {})
    }

    /// Number of interior k3 planes (0 < i3 < N3/2) of the half spectrum.
    pub(super) fn interior_planes(&self) -> usize {
        let n3 = self.spec.n[2];
        if n3.is_multiple_of(2) { n3 / 2 - 1 } else { (n3 - 1) / 2 }
    }

    /// Interior modes of all three components for one x1 index `i1`, written into the three
    /// components' blocks (complex `[i3 − 1][i2]` at the start of each block). Noise: one
    /// Xoshiro256++ stream per (i3, i1) row, one complex normal per noise component d and
    /// mode, so the spectral factor and the noise are computed once per k. G is lower
    /// triangular; for M4 its last column is zero wherever k2² + k3² > 0 (the field is
    /// divergence-free, Φ has rank 2), which holds on every interior plane (k3 ≠ 0), so a
    /// correlated mode draws two complex normals, an uncorrelated one three.
    pub(super) fn interior_modes(&self, seed: u64, i1: usize, dk: f64, blocks: [&mut [f32]; 3]) {
        let s = &self.spec;
        let n2 = s.n[1];
        // z = (a + i b)/√2 · dk with a, b ~ N(0, 1): the constant goes into G
        let norm = std::f64::consts::FRAC_1_SQRT_2 * dk;
        let fc = self.fc.scaled(norm);
        let draws = match s.components {
            BoxComponents::Correlated if !self.corrected => 2,
            _ => 3,
        };
        let k1 = freq(i1, s.n[0], s.spacing_m[0]);
        let k2s = &self.k2_axis;
        let [b0, b1, b2] = blocks;
        // radial parts for |k2| of index j = min(i2, N2 − i2), shared by ±k2
        let mut radial = vec![[0.0; 6]; n2 / 2 + 1];
        for i3 in 1..=self.interior_planes() {
            let mut rng = row_stream(seed, 0x6d34, i3, i1);
            let k3 = i3 as f64 / (s.n[2] as f64 * s.spacing_m[2]);
            for (j, r) in radial.iter_mut().enumerate() {
                *r = fc.radial([k1, k2s[j], k3]);
            }
            for (i2, &k2) in k2s.iter().enumerate() {
                let k = [k1, k2, k3];
                let g = if self.is_corrected(k) {
                    self.averaged_factor(k).map(|row| row.map(|v| v * norm))
                } else {
                    fc.assemble(k, &radial[i2.min(n2 - i2)])
                };
                let mut z = [Complex::new(0.0, 0.0); 3];
                for zd in z.iter_mut().take(draws) {
                    let a = crate::rng::standard_normal(&mut rng);
                    let b = crate::rng::standard_normal(&mut rng);
                    *zd = Complex::new(a, b);
                }
                debug_assert!(draws == 3 || (g[0][2] == 0.0 && g[1][2] == 0.0 && g[2][2] == 0.0));
                // R&R Eq. 11: U(k) = G(k) N(k), G lower-triangular
                let u =
                    [z[0] * g[0][0], z[0] * g[1][0] + z[1] * g[1][1], z[0] * g[2][0] + z[1] * g[2][1] + z[2] * g[2][2]];
                let f = 2 * ((i3 - 1) * n2 + i2);
                for (blk, u) in [&mut *b0, &mut *b1, &mut *b2].into_iter().zip(u) {
                    blk[f] = u.re as f32;
                    blk[f + 1] = u.im as f32;
                }
            }
        }
    }

    /// Inverse FFT along x1 of every complex column of `data` (n1 blocks of `block` floats;
    /// column j of a block is the complex number at float `offset + 2 j`, j < `columns`),
    /// in rounds of at most `batch` columns gathered into `buf`: gather and transform in
    /// parallel over columns, scatter in parallel over blocks (no shared mutable state).
    pub(super) fn fft_columns(
        &self,
        data: &mut [f32],
        block: usize,
        offset: usize,
        columns: usize,
        batch: usize,
        buf: &mut Vec<Complex<f32>>,
    ) {
        let n1 = self.spec.n[0];
        let scratch_len = self.fft1.get_inplace_scratch_len();
        let mut start = 0;
        while start < columns {
            let nc = batch.min(columns - start);
            buf.clear();
            buf.resize(nc * n1, Complex::new(0.0, 0.0));
            let src: &[f32] = data;
            buf.par_chunks_mut(n1).enumerate().for_each_init(
                || vec![Complex::new(0.0f32, 0.0); scratch_len],
                |scratch, (j, col)| {
                    let f = offset + 2 * (start + j);
                    for (i1, v) in col.iter_mut().enumerate() {
                        let at = i1 * block + f;
                        *v = Complex::new(src[at], src[at + 1]);
                    }
                    self.fft1.process_with_scratch(col, scratch);
                },
            );
            let b: &[Complex<f32>] = buf;
            data.par_chunks_mut(block).enumerate().for_each(|(i1, blk)| {
                for j in 0..nc {
                    let v = b[j * n1 + i1];
                    let f = offset + 2 * (start + j);
                    blk[f] = v.re;
                    blk[f + 1] = v.im;
                }
            });
            start += nc;
        }
    }

    /// Inverse FFT along x2 of complex rows of `n2` numbers at float offsets
    /// `offset + 2 n2 r` (r < `rows`) in every block of `block` floats, in parallel.
    pub(super) fn fft_rows(&self, data: &mut [f32], block: usize, offset: usize, rows: usize) {
        let n2 = self.spec.n[1];
        let scratch_len = self.fft2.get_inplace_scratch_len();
        data.par_chunks_mut(block).for_each_init(
            || vec![Complex::new(0.0f32, 0.0); scratch_len],
            |scratch, blk| {
                let part = &mut blk[offset..offset + 2 * n2 * rows];
                let cplx: &mut [Complex<f32>] = bytemuck::cast_slice_mut(part);
                for row in cplx.chunks_exact_mut(n2) {
                    self.fft2.process_with_scratch(row, scratch);
                }
            },
        );
    }

    /// Synthesise the box for `seed`.
    pub fn realise(&self, seed: u64) -> TurbulenceBox {
        self.realise_with_progress(seed, &|_| {})
    }
}
