//! A BVH over the emitters that have a place and an orientation (triangles and spheres):
//! sampling descends from the root choosing each child by its importance as seen from the
//! shading point and normal, and the probability of any one emitter is found again by walking
//! the same choices down to its leaf.

use glam::Vec3;

use super::light_bounds::{bounds_of, spread_from, LightBounds};

/// Buckets of the split search along the longest axis of the centroids.
const BUCKETS: usize = 12;
/// Below this many emitters, or this deep, subtrees are built on the calling thread (joining
/// subtrees built apart copies their nodes).
const PARALLEL_MIN: usize = 4096;
const PARALLEL_DEPTH: u32 = 3;
/// A trail of left/right turns fits in 64 bits; deeper subtrees are split at the median.
const MAX_DEPTH: u32 = 60;

#[derive(Debug, Clone, Copy)]
struct LightNode {
    bounds: LightBounds,
    /// A leaf's emitter, or an interior node's second child (its first child follows it).
    link: u32,
    leaf: bool,
}

/// The turns from the root to an emitter's leaf: bit k set means the second child at depth k.
#[derive(Debug, Clone, Copy, Default)]
struct Trail {
    bits: u64,
    depth: u32,
}

impl Trail {
    fn child(self, second: bool) -> Trail {
        Trail { bits: self.bits | ((second as u64) << self.depth), depth: self.depth + 1 }
    }
}

/// An emitter's index and bounds, as the build takes them.
#[derive(Debug, Clone, Copy)]
pub struct BoundedLight {
    pub emitter: usize,
    pub bounds: LightBounds,
}

#[derive(Debug, Clone)]
pub struct LightTree {
    nodes: Vec<LightNode>,
    /// Per emitter index: the trail to its leaf, if it is in the tree.
    trails: Vec<Option<Trail>>,
}

/// An emitter chosen by the tree, with the probability of that choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TreeChoice {
    pub emitter: usize,
    pub probability: f32,
}

struct Subtree {
    nodes: Vec<LightNode>,
    trails: Vec<(usize, Trail)>,
}

impl LightTree {
    /// `None` without lights; `emitter_count` sizes the per-emitter table.
    pub fn build(mut lights: Vec<BoundedLight>, emitter_count: usize) -> Option<Self> {
        if lights.is_empty() {
            return None;
        }
        let subtree = build_subtree(&mut lights, Trail::default());
        let mut trails = vec![None; emitter_count];
        for (emitter, trail) in subtree.trails {
            trails[emitter] = Some(trail);
        }
        Some(LightTree { nodes: subtree.nodes, trails })
    }

    pub fn sample(&self, point: Vec3, normal: Vec3, u: f32) -> Option<TreeChoice> {
        let mut index = 0;
        let mut probability = 1.0;
        let mut u = u;
        if self.nodes[0].leaf && self.nodes[0].bounds.importance(point, normal) <= 0.0 {
            return None;
        }
        loop {
            let node = &self.nodes[index];
            if node.leaf {
                return Some(TreeChoice { emitter: node.link as usize, probability });
            }
            let first = self.first_probability(index, point, normal)?;
            if u < first {
                (index, probability, u) = (index + 1, probability * first, (u / first).min(ONE_BELOW));
            } else {
                let second = 1.0 - first;
                let remapped = ((u - first) / second).min(ONE_BELOW);
                (index, probability, u) = (node.link as usize, probability * second, remapped);
            }
        }
    }

    /// The probability that `sample` from this point and normal chooses `emitter`.
    pub fn probability(&self, point: Vec3, normal: Vec3, emitter: usize) -> f32 {
        let Some(Some(trail)) = self.trails.get(emitter) else {
            return 0.0;
        };
        if self.nodes[0].leaf {
            return if self.nodes[0].bounds.importance(point, normal) > 0.0 { 1.0 } else { 0.0 };
        }
        let mut index = 0;
        let mut probability = 1.0;
        for depth in 0..trail.depth {
            let Some(first) = self.first_probability(index, point, normal) else {
                return 0.0;
            };
            let second = trail.bits >> depth & 1 == 1;
            probability *= if second { 1.0 - first } else { first };
            index = if second { self.nodes[index].link as usize } else { index + 1 };
        }
        probability
    }

    /// The probability of an interior node's first child: by importance, or by power where
    /// neither child has any (the node's own bounds are looser than its children's), so that
    /// the probabilities of all emitters always sum to one.
    fn first_probability(&self, index: usize, point: Vec3, normal: Vec3) -> Option<f32> {
        let (first, second) =
            (&self.nodes[index + 1].bounds, &self.nodes[self.nodes[index].link as usize].bounds);
        let by = |a: f32, b: f32| (a + b > 0.0 && (a + b).is_finite()).then(|| a / (a + b));
        by(first.importance(point, normal), second.importance(point, normal))
            .or_else(|| by(first.power, second.power))
    }
}

/// The largest f32 below 1.
pub const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

fn build_subtree(lights: &mut [BoundedLight], trail: Trail) -> Subtree {
    if lights.len() < PARALLEL_MIN || trail.depth >= PARALLEL_DEPTH {
        let mut subtree =
            Subtree { nodes: Vec::with_capacity(2 * lights.len()), trails: Vec::with_capacity(lights.len()) };
        build_into(lights, trail, &mut subtree);
        return subtree;
    }
    let bounds = bounds_of(lights.iter().map(|light| &light.bounds)).expect("a subtree has lights");
    let middle = split(lights, trail.depth);
    let (below, above) = lights.split_at_mut(middle);
    let (first, second) =
        rayon::join(|| build_subtree(below, trail.child(false)), || build_subtree(above, trail.child(true)));
    join(bounds, first, second)
}

/// Builds depth first into one subtree's arrays, on this thread.
fn build_into(lights: &mut [BoundedLight], trail: Trail, out: &mut Subtree) {
    let bounds = bounds_of(lights.iter().map(|light| &light.bounds)).expect("a subtree has lights");
    if lights.len() == 1 {
        out.nodes.push(LightNode { bounds, link: lights[0].emitter as u32, leaf: true });
        out.trails.push((lights[0].emitter, trail));
        return;
    }
    let at = out.nodes.len();
    out.nodes.push(LightNode { bounds, link: 0, leaf: false });
    let middle = split(lights, trail.depth);
    let (below, above) = lights.split_at_mut(middle);
    build_into(below, trail.child(false), out);
    out.nodes[at].link = out.nodes.len() as u32;
    build_into(above, trail.child(true), out);
}

/// The node over two subtrees, laid out depth first: the node, the first subtree, the second.
fn join(bounds: LightBounds, first: Subtree, second: Subtree) -> Subtree {
    let second_start = 1 + first.nodes.len() as u32;
    let mut nodes = Vec::with_capacity(second_start as usize + second.nodes.len());
    nodes.push(LightNode { bounds, link: second_start, leaf: false });
    let shift = |offset: u32| {
        move |node: LightNode| match node.leaf {
            true => node,
            false => LightNode { link: node.link + offset, ..node },
        }
    };
    nodes.extend(first.nodes.into_iter().map(shift(1)));
    nodes.extend(second.nodes.into_iter().map(shift(second_start)));
    let mut trails = first.trails;
    trails.extend(second.trails);
    Subtree { nodes, trails }
}

/// Reorders `lights` and returns where the second child's begin: the cheapest of the bucket
/// boundaries along the centroids' longest axis, or the median when there is none or the
/// trail is too deep.
fn split(lights: &mut [BoundedLight], depth: u32) -> usize {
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
        middle
    };
    if extent[axis] <= 0.0 || depth >= MAX_DEPTH {
        return median(lights);
    }
    let bucket_of = |light: &BoundedLight| {
        let t = (light.bounds.centroid()[axis] - low[axis]) / extent[axis];
        ((t * BUCKETS as f32) as usize).min(BUCKETS - 1)
    };
    // Each bucket's bounds as `bounds_of` makes them: its axis first, then the spread from it.
    let mut buckets: [Option<LightBounds>; BUCKETS] = [None; BUCKETS];
    let mut axes = [Vec3::ZERO; BUCKETS];
    for light in lights.iter() {
        let bucket = bucket_of(light);
        axes[bucket] += light.bounds.axis;
        buckets[bucket] =
            Some(buckets[bucket].map_or(light.bounds, |b| b.with_box_and_power_of(&light.bounds)));
    }
    for (bucket, axis) in buckets.iter_mut().zip(axes) {
        if let Some(b) = bucket {
            (b.axis, b.cos_theta_o) = (axis.normalize_or_zero(), if axis == Vec3::ZERO { -1.0 } else { 1.0 });
        }
    }
    for light in lights.iter() {
        if let Some(b) = &mut buckets[bucket_of(light)] {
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
        .filter_map(|boundary| Some((boundary, below[boundary]?.cost() + above[boundary + 1]?.cost())))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let Some((boundary, _)) = best else {
        return median(lights);
    };
    let mut middle = 0;
    for index in 0..lights.len() {
        if bucket_of(&lights[index]) <= boundary {
            lights.swap(index, middle);
            middle += 1;
        }
    }
    if middle == 0 || middle == lights.len() {
        return median(lights);
    }
    middle
}
