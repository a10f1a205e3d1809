//! The window as blocks of hops: each hop's samples become a block holding their moments (for
//! the circle fits) and their sums against the bore geometry, so that an analysis sums blocks
//! instead of samples and re-measures samples only when the geometry moves. See
//! `docs/model.md`, section "The identifier", subsections "Cues" and "Bore estimation".

use serde::{Deserialize, Serialize};

use crate::bore::{BoreState, Moments};

/// Band of the envelope share without noise, 1.
const ENVELOPE_SHARE_BAND: f64 = 0.01;

/// One hop of samples as the analyses see it: where it lies in the ring, its moments
/// (geometry free), and its sums against the bore geometry (recomputed when the geometry
/// moves).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Block {
    /// Ring index of the oldest sample.
    start: usize,
    len: usize,
    /// Moments of the samples in clearances of the prior, about the sensor zero.
    moments: Moments,
    /// Σ r/R_local about the estimated centre, and Σ (r/R_local)².
    ratio: f64,
    ratio2: f64,
    /// Σ max(0, 1 − r/R_local).
    short: f64,
    /// Number of samples with r/R_local within the envelope band of 1.
    at_envelope: f64,
    /// Σ r about the sensor zero, in clearances of the prior (the paper's rule).
    r0: f64,
}

impl Block {
    /// A new block of the samples `start .. start + len` of the ring `xs`, `ys`, with its
    /// geometry-free sums (`inv_c = 1/c₀`); its sums against the geometry are still to be
    /// measured.
    fn new(xs: &[f64], ys: &[f64], start: usize, len: usize, inv_c: f64) -> Block {
        let mut moments = Moments::default();
        let mut r0 = 0.0;
        for (u, v) in ring_points(xs, ys, start, len, inv_c) {
            moments.add(u, v, 1.0);
            r0 += (u * u + v * v).sqrt();
        }
        Block {
            start,
            len,
            moments,
            r0,
            ..Block::default()
        }
    }

    /// The block's samples, in clearances (`inv_c = 1/c₀`).
    pub fn points<'a>(
        &self,
        xs: &'a [f64],
        ys: &'a [f64],
        inv_c: f64,
    ) -> impl Iterator<Item = (f64, f64)> + Clone + 'a {
        ring_points(xs, ys, self.start, self.len, inv_c)
    }

    /// Measures the block's sums against the bore: Σ r/R_local, Σ (r/R_local)²,
    /// Σ max(0, 1 − r/R_local) and the count within `band` of the envelope.
    fn measure(&mut self, xs: &[f64], ys: &[f64], inv_c: f64, bore: &BoreState, band: f64) {
        let (cu, cv) = bore.centre();
        let (mut ratio, mut ratio2, mut short, mut env) = (0.0, 0.0, 0.0, 0.0);
        for (u, v) in self.points(xs, ys, inv_c) {
            let (du, dv) = (u - cu, v - cv);
            let r = (du * du + dv * dv).sqrt();
            let t = if r > 0.0 {
                r / bore.local_radius(du, dv)
            } else {
                0.0
            };
            ratio += t;
            ratio2 += t * t;
            short += (1.0 - t).max(0.0);
            env += if t >= 1.0 - band { 1.0 } else { 0.0 };
        }
        self.ratio = ratio;
        self.ratio2 = ratio2;
        self.short = short;
        self.at_envelope = env;
    }
}

/// The samples `start .. start + len` of the ring (wrapping), in clearances (`inv_c = 1/c₀`).
#[inline]
fn ring_points<'a>(
    xs: &'a [f64],
    ys: &'a [f64],
    start: usize,
    len: usize,
    inv_c: f64,
) -> impl Iterator<Item = (f64, f64)> + Clone + 'a {
    let l = xs.len();
    let first = len.min(l - start);
    let a = xs[start..start + first]
        .iter()
        .zip(&ys[start..start + first]);
    let b = xs[..len - first].iter().zip(&ys[..len - first]);
    a.chain(b).map(move |(&x, &y)| (x * inv_c, y * inv_c))
}

/// Sums over the blocks of the window, for the cues.
#[derive(Debug, Clone, Copy)]
pub(super) struct WindowSums {
    /// Samples.
    pub n: f64,
    /// Σ r/R_local, Σ max(0, 1 − r/R_local), samples at the envelope (see [`Block`]).
    pub ratio: f64,
    pub short: f64,
    pub at_envelope: f64,
    /// Σ r about the sensor zero, clearances.
    pub r0: f64,
}

/// The ring of blocks covering (at most) the window, oldest first, and the count of samples
/// not yet in a block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct Blocks {
    ring: Vec<Block>,
    /// Ring index of the oldest block.
    head: usize,
    count: usize,
    /// Samples accepted since the last analysis closed its block.
    open: usize,
}

impl Blocks {
    pub fn new(window_len: usize, hop: usize) -> Blocks {
        Blocks {
            ring: vec![Block::default(); capacity(window_len, hop)],
            head: 0,
            count: 0,
            open: 0,
        }
    }

    /// Back to no blocks, without allocating.
    pub fn reset(&mut self) {
        self.ring.fill(Block::default());
        self.head = 0;
        self.count = 0;
        self.open = 0;
    }

    /// Checks a ring restored from bytes against the window length `l` and the hop.
    pub fn check(&self, l: usize, hop: usize) -> Result<(), String> {
        let cap = capacity(l, hop);
        if self.ring.len() != cap
            || self.head >= cap
            || self.count > cap
            || self.open > l
            || self.ring.iter().any(|b| b.start >= l || b.len > l)
        {
            return Err(format!(
                "block ring of {} blocks (head {}, count {}, open {}), expected {cap} blocks for window_len = {l} and hop = {hop}",
                self.ring.len(),
                self.head,
                self.count,
                self.open,
            ));
        }
        Ok(())
    }

    /// One more sample accepted into the window.
    #[inline]
    pub fn add_sample(&mut self) {
        self.open += 1;
    }

    /// Blocks in the window.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The blocks, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &Block> {
        let cap = self.ring.len();
        (0..self.count).map(move |i| &self.ring[(self.head + i) % cap])
    }

    /// Closes the block of the samples taken since the last analysis (split into hops at the
    /// first analysis; the newest samples end just before `head` in the ring `xs`, `ys`),
    /// with their geometry-free sums, and evicts the blocks that left the window. Returns how
    /// many of the newest blocks are new.
    pub fn close(&mut self, xs: &[f64], ys: &[f64], head: usize, hop: usize, inv_c: f64) -> usize {
        let l = xs.len();
        let cap = self.ring.len();
        // Split the new samples into hops, the oldest chunk taking the remainder.
        let mut remaining = self.open;
        let mut start = (head + l - remaining) % l;
        let mut len = match remaining % hop {
            0 => hop.min(remaining),
            r => r,
        };
        let mut new_blocks = 0;
        while remaining > 0 {
            let slot = (self.head + self.count) % cap;
            self.ring[slot] = Block::new(xs, ys, start, len, inv_c);
            if self.count < cap {
                self.count += 1;
            } else {
                self.head = (self.head + 1) % cap;
            }
            new_blocks += 1;
            remaining -= len;
            start = (start + len) % l;
            len = hop.min(remaining);
        }
        self.open = 0;
        // Keep at most a window of samples.
        let mut total: usize = self.iter().map(|b| b.len).sum();
        while total > l && self.count > 1 {
            total -= self.ring[self.head].len;
            self.head = (self.head + 1) % cap;
            self.count -= 1;
            new_blocks = new_blocks.min(self.count);
        }
        new_blocks
    }

    /// The moments of all the window's samples.
    pub fn moments(&self) -> Moments {
        let mut m = Moments::default();
        for b in self.iter() {
            m.merge(&b.moments);
        }
        m
    }

    /// Samples, Σ r/R_local and Σ (r/R_local)² of the `k` oldest blocks.
    pub fn ratio_sums(&self, k: usize) -> (f64, f64, f64) {
        let (mut n, mut t1, mut t2) = (0.0, 0.0, 0.0);
        for b in self.iter().take(k) {
            n += b.len as f64;
            t1 += b.ratio;
            t2 += b.ratio2;
        }
        (n, t1, t2)
    }

    /// The sums of all blocks for the cues.
    pub fn sums(&self) -> WindowSums {
        let mut w = WindowSums {
            n: 0.0,
            ratio: 0.0,
            short: 0.0,
            at_envelope: 0.0,
            r0: 0.0,
        };
        for b in self.iter() {
            w.n += b.len as f64;
            w.ratio += b.ratio;
            w.short += b.short;
            w.at_envelope += b.at_envelope;
            w.r0 += b.r0;
        }
        w
    }

    /// Measures the blocks from the `from`-th oldest on against the bore geometry, with the
    /// envelope band widened for the noise `noise` per axis (clearances).
    pub fn measure(
        &mut self,
        from: usize,
        xs: &[f64],
        ys: &[f64],
        inv_c: f64,
        bore: &BoreState,
        noise: f64,
    ) {
        let band = ENVELOPE_SHARE_BAND + 2.0 * noise;
        let cap = self.ring.len();
        for i in from..self.count {
            self.ring[(self.head + i) % cap].measure(xs, ys, inv_c, bore, band);
        }
    }
}

/// Blocks the ring must hold: a window's worth of hops, plus the one being added.
fn capacity(window_len: usize, hop: usize) -> usize {
    window_len.div_ceil(hop.max(1)) + 2
}
