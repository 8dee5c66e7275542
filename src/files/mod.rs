//! Files in and out: regular inputs only, outputs that appear together or not at all, EXR,
//! RGBE and PNG images, content hashes, and progress over long reads.

pub mod content_hash;
pub mod image_file;
pub mod input;
pub mod outputs;
pub mod read_progress;
pub mod rgbe_image;
pub mod texture_image;
