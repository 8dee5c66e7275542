//! A fast 64-bit hash of bytes, stable across platforms and releases: it tells whether a file
//! changed (job hashes, checkpoint identity) and whether a file was cut or damaged. Not a
//! cryptographic hash.

use super::input::InputError;

const MULTIPLIER: u64 = 0x9e37_79b9_7f4a_7c15;
const LANES: usize = 4;

/// Hashes bytes fed in any pieces: the result depends only on their concatenation.
#[derive(Debug, Clone)]
pub struct ContentHasher {
    lanes: [u64; LANES],
    pending: Vec<u8>,
    length: u64,
}

impl Default for ContentHasher {
    fn default() -> Self {
        ContentHasher {
            lanes: [1, 2, 3, 4].map(|n: u64| n.wrapping_mul(MULTIPLIER)),
            pending: Vec::new(),
            length: 0,
        }
    }
}

impl ContentHasher {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn update(&mut self, mut bytes: &[u8]) {
        self.length += bytes.len() as u64;
        if !self.pending.is_empty() {
            let take = (8 * LANES - self.pending.len()).min(bytes.len());
            self.pending.extend_from_slice(&bytes[..take]);
            bytes = &bytes[take..];
            if self.pending.len() < 8 * LANES {
                return;
            }
            let block = std::mem::take(&mut self.pending);
            self.mix_block(&block);
        }
        let mut blocks = bytes.chunks_exact(8 * LANES);
        blocks.by_ref().for_each(|block| self.mix_block(block));
        self.pending.extend_from_slice(blocks.remainder());
    }

    fn mix_block(&mut self, block: &[u8]) {
        for (lane, word) in self.lanes.iter_mut().zip(block.chunks_exact(8)) {
            let word = u64::from_le_bytes(word.try_into().expect("8 bytes"));
            *lane = (*lane ^ word).wrapping_mul(MULTIPLIER).rotate_left(29);
        }
    }

    pub fn finish(&self) -> u64 {
        let mut hash = self.length.wrapping_mul(MULTIPLIER);
        let mut tail = self.pending.clone();
        tail.resize(8 * LANES, 0);
        let mut lanes = self.lanes;
        for (lane, word) in lanes.iter_mut().zip(tail.chunks_exact(8)) {
            *lane = (*lane ^ u64::from_le_bytes(word.try_into().expect("8 bytes"))).wrapping_mul(MULTIPLIER);
        }
        for lane in lanes {
            hash = (hash ^ lane ^ (lane >> 31)).wrapping_mul(MULTIPLIER).rotate_left(27);
        }
        hash ^ (hash >> 32)
    }
}

pub fn hash_bytes(bytes: &[u8]) -> u64 {
    let mut hasher = ContentHasher::new();
    hasher.update(bytes);
    hasher.finish()
}

/// The hash of a regular file's contents, read in pieces.
pub fn hash_file(path: &std::path::Path) -> Result<u64, InputError> {
    use std::io::Read;
    super::input::check_regular_file(path)?;
    let mut file = std::fs::File::open(path)?;
    let mut hasher = ContentHasher::new();
    let mut buffer = vec![0u8; 1 << 20];
    loop {
        match file.read(&mut buffer) {
            Ok(0) => return Ok(hasher.finish()),
            Ok(n) => hasher.update(&buffer[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e.into()),
        }
    }
}

/// A hash as 16 hexadecimal digits, as files and records show it.
pub fn hex(hash: u64) -> String {
    format!("{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_of_any_size_give_the_hash_of_the_whole() {
        let bytes: Vec<u8> = (0..1000u32).map(|i| (i.wrapping_mul(2654435761) >> 13) as u8).collect();
        let whole = hash_bytes(&bytes);
        for piece in [1, 7, 31, 32, 33, 100, 999] {
            let mut hasher = ContentHasher::new();
            bytes.chunks(piece).for_each(|chunk| hasher.update(chunk));
            assert_eq!(hasher.finish(), whole, "pieces of {piece}");
        }
    }

    #[test]
    fn one_changed_bit_or_length_changes_the_hash() {
        let bytes = vec![0u8; 200];
        let base = hash_bytes(&bytes);
        for bit in 0..200 * 8 {
            let mut changed = bytes.clone();
            changed[bit / 8] ^= 1 << (bit % 8);
            assert_ne!(hash_bytes(&changed), base, "bit {bit}");
        }
        for length in 0..200 {
            assert_ne!(hash_bytes(&bytes[..length]), base, "length {length}");
        }
    }
}
