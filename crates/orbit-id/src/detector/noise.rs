//! The noise floor of a periodogram (see `docs/model.md`, section "The identifier", subsection
//! "Noise correction").

/// Mean power of the noise in a periodogram, robust to the few bins that carry lines.
///
/// The periodogram of white Gaussian noise is exponentially distributed with mean μ. The
/// estimate is an iterated clipped mean: keep the bins below `T·μ` (T = 4), whose mean is
/// `κ·μ` with `κ = (1 − (1 + T)e^−T)/(1 − e^−T)`, divide by κ, repeat until it settles
/// (≤ 3 passes). It starts from the smallest of 8 block means (a block without lines is
/// already close). Every second bin is used: with a taper and zero padding neighbouring bins
/// are correlated anyway; the ≈ 500 used of the 1024 bins at the defaults estimate the floor
/// within about 5 % (power), i.e. the noise standard deviation within about 2.5 %.
pub(super) fn noise_floor(p: &[f64]) -> f64 {
    const T: f64 = 4.0;
    const BLOCKS: usize = 8;
    const STRIDE: usize = 2;
    let kappa = (1.0 - (1.0 + T) * (-T).exp()) / (1.0 - (-T).exp());
    let len = p.len().div_ceil(STRIDE);
    if len == 0 {
        return 0.0;
    }
    let per = len.div_ceil(BLOCKS);
    let mut mu = f64::INFINITY;
    let mut total = 0.0;
    for block in p.chunks(STRIDE * per) {
        let sum: f64 = block.iter().step_by(STRIDE).sum();
        total += sum;
        mu = mu.min(sum / block.len().div_ceil(STRIDE) as f64);
    }
    if mu.is_nan() || mu <= 0.0 {
        mu = total / len as f64;
    }
    for _ in 0..3 {
        let lim = T * mu;
        let (mut sum, mut cnt) = (0.0, 0.0);
        for &v in p.iter().step_by(STRIDE) {
            // Branch-free: the comparison is unpredictable on noise.
            let keep = if v <= lim { 1.0 } else { 0.0 };
            sum += keep * v;
            cnt += keep;
        }
        if cnt == 0.0 {
            break;
        }
        let next = sum / cnt / kappa;
        let settled = (mu - next).abs() <= 1e-3 * mu;
        mu = next;
        if settled {
            break;
        }
    }
    mu
}

#[cfg(test)]
mod tests {
    use super::*;
    use fixtures::synth::Rng;

    #[test]
    fn noise_floor_of_exponential_bins_with_lines() {
        let mut rng = Rng::new(77);
        let mut p: Vec<f64> = (0..4096).map(|_| -2.0 * rng.uniform().ln()).collect(); // mean 2
        for k in [10, 11, 12, 500, 501] {
            p[k] = 1e6;
        }
        let mu = noise_floor(&p);
        assert!((mu / 2.0 - 1.0).abs() < 0.06, "{mu}");
        assert_eq!(noise_floor(&[0.0; 64]), 0.0);
    }
}
