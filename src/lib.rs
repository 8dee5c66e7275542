//! veach: direct illumination with multiple importance sampling over Intel Embree.

pub mod embree;
