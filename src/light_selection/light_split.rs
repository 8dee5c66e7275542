//! Where the light BVH's build splits a group of emitters: the boundary between buckets of
//! centroids with the least orientation-aware surface area cost (Conty Estevez & Kulla 2018).

use glam::Vec3;

use crate::light::{bounds_of, spread_from, BoundedLight, LightBounds};

/// Buckets of the split search along the longest axis of the centroids.
const BUCKETS: usize = 12;

/// Two parts of a group of lights, the first `middle` of them and the rest, with the bounds of
/// each.
pub struct Halves {
    pub middle: usize,
    pub bounds: [LightBounds; 2],
}

/// Reorders `lights` (at least two) into two parts: at the cheapest of the bucket boundaries
/// along the centroids' longest axis, or at the median when there is none or `median_only`.
pub fn split(lights: &mut [BoundedLight], median_only: bool) -> Halves {
    let (low, high) = lights.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(low, high), light| {
        let centroid = light.bounds.centroid();
        (low.min(centroid), high.max(centroid))
    });
    let extent = high - low;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let median = |lights: &mut [BoundedLight]| {
        let middle = lights.len() / 2;
        lights.select_nth_unstable_by(middle, |a, b| {
            a.bounds.centroid()[axis].total_cmp(&b.bounds.centroid()[axis])
        });
        let (below, above) = lights.split_at(middle);
        Halves { middle, bounds: [bounds_of_lights(below), bounds_of_lights(above)] }
    };
    if extent[axis] <= 0.0 || median_only {
        return median(lights);
    }
    let bucket_of = |light: &BoundedLight| {
        let t = (light.bounds.centroid()[axis] - low[axis]) / extent[axis];
        ((t * BUCKETS as f32) as usize).min(BUCKETS - 1) as u8
    };
    let mut bucket_indices: Vec<u8> = lights.iter().map(bucket_of).collect();
    // Each bucket's bounds as `bounds_of` makes them: its axis first, then the spread from it.
    let mut buckets: [Option<LightBounds>; BUCKETS] = [None; BUCKETS];
    let mut axes = [Vec3::ZERO; BUCKETS];
    for (light, &bucket) in lights.iter().zip(&bucket_indices) {
        let bucket = bucket as usize;
        axes[bucket] += light.bounds.axis;
        buckets[bucket] =
            Some(buckets[bucket].map_or(light.bounds, |b| b.with_box_and_power_of(&light.bounds)));
    }
    for (bucket, axis) in buckets.iter_mut().zip(axes) {
        if let Some(b) = bucket {
            (b.axis, b.cos_theta_o) = (axis.normalize_or_zero(), if axis == Vec3::ZERO { -1.0 } else { 1.0 });
        }
    }
    for (light, &bucket) in lights.iter().zip(&bucket_indices) {
        if let Some(b) = &mut buckets[bucket as usize] {
            b.cos_theta_o = b.cos_theta_o.min(spread_from(b.axis, &light.bounds));
        }
    }
    let union = |a: Option<LightBounds>, b: &Option<LightBounds>| match (a, b) {
        (Some(a), Some(b)) => Some(a.union(b)),
        (a, b) => a.or(*b),
    };
    // below[k]: buckets 0..=k; above[k]: buckets k+1.., by one sweep each way.
    let below: Vec<Option<LightBounds>> = buckets
        .iter()
        .scan(None, |all, b| {
            *all = union(*all, b);
            Some(*all)
        })
        .collect();
    let mut above: Vec<Option<LightBounds>> = buckets
        .iter()
        .rev()
        .scan(None, |all, b| {
            *all = union(*all, b);
            Some(*all)
        })
        .collect();
    above.reverse();
    let best = (0..BUCKETS - 1)
        .filter_map(|boundary| {
            let bounds = [below[boundary]?, above[boundary + 1]?];
            Some((boundary, bounds, bounds[0].cost() + bounds[1].cost()))
        })
        .min_by(|a, b| a.2.total_cmp(&b.2));
    let Some((boundary, bounds, _)) = best else {
        return median(lights);
    };
    let mut middle = 0;
    for index in 0..lights.len() {
        if bucket_indices[index] as usize <= boundary {
            lights.swap(index, middle);
            bucket_indices.swap(index, middle);
            middle += 1;
        }
    }
    if middle == 0 || middle == lights.len() {
        return median(lights);
    }
    Halves { middle, bounds }
}

pub fn bounds_of_lights(lights: &[BoundedLight]) -> LightBounds {
    bounds_of(lights.iter().map(|light| &light.bounds)).expect("a group has lights")
}
