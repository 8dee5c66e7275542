//! The command line's names for the library's enum choices (samplers, light selection,
//! BVH builds, PLY formats), declared here so that the parser stays in the settings layer.
//! Each name is the one the scene file's serde spelling uses; a test holds them together.

use clap::builder::PossibleValue;
use clap::ValueEnum;

use crate::light::TriangleSampling;
use crate::light_selection::LightSelection;
use crate::mesh::PlyFormat;
use crate::sampling::Sampler;
use crate::tracer::Bvh;

/// `clap::ValueEnum` for `$type`, one `Variant => "name": "help"` line per value.
macro_rules! choices {
    ($type:ident { $($variant:ident => $name:literal : $help:literal,)* }) => {
        impl ValueEnum for $type {
            fn value_variants<'a>() -> &'a [Self] {
                &[$($type::$variant),*]
            }

            fn to_possible_value(&self) -> Option<PossibleValue> {
                Some(match self { $($type::$variant => PossibleValue::new($name).help($help),)* })
            }
        }
    };
}

choices!(Sampler {
    Independent => "independent": "Independent uniform numbers (PCG32), one stream per pixel sample",
    Sobol => "sobol": "Owen-scrambled Sobol points per pixel, each draw its own pair of dimensions",
    Zsobol => "zsobol": "One Sobol sequence over the film in Morton order: blue-noise error",
});

choices!(LightSelection {
    Bvh => "bvh": "By a BVH over the emitters, by their importance seen from the shading point",
    Power => "power": "In proportion to each emitter's power",
    Uniform => "uniform": "Every emitter alike",
});

choices!(TriangleSampling {
    Area => "area": "Uniform in area, the pdf converted to solid angle",
    SolidAngle => "solid-angle": "Uniform in the solid angle the triangle subtends",
});

choices!(Bvh {
    Fast => "fast": "Compact leaves: half the build time and memory, slower to trace",
    Balanced => "balanced": "Embree's default SAH build",
    Quality => "quality": "SAH with spatial splits: for long renders",
    Robust => "robust": "The default build traced watertight",
});

choices!(PlyFormat {
    Ascii => "ascii": "Text",
    BinaryLittleEndian => "binary-little-endian": "Binary, little-endian",
    BinaryBigEndian => "binary-big-endian": "Binary, big-endian",
});

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::{value_name, HeuristicName, Method};

    /// Every command-line name reads back, through the scene file's spelling, as its value.
    fn names_match_the_scene_file<T>()
    where
        T: ValueEnum + serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug,
    {
        for value in T::value_variants() {
            let name = value.to_possible_value().unwrap().get_name().to_string();
            assert_eq!(value_name(value), name);
            assert_eq!(crate::settings::parse_value_name::<T>(&name).as_ref(), Some(value));
        }
    }

    #[test]
    fn command_line_names_are_the_scene_file_names() {
        names_match_the_scene_file::<Sampler>();
        names_match_the_scene_file::<LightSelection>();
        names_match_the_scene_file::<TriangleSampling>();
        names_match_the_scene_file::<Bvh>();
        names_match_the_scene_file::<Method>();
        names_match_the_scene_file::<HeuristicName>();
    }
}
