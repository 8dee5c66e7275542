//! MIS weights for two techniques (Veach & Guibas 1995), from each one's n_i · p_i; the
//! optimal and variance-aware weights add per-pixel parameters from a pilot (`pilot.rs`).

use crate::settings::HeuristicName;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Heuristic {
    Balance,
    /// Exponent β.
    Power(f32),
    Maximum,
    /// Techniques below α · the largest n·p are dropped; the rest are balanced.
    Cutoff(f32),
    /// w = 1/2 for each technique that can produce the sample: the lecture's bad baseline.
    Average,
    /// Balance plus a control variate Σ α_i p_i, α per pixel (balance where none is set).
    Optimal,
    /// Balance with counts n_i scaled per pixel by 1 / variance (balance where none is set).
    VarianceAware,
}

impl Heuristic {
    pub fn new(name: HeuristicName, power_beta: f32, cutoff_alpha: f32) -> Self {
        match name {
            HeuristicName::Balance => Heuristic::Balance,
            HeuristicName::Power => Heuristic::Power(power_beta),
            HeuristicName::Maximum => Heuristic::Maximum,
            HeuristicName::Cutoff => Heuristic::Cutoff(cutoff_alpha),
            HeuristicName::Average => Heuristic::Average,
            HeuristicName::Optimal => Heuristic::Optimal,
            HeuristicName::VarianceAware => Heuristic::VarianceAware,
        }
    }

    /// Whether the weights take per-pixel parameters from a pilot.
    #[inline(always)]
    pub fn is_adaptive(&self) -> bool {
        matches!(self, Heuristic::Optimal | Heuristic::VarianceAware)
    }

    /// Weight of the technique with density `this` (= n·p) against the other's `other`.
    /// The two weights of a sample always sum to 1 when `this` > 0; a technique that cannot
    /// produce the sample (density 0) leaves the whole weight to the other.
    #[inline(always)]
    pub fn weight(&self, this: f32, other: f32) -> f32 {
        if this.is_nan() || this <= 0.0 {
            return 0.0;
        }
        if other.is_nan() || other <= 0.0 {
            return 1.0;
        }
        match *self {
            Heuristic::Balance | Heuristic::Optimal | Heuristic::VarianceAware => balance(this, other),
            // Written as 1 / (1 + (o/t)^β) so that large densities do not overflow.
            Heuristic::Power(beta) => 1.0 / (1.0 + power(other / this, beta)),
            Heuristic::Maximum => match this.partial_cmp(&other) {
                Some(std::cmp::Ordering::Greater) => 1.0,
                Some(std::cmp::Ordering::Less) => 0.0,
                _ => 0.5,
            },
            Heuristic::Cutoff(alpha) => {
                let threshold = alpha * this.max(other);
                match (this >= threshold, other >= threshold) {
                    (false, _) => 0.0,
                    (true, false) => 1.0,
                    (true, true) => balance(this, other),
                }
            }
            Heuristic::Average => 0.5,
        }
    }
}

/// x^β, with the usual β = 2 as one product rather than a call to `powf`.
fn power(x: f32, beta: f32) -> f32 {
    if beta == 2.0 {
        x * x
    } else {
        x.powf(beta)
    }
}

fn balance(this: f32, other: f32) -> f32 {
    this / (this + other)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_of_a_sample_sum_to_one() {
        let heuristics = [
            Heuristic::Balance,
            Heuristic::Power(2.0),
            Heuristic::Power(3.0),
            Heuristic::Maximum,
            Heuristic::Cutoff(0.1),
            Heuristic::Average,
        ];
        let densities = [1e-30f32, 1e-3, 0.05, 0.5, 1.0, 3.0, 1e6, 1e30];
        for h in heuristics {
            for &a in &densities {
                for &b in &densities {
                    let sum = h.weight(a, b) + h.weight(b, a);
                    assert!((sum - 1.0).abs() < 1e-6, "{h:?} {a} {b}: {sum}");
                }
                assert_eq!(h.weight(a, 0.0), 1.0, "{h:?}: alone");
                assert_eq!(h.weight(0.0, a), 0.0, "{h:?}: cannot produce");
            }
        }
    }

    #[test]
    fn heuristics_have_their_textbook_values() {
        assert!((Heuristic::Balance.weight(1.0, 3.0) - 0.25).abs() < 1e-7);
        assert!((Heuristic::Power(2.0).weight(1.0, 3.0) - 0.1).abs() < 1e-7);
        assert_eq!(Heuristic::Maximum.weight(1.0, 3.0), 0.0);
        assert_eq!(Heuristic::Cutoff(0.1).weight(0.2, 3.0), 0.0);
        assert!((Heuristic::Cutoff(0.1).weight(1.0, 3.0) - 0.25).abs() < 1e-7);
        assert_eq!(Heuristic::Average.weight(1.0, 3.0), 0.5);
    }
}
