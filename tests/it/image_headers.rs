//! Image headers that claim more pixels than their files could hold are refused from the header,
//! before the image is allocated: a 16384 × 16384 claim in a file of a few hundred bytes.

use std::path::Path;

use crate::support::common::{scratch, stderr, veach, write};

const CLAIMED: u32 = 16384;

/// A scene whose environment (`.exr`, `.hdr`) or diffuse texture (`.png`, `.jpg`) is `image`.
fn scene_reading(dir: &Path, image: &str) -> std::path::PathBuf {
    write(dir, "mesh.obj", "v -1 0 -1\nv -1 0 1\nv 1 0 1\nf 1 2 3\n");
    let uses = if image.ends_with(".exr") || image.ends_with(".hdr") {
        format!("[environment]\nfile = \"{image}\"\n\n[[mesh]]\nfile = \"mesh.obj\"\n")
    } else {
        format!(
            "[[texture]]\nname = \"t\"\ntype = \"bitmap\"\nfile = \"{image}\"\n\n\
             [[material]]\nname = \"m\"\ntype = \"diffuse\"\nalbedo_texture = \"t\"\n\n\
             [[mesh]]\nfile = \"mesh.obj\"\nmaterial = \"m\"\n"
        )
    };
    let camera = "[camera]\neye = [0.0, 1.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 40.0\n\n[film]\nwidth = 8\nheight = 8\n\n";
    write(dir, "scene.toml", &format!("{camera}{uses}"))
}

fn assert_refused_from_header(dir: &Path, image: &str) {
    let scene = scene_reading(dir, image);
    let out = dir.join("out.exr");
    let run = veach(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let error = stderr(&run);
    assert!(!run.status.success(), "{image} rendered");
    assert!(error.contains("the header claims") && error.contains("(cut short?)"), "{image}: {error}");
    assert_eq!(error.lines().count(), 1, "{error}");
    assert!(!out.exists());
}

/// `bytes` with the 4-byte big-endian width and height at `at` set to the claim.
fn claim_size(mut bytes: Vec<u8>, at: usize, big_endian: bool) -> Vec<u8> {
    let size = if big_endian { CLAIMED.to_be_bytes() } else { CLAIMED.to_le_bytes() };
    bytes[at..at + 4].copy_from_slice(&size);
    bytes[at + 4..at + 8].copy_from_slice(&size);
    bytes
}

#[test]
fn an_exr_claiming_a_huge_window_is_refused_from_its_header() {
    let dir = scratch("image-header-exr");
    let one_pixel = vec![glam::Vec3::ONE];
    let bytes = veach::files::image_file::exr_bytes(1, 1, &one_pixel).unwrap();
    // dataWindow is a box2i: x_min, y_min, x_max, y_max as little-endian i32.
    let name = b"dataWindow\0box2i\0";
    let at = bytes.windows(name.len()).position(|w| w == name).unwrap() + name.len() + 4;
    let mut bytes = bytes;
    let last = (CLAIMED - 1).to_le_bytes();
    bytes[at + 8..at + 12].copy_from_slice(&last);
    bytes[at + 12..at + 16].copy_from_slice(&last);
    std::fs::write(dir.join("big.exr"), bytes).unwrap();
    assert_refused_from_header(&dir, "big.exr");
}

#[test]
fn a_png_claiming_a_huge_size_is_refused_from_its_header() {
    let dir = scratch("image-header-png");
    let bytes = veach::files::image_file::rgb8_png_bytes(1, 1, &[255, 0, 0]).unwrap();
    // IHDR's width and height follow the 8-byte signature, the chunk's length and its type.
    let mut bytes = claim_size(bytes, 16, true);
    let mut crc = flate2::Crc::new();
    crc.update(&bytes[12..29]);
    bytes[29..33].copy_from_slice(&crc.sum().to_be_bytes());
    std::fs::write(dir.join("big.png"), bytes).unwrap();
    assert_refused_from_header(&dir, "big.png");
}

#[test]
fn a_jpeg_claiming_a_huge_size_is_refused_from_its_header() {
    let dir = scratch("image-header-jpeg");
    let segment = |marker: u8, body: &[u8]| {
        let mut bytes = vec![0xff, marker];
        bytes.extend_from_slice(&(body.len() as u16 + 2).to_be_bytes());
        bytes.extend_from_slice(body);
        bytes
    };
    let side = (CLAIMED as u16).to_be_bytes();
    let frame = [8, side[0], side[1], side[0], side[1], 1, 1, 0x11, 0];
    let mut one_code = vec![0u8; 18];
    one_code[1] = 1;
    let mut ac_table = one_code.clone();
    ac_table[0] = 0x10;
    let mut bytes = vec![0xff, 0xd8];
    bytes.extend(segment(0xdb, &[[0u8].as_slice(), &[1; 64]].concat()));
    bytes.extend(segment(0xc0, &frame));
    bytes.extend(segment(0xc4, &one_code));
    bytes.extend(segment(0xc4, &ac_table));
    bytes.extend(segment(0xda, &[1, 1, 0, 0, 63, 0]));
    bytes.extend([0; 8]);
    bytes.extend([0xff, 0xd9]);
    std::fs::write(dir.join("big.jpg"), bytes).unwrap();
    assert_refused_from_header(&dir, "big.jpg");
}

#[test]
fn an_rgbe_claiming_a_huge_size_is_refused_from_its_header() {
    let dir = scratch("image-header-rgbe");
    let header = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {CLAIMED} +X {CLAIMED}\n");
    write(&dir, "big.hdr", &format!("{header}{}", "\u{1}".repeat(64)));
    assert_refused_from_header(&dir, "big.hdr");
}
