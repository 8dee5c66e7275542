//! A discrete distribution over indices, sampled by inverting its cumulative sum.

/// An index drawn with the probability it was drawn with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteSample {
    pub index: usize,
    pub probability: f32,
    /// Where u fell within the chosen entry's share of [0, 1), rescaled to [0, 1).
    pub remapped: f32,
}

/// Tables up to this long are sampled by counting, longer ones by binary search.
const SHORT: usize = 8;

#[derive(Debug, Clone, PartialEq)]
pub struct Discrete {
    /// cdf[i] = P(index ≤ i); the last entry is 1.
    cdf: Vec<f64>,
}

impl Discrete {
    /// From non-negative weights; `None` when there are none or they sum to zero.
    pub fn new(weights: &[f64]) -> Option<Self> {
        let total: f64 = weights.iter().sum();
        if weights.is_empty() || total.is_nan() || total <= 0.0 || !total.is_finite() {
            return None;
        }
        let mut running = 0.0;
        let cdf = weights
            .iter()
            .map(|w| {
                running += w;
                running / total
            })
            .collect();
        Some(Discrete { cdf })
    }

    #[inline(always)]
    pub fn probability(&self, index: usize) -> f32 {
        (self.cdf[index] - self.cdf_below(index)) as f32
    }

    #[inline(always)]
    fn cdf_below(&self, index: usize) -> f64 {
        if index == 0 {
            0.0
        } else {
            self.cdf[index - 1]
        }
    }

    #[inline(always)]
    pub fn sample(&self, u: f32) -> DiscreteSample {
        let target = u as f64;
        // The first entry whose cdf exceeds u: zero-weight entries never do. A few entries are
        // counted without a branch (u is random: a search mispredicts every other step).
        let index = match self.cdf.len() <= SHORT {
            true => {
                let mut below = 0;
                for &c in &self.cdf {
                    below += (c <= target) as usize;
                }
                below
            }
            false => self.cdf.partition_point(|&c| c <= target),
        };
        let index = index.min(self.cdf.len() - 1);
        let below = self.cdf_below(index);
        let share = self.cdf[index] - below;
        DiscreteSample {
            index,
            probability: share as f32,
            remapped: (((target - below) / share) as f32).clamp(0.0, 1.0 - f32::EPSILON / 2.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequencies_follow_weights_and_zero_weights_are_never_drawn() {
        let distribution = Discrete::new(&[1.0, 0.0, 3.0]).unwrap();
        assert_eq!(distribution.probability(1), 0.0);
        let mut counts = [0usize; 3];
        let n = 100_000;
        let mut rng = crate::sampling::Rng::new(3, 9);
        for _ in 0..n {
            let s = distribution.sample(rng.next_f32());
            assert_eq!(s.probability, distribution.probability(s.index));
            counts[s.index] += 1;
        }
        assert_eq!(counts[1], 0);
        let p = counts[0] as f64 / n as f64;
        let sigma = (0.25f64 * 0.75 / n as f64).sqrt();
        assert!((p - 0.25).abs() < 4.0 * sigma, "{p}");
        assert!(Discrete::new(&[0.0, 0.0]).is_none());
        assert!(Discrete::new(&[]).is_none());
    }
}
