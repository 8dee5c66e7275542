//! Per-pixel sums of samples and of their squares: means for the image, variances for tests.

use glam::{DVec3, Vec3};

#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel accumulated so far.
    pub samples: u32,
    sum: Vec<DVec3>,
    sum_squares: Vec<DVec3>,
}

/// One pixel's accumulated samples.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PixelSums {
    pub sum: DVec3,
    pub sum_squares: DVec3,
}

impl PixelSums {
    /// Adds one sample's value.
    #[inline(always)]
    pub fn add(&mut self, value: crate::math::color::Rgb) {
        let value = value.as_dvec3();
        self.sum += value;
        self.sum_squares += value * value;
    }
}

impl Film {
    pub fn new(width: u32, height: u32) -> Self {
        let pixels = (width * height) as usize;
        Film {
            width,
            height,
            samples: 0,
            sum: vec![DVec3::ZERO; pixels],
            sum_squares: vec![DVec3::ZERO; pixels],
        }
    }

    pub fn add(&mut self, x: u32, y: u32, sums: &PixelSums) {
        let index = (y * self.width + x) as usize;
        self.sum[index] += sums.sum;
        self.sum_squares[index] += sums.sum_squares;
    }

    /// Adds another film's sums pixel by pixel, and its samples.
    pub fn add_film(&mut self, other: &Film) {
        self.sum.iter_mut().zip(&other.sum).for_each(|(a, b)| *a += *b);
        self.sum_squares.iter_mut().zip(&other.sum_squares).for_each(|(a, b)| *a += *b);
        self.samples += other.samples;
    }

    /// Each pixel's sums, row by row.
    pub fn pixel_sums(&self) -> impl Iterator<Item = PixelSums> + '_ {
        self.sum.iter().zip(&self.sum_squares).map(|(&sum, &sum_squares)| PixelSums { sum, sum_squares })
    }

    /// A film of `samples` samples from each pixel's sums, row by row; `None` unless there is one per pixel.
    pub fn from_pixel_sums(width: u32, height: u32, samples: u32, pixels: Vec<PixelSums>) -> Option<Self> {
        if pixels.len() != width as usize * height as usize {
            return None;
        }
        let sum = pixels.iter().map(|p| p.sum).collect();
        let sum_squares = pixels.iter().map(|p| p.sum_squares).collect();
        Some(Film { width, height, samples, sum, sum_squares })
    }

    pub fn mean(&self, x: u32, y: u32) -> Vec3 {
        (self.sum[(y * self.width + x) as usize] / self.samples.max(1) as f64).as_vec3()
    }

    /// Unbiased sample variance of one pixel's samples, per channel.
    pub fn sample_variance(&self, x: u32, y: u32) -> Vec3 {
        let index = (y * self.width + x) as usize;
        let n = self.samples as f64;
        if n < 2.0 {
            return Vec3::ZERO;
        }
        let mean = self.sum[index] / n;
        ((self.sum_squares[index] / n - mean * mean).max(DVec3::ZERO) * (n / (n - 1.0))).as_vec3()
    }

    /// Row-major means, row 0 at the top.
    pub fn means(&self) -> Vec<Vec3> {
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .map(|(x, y)| self.mean(x, y))
            .collect()
    }
}
