//! A piecewise-constant density over [0, 1)², one cell per texel: rows by their marginal,
//! then a column by the row's conditional, then a uniform point inside the cell.

use glam::Vec2;

use super::Discrete;

/// A point of the unit square with its density there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarSample {
    pub point: Vec2,
    /// Density per unit area of [0, 1)².
    pub pdf: f32,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Distribution2D {
    width: usize,
    height: usize,
    rows: Discrete,
    /// One conditional per row with any weight; `None` for empty rows, which are never chosen.
    columns: Vec<Option<Discrete>>,
}

impl Distribution2D {
    /// From row-major non-negative cell weights; `None` when they all vanish.
    pub fn new(width: usize, height: usize, weights: &[f64]) -> Option<Self> {
        debug_assert_eq!(weights.len(), width * height);
        let row_sums: Vec<f64> = weights.chunks(width).map(|row| row.iter().sum()).collect();
        Some(Distribution2D {
            width,
            height,
            rows: Discrete::new(&row_sums)?,
            columns: weights.chunks(width).map(Discrete::new).collect(),
        })
    }

    #[inline(always)]
    pub fn sample(&self, u: Vec2) -> PlanarSample {
        let row = self.rows.sample(u.y);
        let columns = self.columns[row.index].as_ref().expect("a chosen row has weight");
        let column = columns.sample(u.x);
        PlanarSample {
            point: Vec2::new(
                (column.index as f32 + column.remapped) / self.width as f32,
                (row.index as f32 + row.remapped) / self.height as f32,
            ),
            pdf: row.probability * column.probability * (self.width * self.height) as f32,
        }
    }

    /// Density at a point of [0, 1)².
    #[inline(always)]
    pub fn pdf(&self, point: Vec2) -> f32 {
        let column = ((point.x * self.width as f32) as usize).min(self.width - 1);
        let row = ((point.y * self.height as f32) as usize).min(self.height - 1);
        match &self.columns[row] {
            Some(columns) => {
                self.rows.probability(row) * columns.probability(column) * (self.width * self.height) as f32
            }
            None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    #[test]
    fn samples_land_in_cells_with_their_probability_and_pdf_agrees() {
        let weights = [1.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0, 1.0, 1.0];
        let distribution = Distribution2D::new(3, 3, &weights).unwrap();
        let total: f64 = weights.iter().sum();
        let mut counts = [0usize; 9];
        let mut rng = Rng::new(4, 4);
        let n = 90_000;
        for _ in 0..n {
            let s = distribution.sample(rng.next_vec2());
            let cell = (s.point.y * 3.0) as usize * 3 + (s.point.x * 3.0) as usize;
            assert!((s.pdf - distribution.pdf(s.point)).abs() < 1e-5);
            assert!((s.pdf as f64 - 9.0 * weights[cell] / total).abs() < 1e-5);
            counts[cell] += 1;
        }
        for (cell, &count) in counts.iter().enumerate() {
            let p = weights[cell] / total;
            let sigma = (p * (1.0 - p) / n as f64).sqrt();
            assert!((count as f64 / n as f64 - p).abs() <= 4.0 * sigma, "cell {cell}");
        }
        assert!(Distribution2D::new(2, 1, &[0.0, 0.0]).is_none());
    }
}
