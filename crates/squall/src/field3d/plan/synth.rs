//! The FFT synthesis of a box (Eq. 11): the modes drawn into the output itself, then the
//! inverse transforms component by component, each component handed on (to a writer) as
//! soon as it is final.

#[allow(unused_imports)]
use super::*;

impl BoxPlan {
    /// Synthesise (or, without a seed, run the same transforms on zeros: the floor).
    ///
    /// Memory: the output itself holds the spectrum. Each component's block for x1 index
    /// i1 (N2·N3 floats) first holds that component's interior half-spectrum modes
    /// (complex `[i3−1][i2]`, 0 < i3 < N3/2) followed by the k3 = 0 and (even N3) Nyquist
    /// planes, which are real after the 2-D transforms because their modes are Hermitian in
    /// (k1, k2); the special planes are synthesised one at a time, the three components
    /// together in three side planes of N1·N2 complex numbers. The complex-to-real transform along x3 then overwrites each
    /// block with its N2·N3 real values through an N2·N3 scratch per thread. Peak: 12 bytes
    /// per point for the output, 24/N3 for the side planes, ≤ 0.5 for the column batches.
    pub(in crate::field3d) fn synthesise(&self, seed: Option<u64>, progress: &(dyn Fn(f64) + Sync)) -> TurbulenceBox {
        let none = |_: usize, _: &[f32]| Ok::<(), std::convert::Infallible>(());
        match self.synthesise_streaming(seed, progress, none) {
            Ok(b) => b,
            Err(e) => match e {},
        }
    }

    /// [`BoxPlan::synthesise`], handing each component to `sink` as soon as it is final (u,
    /// then v, then w), on a thread of its own while the next component is transformed; an
    /// error of `sink` stops the hand-over and is returned once the transforms are done.
    pub(in crate::field3d) fn synthesise_streaming<E: Send>(
        &self,
        seed: Option<u64>,
        progress: &(dyn Fn(f64) + Sync),
        mut sink: impl FnMut(usize, &[f32]) -> std::result::Result<(), E> + Send,
    ) -> std::result::Result<TurbulenceBox, E> {
        let s = self.spec;
        let (n1, n2, n3) = (s.n[0], s.n[1], s.n[2]);
        let even = n3.is_multiple_of(2);
        let m = self.interior_planes();
        let block = n2 * n3;
        let (dc_off, nyq_off) = (2 * m * n2, 2 * m * n2 + n2);
        let dk = (0..3).map(|a| 1.0 / (s.n[a] as f64 * s.spacing_m[a])).product::<f64>().sqrt();
        let npts = n1 * n2 * n3;
        let mut data = vec![0f32; 3 * npts];
        // 1. interior modes of all three components in one pass (the floor writes its
        //    zeros instead, so both touch the same pages in the same order)
        match seed {
            Some(seed) => {
                let (r0, rest) = data.split_at_mut(npts);
                let (r1, r2) = rest.split_at_mut(npts);
                r0.par_chunks_mut(block)
                    .zip(r1.par_chunks_mut(block))
                    .zip(r2.par_chunks_mut(block))
                    .enumerate()
                    .for_each(|(i1, ((b0, b1), b2))| self.interior_modes(seed, i1, dk, [b0, b1, b2]));
            }
            None => data.par_chunks_mut(block).for_each(|b| b.fill(0.0)),
        }
        let batch = (block / 16).max(1);
        let mut buf = Vec::new();
        // 2. the special planes (k3 = 0, Nyquist), one at a time, all three components at
        //    once (one noise draw and one factor per mode) in three side planes; their real
        //    parts go into the blocks' slots after the interior half-spectrum
        let specials: &[(usize, usize)] = if even { &[(0, dc_off), (n3 / 2, nyq_off)] } else { &[(0, dc_off)] };
        let mut sides = [vec![0f32; 2 * n1 * n2], vec![0f32; 2 * n1 * n2], vec![0f32; 2 * n1 * n2]];
        for &(i3, off) in specials {
            let [p0, p1, p2] = &mut sides;
            match seed {
                Some(seed) => p0
                    .par_chunks_mut(2 * n2)
                    .zip(p1.par_chunks_mut(2 * n2))
                    .zip(p2.par_chunks_mut(2 * n2))
                    .enumerate()
                    .for_each_init(
                        || Vec::with_capacity(n2),
                        |noise, (i1, ((r0, r1), r2))| self.special_row(seed, i1, i3, dk, noise, [r0, r1, r2]),
                    ),
                None => sides.iter_mut().for_each(|p| p.fill(0.0)),
            }
            for (c, side) in sides.iter_mut().enumerate() {
                self.fft_rows(side, 2 * n2, 0, 1);
                self.fft_columns(side, 2 * n2, 0, n2, batch, &mut buf);
                let sd: &[f32] = side;
                data[c * npts..(c + 1) * npts].par_chunks_mut(block).enumerate().for_each(|(i1, blk)| {
                    for i2 in 0..n2 {
                        blk[off + i2] = sd[2 * (i1 * n2 + i2)];
                    }
                });
            }
        }
        drop(sides);
        progress(0.25);
        // 3–4 per component; a finished component goes to the sink's thread at once
        let (r0, rest) = data.split_at_mut(npts);
        let (r1, r2) = rest.split_at_mut(npts);
        let sunk = std::thread::scope(|scope| {
            let (tx, rx) = std::sync::mpsc::channel::<(usize, &[f32])>();
            let writer = scope.spawn(move || {
                for (c, region) in rx {
                    sink(c, region)?;
                }
                Ok(())
            });
            for (c, region) in [r0, r1, r2].into_iter().enumerate() {
                // 3. interior planes: inverse FFT along x2, then x1
                self.fft_rows(region, block, 0, m);
                self.fft_columns(region, block, 0, m * n2, batch, &mut buf);
                progress(0.25 + 0.75 * (c as f64 + 0.6) / 3.0);
                // 4. complex-to-real along x3, block by block in place (through a scratch copy)
                region.par_chunks_mut(block).for_each_init(
                    || {
                        (
                            vec![0f32; block],
                            self.c2r3.make_input_vec(),
                            self.c2r3.make_output_vec(),
                            self.c2r3.make_scratch_vec(),
                        )
                    },
                    |(tmp, line, res, scratch), blk| {
                        tmp.copy_from_slice(blk);
                        for i2 in 0..n2 {
                            line[0] = Complex::new(tmp[dc_off + i2], 0.0);
                            for i3 in 1..=m {
                                let f = 2 * ((i3 - 1) * n2 + i2);
                                line[i3] = Complex::new(tmp[f], tmp[f + 1]);
                            }
                            if even {
                                line[n3 / 2] = Complex::new(tmp[nyq_off + i2], 0.0);
                            }
                            let _ = self.c2r3.process_with_scratch(line, res, scratch);
                            blk[i2 * n3..(i2 + 1) * n3].copy_from_slice(res);
                        }
                    },
                );
                progress(0.25 + 0.75 * (c as f64 + 1.0) / 3.0);
                let done: &[f32] = region;
                // a closed channel means the sink failed: its error is returned below
                let _ = tx.send((c, done));
            }
            drop(tx);
            writer.join().unwrap_or_else(|p| std::panic::resume_unwind(p))
        });
        sunk?;
        Ok(TurbulenceBox { n: s.n, spacing_m: s.spacing_m, sigma_m_s: s.sigma_m_s, data })
    }
}
