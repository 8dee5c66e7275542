//! PCG32 (O'Neill 2014): small, fast, and with independent streams for reproducible renders.

use super::sobol::unit_float;

/// A PCG-XSH-RR 64/32 generator.
#[derive(Debug, Clone)]
pub struct Rng {
    pub(super) state: u64,
    pub(super) increment: u64,
}

const MULTIPLIER: u64 = 6364136223846793005;

/// SplitMix64's finaliser: a bijective hash whose outputs look independent for nearby inputs.
#[inline(always)]
pub(super) fn mix64(mut x: u64) -> u64 {
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The state after `state`.
#[inline(always)]
pub(super) fn step(state: u64, increment: u64) -> u64 {
    state.wrapping_mul(MULTIPLIER).wrapping_add(increment)
}

/// The number a generator in `state` gives.
#[inline(always)]
pub(super) fn output(state: u64) -> u32 {
    let xorshifted = (((state >> 18) ^ state) >> 27) as u32;
    xorshifted.rotate_right((state >> 59) as u32)
}

impl Rng {
    /// A generator for `stream` of `seed`. Both the starting state and the increment are
    /// hashed from (seed, stream): PCG streams that share a state are correlated.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = Rng {
            state: mix64(seed ^ mix64(stream)),
            increment: (mix64(stream.wrapping_add(0x9e37_79b9_7f4a_7c15)) << 1) | 1,
        };
        rng.next_u32();
        rng
    }

    #[inline(always)]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = step(old, self.increment);
        output(old)
    }

    /// Uniform in [0, 1): the top 24 bits, so 1.0 is never returned.
    #[inline(always)]
    pub fn next_f32(&mut self) -> f32 {
        unit_float(self.next_u32())
    }

    #[inline(always)]
    pub fn next_vec2(&mut self) -> glam::Vec2 {
        glam::Vec2::new(self.next_f32(), self.next_f32())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        let a: Vec<u32> = (0..4)
            .map({
                let mut r = Rng::new(7, 1);
                move |_| r.next_u32()
            })
            .collect();
        let b: Vec<u32> = (0..4)
            .map({
                let mut r = Rng::new(7, 1);
                move |_| r.next_u32()
            })
            .collect();
        let c: Vec<u32> = (0..4)
            .map({
                let mut r = Rng::new(7, 2);
                move |_| r.next_u32()
            })
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    /// As the renderer uses them: a pixel's mean over its sample streams has the spread that
    /// the samples' own variance predicts, for each of the first draws of a sample.
    #[test]
    fn pixel_means_have_the_predicted_spread() {
        let (pixels, samples) = (400u64, 256u64);
        for draw in 0..8 {
            let z_scores: Vec<f64> = (0..pixels)
                .map(|pixel| {
                    let values: Vec<f64> = (0..samples)
                        .map(|sample| {
                            let mut rng = Rng::new(3, (pixel << 32) | sample);
                            (0..draw).for_each(|_| {
                                rng.next_u32();
                            });
                            rng.next_f32() as f64
                        })
                        .collect();
                    let mean = values.iter().sum::<f64>() / samples as f64;
                    (mean - 0.5) / (1.0 / 12.0 / samples as f64).sqrt()
                })
                .collect();
            let spread = (z_scores.iter().map(|z| z * z).sum::<f64>() / pixels as f64).sqrt();
            // The spread of n standard normals has standard error 1 / √(2n).
            let tolerance = 4.0 / (2.0 * pixels as f64).sqrt();
            assert!((spread - 1.0).abs() < tolerance, "draw {draw}: pixel means spread {spread:.3} σ");
        }
    }

    #[test]
    fn uniform_mean_within_four_sigma() {
        let mut rng = Rng::new(1, 0);
        let n = 100_000;
        let mean = (0..n).map(|_| rng.next_f32() as f64).sum::<f64>() / n as f64;
        let sigma = (1.0f64 / 12.0 / n as f64).sqrt();
        assert!((mean - 0.5).abs() < 4.0 * sigma, "mean {mean}");
    }
}
