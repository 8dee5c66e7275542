//! What a render has taken so far: pixel samples `start..end` of every pixel, as sums. Renders
//! from sample 0 add each pass to one film; renders from a later sample keep one film per pass,
//! so that a merge adds those passes to the samples before them in the order one render would.

use crate::integrator::RayCounts;
use crate::render::film::Film;
use crate::render::pilot::PilotReport;

#[derive(Debug, Clone, PartialEq)]
pub struct Accumulation {
    pub start: u32,
    pub end: u32,
    /// One film of sums from sample 0, or one per pass.
    pub layers: Vec<Film>,
    pub passes: u32,
    pub rays: RayCounts,
    /// Render time of every pass so far, in this process and the ones it resumed.
    pub seconds: f64,
    /// The MIS pilot this process ran before its passes, if the heuristic takes one.
    pub pilot: Option<PilotReport>,
}

impl Accumulation {
    pub fn new(start: u32) -> Self {
        Accumulation {
            start,
            end: start,
            layers: Vec::new(),
            passes: 0,
            rays: RayCounts::default(),
            seconds: 0.0,
            pilot: None,
        }
    }

    /// The film the next pass of `samples` samples adds to.
    pub fn next_pass(&mut self, width: u32, height: u32, samples: u32) -> &mut Film {
        if self.start > 0 || self.layers.is_empty() {
            self.layers.push(Film::new(width, height));
        }
        self.passes += 1;
        self.end += samples;
        let film = self.layers.last_mut().expect("a layer was pushed");
        film.samples += samples;
        film
    }

    /// Every layer added in order: the image's sums.
    pub fn film(&self) -> Option<Film> {
        let (first, rest) = self.layers.split_first()?;
        let mut film = first.clone();
        rest.iter().for_each(|layer| film.add_film(layer));
        Some(film)
    }
}
