//! The first two dimensions of the Sobol sequence, Owen-scrambled by hashing (Laine & Karras
//! 2011; Burley 2020, "Practical Hash-based Owen Scrambling"). Any prefix of 2^k points of one
//! scrambled dimension pair is stratified like a (0, 2)-sequence in base 2.

/// Dimension 1 of the Sobol sequence, bit-mirrored. Its generator matrix is Pascal's triangle
/// mod 2 (column j has row i set when i's bits are a subset of j's, by Lucas's theorem), so bit
/// i of the mirrored point is the XOR of the index bits j ⊇ i: a superset transform over the
/// five bits of a position, five shift-and-XOR steps with no table, which vectorize.
#[inline(always)]
fn mirrored_second(index: u32) -> u32 {
    let mut bits = index;
    bits ^= (bits >> 1) & 0x5555_5555;
    bits ^= (bits >> 2) & 0x3333_3333;
    bits ^= (bits >> 4) & 0x0f0f_0f0f;
    bits ^= (bits >> 8) & 0x00ff_00ff;
    bits ^ ((bits >> 16) & 0x0000_ffff)
}

/// A random permutation of 32-bit values in which every bit depends only on the bits below it:
/// applied to a bit-mirrored value, it is a nested uniform (Owen) scramble of the bits above.
#[inline(always)]
fn laine_karras_permutation(mut x: u32, seed: u32) -> u32 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c);
    x ^= x.wrapping_mul(0xb82f_1e52);
    x ^= x.wrapping_mul(0xc7af_e638);
    x ^= x.wrapping_mul(0x8d22_f6e6);
    x
}

/// `value` (a point's 32 fractional bits) Owen-scrambled with `seed`.
#[cfg(any(test, feature = "internals"))]
pub fn owen_scramble(value: u32, seed: u32) -> u32 {
    laine_karras_permutation(value.reverse_bits(), seed).reverse_bits()
}

/// Owen-scrambles an index given bit-mirrored: aligned blocks of 2^k indices go to aligned
/// blocks, shuffled within.
#[inline(always)]
pub fn shuffle_mirrored_index(mirrored_index: u32, seed: u32) -> u32 {
    laine_karras_permutation(mirrored_index, seed).reverse_bits()
}

/// Point `index` of Sobol dimension 0 (van der Corput: the index mirrored), Owen-scrambled.
#[inline(always)]
pub fn scrambled_first(index: u32, seed: u32) -> u32 {
    laine_karras_permutation(index, seed).reverse_bits()
}

/// Point `index` of Sobol dimension 1, Owen-scrambled.
#[inline(always)]
pub fn scrambled_second(index: u32, seed: u32) -> u32 {
    laine_karras_permutation(mirrored_second(index), seed).reverse_bits()
}

/// 32 fractional bits as a float in [0, 1): the top 24, so 1.0 is never returned.
#[inline(always)]
pub fn unit_float(bits: u32) -> f32 {
    (bits >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// Whether 2^k points (32-bit coordinates) fall one per elementary interval of every shape.
#[cfg(test)]
pub(super) fn is_zero_two_net(points: &[(u32, u32)]) -> bool {
    let bits = points.len().trailing_zeros();
    (0..=bits).all(|x_bits| {
        let y_bits = bits - x_bits;
        let mut seen = vec![false; points.len()];
        points.iter().all(|&(x, y)| {
            let cell = ((x as u64 >> (32 - x_bits)) << y_bits | (y as u64 >> (32 - y_bits))) as usize;
            !std::mem::replace(&mut seen[cell % points.len()], true)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dimension 1's generator columns, from the primitive polynomial x + 1: v_k = v_{k-1} ⊕ (v_{k-1} >> 1).
    fn second_columns() -> [u32; 32] {
        let (mut columns, mut column, mut k) = ([0u32; 32], 1u32 << 31, 0);
        while k < 32 {
            columns[k] = column;
            column ^= column >> 1;
            k += 1;
        }
        columns
    }

    /// Point `index` of Sobol dimension 0 or 1, unscrambled, from the generator columns.
    fn sobol_bits(index: u32, dimension: u32) -> u32 {
        match dimension {
            0 => index.reverse_bits(),
            _ => (0..32).filter(|k| index >> k & 1 == 1).fold(0, |bits, k| bits ^ second_columns()[k]),
        }
    }

    /// The shift-and-XOR form against the generator columns, on every single bit and on hashed indices.
    #[test]
    fn dimension_one_without_a_table_is_the_generator_matrix() {
        let singles = (0..32).map(|bit| 1u32 << bit);
        let hashed = (0..20_000u32).map(|i| i.wrapping_mul(0x9e37_79b9).rotate_left(i % 32) ^ i);
        for index in singles.chain(hashed) {
            assert_eq!(mirrored_second(index).reverse_bits(), sobol_bits(index, 1), "index {index:#x}");
        }
    }

    #[test]
    fn the_fast_forms_are_the_scrambles_of_the_sequence() {
        for (index, seed) in [(0u32, 0u32), (1, 7), (255, 0xdead_beef), (0x8000_0001, 3), (u32::MAX, 1 << 31)]
        {
            assert_eq!(scrambled_first(index, seed), owen_scramble(sobol_bits(index, 0), seed));
            assert_eq!(scrambled_second(index, seed), owen_scramble(sobol_bits(index, 1), seed));
            assert_eq!(shuffle_mirrored_index(index.reverse_bits(), seed), owen_scramble(index, seed));
        }
    }

    #[test]
    fn scrambled_prefixes_are_zero_two_nets() {
        for (seed_x, seed_y) in [(0, 0), (0x1234_5678, 0x9abc_def0), (7, 1 << 31)] {
            for size in [4, 64, 1024] {
                let points: Vec<(u32, u32)> = (0..size)
                    .map(|i| {
                        (owen_scramble(sobol_bits(i, 0), seed_x), owen_scramble(sobol_bits(i, 1), seed_y))
                    })
                    .collect();
                assert!(is_zero_two_net(&points), "{size} points, seeds {seed_x:x} {seed_y:x}");
            }
        }
    }

    #[test]
    fn a_shuffled_power_of_two_prefix_is_an_aligned_block_of_the_sequence() {
        for seed in [1, 0xdead_beef, 1 << 31] {
            for size in [16u32, 256] {
                let mut blocks: Vec<u32> = (0..size).map(|i| owen_scramble(i, seed) / size).collect();
                blocks.dedup();
                assert_eq!(blocks.len(), 1, "{size} shuffled indices, seed {seed:x}, span blocks {blocks:?}");
                let points: Vec<(u32, u32)> = (0..size)
                    .map(|i| owen_scramble(i, seed))
                    .map(|i| (owen_scramble(sobol_bits(i, 0), 3), owen_scramble(sobol_bits(i, 1), 4)))
                    .collect();
                assert!(is_zero_two_net(&points), "{size} points, seed {seed:x}");
            }
        }
    }

    #[test]
    fn the_byte_tables_give_the_generator_matrix_product() {
        for index in [0u32, 1, 2, 3, 255, 256, 0x8000_0001, 0xdead_beef, u32::MAX] {
            assert_eq!(mirrored_second(index).reverse_bits(), sobol_bits(index, 1), "index {index:x}");
        }
    }

    #[test]
    fn the_second_dimension_starts_as_sobol_does() {
        let first: Vec<f32> = (0..8).map(|i| unit_float(sobol_bits(i, 1))).collect();
        assert_eq!(first, [0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875]);
    }

    #[test]
    fn scrambling_moves_points_but_keeps_each_one_in_its_stratum() {
        let (seed_a, seed_b) = (11, 12);
        let moved = (0..256).filter(|&i| owen_scramble(sobol_bits(i, 0), seed_a) != sobol_bits(i, 0)).count();
        assert!(moved > 200, "only {moved} of 256 points moved");
        let a: Vec<u32> = (0..256).map(|i| owen_scramble(sobol_bits(i, 0), seed_a) >> 24).collect();
        let b: Vec<u32> = (0..256).map(|i| owen_scramble(sobol_bits(i, 0), seed_b) >> 24).collect();
        let mut sorted_a = a.clone();
        sorted_a.sort_unstable();
        assert_eq!(sorted_a, (0..256).collect::<Vec<u32>>(), "256 points, one per 1/256 stratum");
        assert_ne!(a, b, "two seeds give two scrambles");
    }
}
