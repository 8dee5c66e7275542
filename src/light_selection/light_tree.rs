//! A four-wide BVH over the emitters that have a place and an orientation (triangles and
//! spheres): sampling descends from the root choosing each child by its importance as seen
//! from the receiver, four children at once, and the probability of any one emitter is found
//! again by walking the same choices down to its leaf.

use glam::Vec4;

use super::importance::{ChildBounds, WIDTH};
use super::light_split::split;
use crate::light::Receiver;
use crate::light::{BoundedLight, LightBounds};
use crate::math::float_error::ONE_BELOW;

/// Below this many emitters, or this deep, subtrees are built on the calling thread (joining
/// subtrees built apart copies their nodes).
const PARALLEL_MIN: usize = 4096;
const PARALLEL_DEPTH: u32 = 2;
/// Two bits a level: a trail of 32 levels fits in 64 bits. Below this depth the build splits
/// at medians, which needs at most 16 levels more for 2³² emitters.
const MEDIAN_DEPTH: u32 = 16;
/// A child that is an emitter rather than a node; and no child at all.
const LEAF: u32 = 1 << 31;
const EMPTY: u32 = u32::MAX;

#[derive(Debug, Clone, Copy)]
struct LightNode {
    children: ChildBounds,
    /// The children's bounds differ in power alone (the two triangles of a quad light share a
    /// box and a normal), so their importances stand in the ratios of their powers from any
    /// receiver, and choosing by power spares their evaluation.
    by_power: bool,
    /// The children's probabilities by power, found once: what `by_power` nodes choose by, and
    /// what any node falls back on where no child has importance.
    power_probabilities: Option<[f32; WIDTH]>,
    /// Per lane: a node's index, an emitter's index with `LEAF` set, or `EMPTY`.
    links: [u32; WIDTH],
}

/// The turns from the root to an emitter's leaf: bits 2k and 2k + 1 are the lane at depth k.
#[derive(Debug, Clone, Copy, Default)]
struct Trail {
    bits: u64,
    depth: u32,
}

impl Trail {
    fn child(self, lane: usize) -> Trail {
        Trail { bits: self.bits | ((lane as u64) << (2 * self.depth)), depth: self.depth + 1 }
    }

    #[inline(always)]
    fn lane(&self, depth: u32) -> usize {
        (self.bits >> (2 * depth) & 3) as usize
    }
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
    /// Where u fell within the chosen emitter's share, rescaled to [0, 1).
    pub remapped: f32,
}

struct Subtree {
    nodes: Vec<LightNode>,
    trails: Vec<(usize, Trail)>,
}

impl LightTree {
    /// `None` without lights; `emitter_count` sizes the per-emitter table.
    pub fn build(mut lights: Vec<BoundedLight>, emitter_count: usize) -> Option<Self> {
        if lights.is_empty() || lights.len() >= LEAF as usize {
            return None;
        }
        let subtree = build_subtree(&mut lights, Trail::default());
        let mut trails = vec![None; emitter_count];
        for (emitter, trail) in subtree.trails {
            trails[emitter] = Some(trail);
        }
        Some(LightTree { nodes: subtree.nodes, trails })
    }

    /// `None` when no emitter in the tree can light the receiver.
    #[inline(always)]
    pub fn sample(&self, receiver: Receiver, u: f32) -> Option<TreeChoice> {
        let (mut index, mut probability, mut u) = (0, 1.0, u);
        loop {
            let probabilities = self.child_probabilities(index, receiver)?;
            let (lane, remapped) = choose(probabilities, u);
            probability *= probabilities[lane];
            let link = self.nodes[index].links[lane];
            if link & LEAF != 0 {
                return Some(TreeChoice { emitter: (link & !LEAF) as usize, probability, remapped });
            }
            (index, u) = (link as usize, remapped);
        }
    }

    /// Each emitter's probability, where it is the same from every receiver: a tree of one
    /// node whose children differ in power alone (a quad light's two triangles).
    pub fn fixed_probabilities(&self) -> Option<Vec<(usize, f32)>> {
        let [root] = self.nodes.as_slice() else { return None };
        let probabilities = root.power_probabilities.filter(|_| root.by_power)?;
        let leaves = root.links.iter().zip(probabilities).filter(|(&link, _)| link != EMPTY);
        Some(leaves.map(|(&link, probability)| ((link & !LEAF) as usize, probability)).collect())
    }

    /// The probability that `sample` from this receiver chooses `emitter`.
    #[inline(always)]
    pub fn probability(&self, receiver: Receiver, emitter: usize) -> f32 {
        let Some(Some(trail)) = self.trails.get(emitter) else {
            return 0.0;
        };
        let (mut index, mut probability) = (0, 1.0);
        for depth in 0..trail.depth {
            let Some(probabilities) = self.child_probabilities(index, receiver) else {
                return 0.0;
            };
            let lane = trail.lane(depth);
            probability *= probabilities[lane];
            index = self.nodes[index].links[lane] as usize;
        }
        probability
    }

    /// The probabilities of a node's children: by importance, or by power where none has any
    /// (the parent's bounds are looser than its children's), so that the probabilities of all
    /// emitters sum to one. `None` at the root when no child has importance. Children that
    /// differ in power alone are chosen by power from every receiver: where none of them has
    /// importance, the light they send is zero and so is what their samples add.
    #[inline(always)]
    fn child_probabilities(&self, index: usize, receiver: Receiver) -> Option<[f32; WIDTH]> {
        let node = &self.nodes[index];
        let children = &node.children;
        if node.by_power {
            return node.power_probabilities;
        }
        match normalized(children.importances(receiver)) {
            None if index == 0 => None,
            None => node.power_probabilities,
            some => some,
        }
    }
}

/// Weights scaled to sum to one; `None` where they sum to zero or overflow.
#[inline(always)]
fn normalized(weights: Vec4) -> Option<[f32; WIDTH]> {
    let total = weights.element_sum();
    (total > 0.0 && total.is_finite()).then(|| (weights / total).to_array())
}

/// The lane that `u` falls in by the probabilities (the first whose share ends above it, of
/// those with a share; else the last of them), and `u` rescaled within it. Branch-free: `u`
/// is random, so a loop that stops at the lane mispredicts every other time.
#[inline(always)]
fn choose(probabilities: [f32; WIDTH], u: f32) -> (usize, f32) {
    let (mut below, mut lane, mut start, mut found) = (0.0, 0, 0.0, false);
    for (index, &probability) in probabilities.iter().enumerate() {
        let has_share = probability > 0.0 || probability.is_nan();
        let take = has_share && !found;
        (lane, start) = if take { (index, below) } else { (lane, start) };
        found |= take && u < below + probability;
        below += if has_share { probability } else { 0.0 };
    }
    (lane, ((u - start) / probabilities[lane]).clamp(0.0, ONE_BELOW))
}

/// A group of lights under one child of a node, and their bounds.
struct Group<'a> {
    lights: &'a mut [BoundedLight],
    bounds: LightBounds,
}

/// Up to `WIDTH` groups of the lights, by splitting them in two and each half in two again.
fn groups(lights: &mut [BoundedLight], depth: u32) -> Vec<Group<'_>> {
    if lights.len() <= WIDTH {
        // Every light a leaf of this node: no split could do better.
        return lights.chunks_mut(1).map(|light| Group { bounds: light[0].bounds, lights: light }).collect();
    }
    let median_only = depth >= MEDIAN_DEPTH;
    let halves = split(lights, median_only);
    let (below, above) = lights.split_at_mut(halves.middle);
    let mut groups = Vec::with_capacity(WIDTH);
    for half in [below, above] {
        if half.len() <= 2 {
            groups.extend(half.chunks_mut(1).map(|light| Group { bounds: light[0].bounds, lights: light }));
            continue;
        }
        let quarters = split(half, median_only);
        let (first, second) = half.split_at_mut(quarters.middle);
        let [first_bounds, second_bounds] = quarters.bounds;
        groups.extend([
            Group { lights: first, bounds: first_bounds },
            Group { lights: second, bounds: second_bounds },
        ]);
    }
    groups
}

/// A node whose children are yet to be linked: their bounds, and leaves linked already.
fn node_over(groups: &[Group]) -> LightNode {
    // A leaf's lane holds its emitter's own bounds.
    let bounds: Vec<LightBounds> = groups
        .iter()
        .map(|group| if group.lights.len() == 1 { group.lights[0].bounds } else { group.bounds })
        .collect();
    let mut links = [EMPTY; WIDTH];
    for (link, group) in links.iter_mut().zip(groups) {
        if group.lights.len() == 1 {
            *link = group.lights[0].emitter as u32 | LEAF;
        }
    }
    let children = ChildBounds::new(&bounds);
    let power_probabilities = normalized(children.power);
    LightNode { children, by_power: differ_in_power_alone(&bounds), power_probabilities, links }
}

fn differ_in_power_alone(bounds: &[LightBounds]) -> bool {
    let geometry = |b: &LightBounds| (b.min, b.max, b.axis, b.cos_theta_o, b.cos_theta_e);
    bounds.windows(2).all(|pair| geometry(&pair[0]) == geometry(&pair[1]))
}

fn build_subtree(lights: &mut [BoundedLight], trail: Trail) -> Subtree {
    if lights.len() < PARALLEL_MIN || trail.depth >= PARALLEL_DEPTH {
        let mut subtree =
            Subtree { nodes: Vec::with_capacity(lights.len() / 2), trails: Vec::with_capacity(lights.len()) };
        build_into(lights, trail, &mut subtree);
        return subtree;
    }
    let mut groups = groups(lights, trail.depth);
    let mut subtree = Subtree { nodes: vec![node_over(&groups)], trails: Vec::new() };
    let built: Vec<Option<Subtree>> = {
        use rayon::prelude::*;
        groups
            .par_iter_mut()
            .enumerate()
            .map(|(lane, group)| {
                (group.lights.len() > 1).then(|| build_subtree(group.lights, trail.child(lane)))
            })
            .collect()
    };
    for (lane, (group, child)) in groups.iter().zip(built).enumerate() {
        match child {
            None => subtree.trails.push((group.lights[0].emitter, trail.child(lane))),
            Some(child) => append(&mut subtree, lane, child),
        }
    }
    subtree
}

/// Places a child subtree after the nodes so far, as the root's child in `lane`.
fn append(subtree: &mut Subtree, lane: usize, child: Subtree) {
    let offset = subtree.nodes.len() as u32;
    subtree.nodes[0].links[lane] = offset;
    subtree.nodes.extend(child.nodes.into_iter().map(|mut node| {
        for link in node.links.iter_mut().filter(|link| **link & LEAF == 0) {
            *link += offset;
        }
        node
    }));
    subtree.trails.extend(child.trails);
}

/// Builds depth first into one subtree's arrays, on this thread; `lights` are at least one.
fn build_into(lights: &mut [BoundedLight], trail: Trail, out: &mut Subtree) {
    if lights.len() == 1 {
        // Only a tree of one emitter has a leaf for a root.
        let bounds = lights[0].bounds;
        out.nodes.push(node_over(&[Group { lights, bounds }]));
        out.trails.push((lights[0].emitter, trail.child(0)));
        return;
    }
    let at = out.nodes.len();
    let groups = groups(lights, trail.depth);
    out.nodes.push(node_over(&groups));
    for (lane, group) in groups.into_iter().enumerate() {
        if group.lights.len() == 1 {
            out.trails.push((group.lights[0].emitter, trail.child(lane)));
        } else {
            out.nodes[at].links[lane] = out.nodes.len() as u32;
            build_into(group.lights, trail.child(lane), out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plain loop that stops at the chosen lane.
    fn choose_by_loop(probabilities: [f32; WIDTH], u: f32) -> (usize, f32) {
        let (mut below, mut chosen) = (0.0, (0, 0.0));
        for (lane, &probability) in probabilities.iter().enumerate() {
            if probability <= 0.0 {
                continue;
            }
            chosen = (lane, below);
            if u < below + probability {
                break;
            }
            below += probability;
        }
        let (lane, start) = chosen;
        (lane, ((u - start) / probabilities[lane]).clamp(0.0, ONE_BELOW))
    }

    #[test]
    fn the_branch_free_choice_is_the_loops_bit_for_bit() {
        let mut rng = crate::sampling::Rng::new(11, 0);
        for case in 0..20_000 {
            // Zeros, shares that sum to a little under or over one, and u at the edges.
            let mut weights = [0.0; WIDTH].map(|_| if rng.next_f32() < 0.3 { 0.0 } else { rng.next_f32() });
            weights[case % WIDTH] += 0.01;
            let total: f32 = weights.iter().sum();
            let probabilities = weights.map(|w| w / total);
            let u = match case % 5 {
                0 => 0.0,
                1 => ONE_BELOW,
                _ => rng.next_f32(),
            };
            let (fast, slow) = (choose(probabilities, u), choose_by_loop(probabilities, u));
            assert_eq!((fast.0, fast.1.to_bits()), (slow.0, slow.1.to_bits()), "{probabilities:?}, u = {u}");
        }
    }
}
