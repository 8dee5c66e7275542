//! The instruction-set levels of the render kernels: one build carries a copy of the tile
//! kernel for each, and the render runs the highest the CPU has, or the one `VEACH_ISA` caps.

use std::sync::OnceLock;

/// The variable that caps the level for testing: `x86-64`, `x86-64-v3` or `x86-64-v4`.
pub const ISA_VARIABLE: &str = "VEACH_ISA";

/// An x86-64 microarchitecture level (psABI names), from lowest to highest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Isa {
    /// SSE2 only: every x86-64 CPU.
    Baseline,
    /// AVX2, FMA, BMI1/2, F16C, LZCNT, MOVBE.
    V3,
    /// V3 and AVX-512 F, BW, CD, DQ, VL.
    V4,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum IsaError {
    #[error("{ISA_VARIABLE}={0:?} is not a level: expected x86-64, x86-64-v3 or x86-64-v4")]
    Unknown(String),
    #[error("{ISA_VARIABLE}={asked} is above this CPU's level ({detected})", asked = .asked.name(), detected = .detected.name())]
    Unavailable { asked: Isa, detected: Isa },
}

impl Isa {
    pub const ALL: [Isa; 3] = [Isa::Baseline, Isa::V3, Isa::V4];

    /// The psABI name, as `VEACH_ISA` and `--stats` spell it.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "x86-64",
            Isa::V3 => "x86-64-v3",
            Isa::V4 => "x86-64-v4",
        }
    }

    pub fn parse(name: &str) -> Result<Isa, IsaError> {
        Isa::ALL.into_iter().find(|isa| isa.name() == name).ok_or_else(|| IsaError::Unknown(name.into()))
    }

    /// Whether this CPU runs the level's instructions.
    pub fn is_available(self) -> bool {
        match self {
            Isa::Baseline => true,
            Isa::V3 => pulp::x86::V3::is_available(),
            Isa::V4 => pulp::x86::V4::is_available(),
        }
    }

    /// The highest level this CPU runs.
    pub fn detected() -> Isa {
        Isa::ALL.into_iter().rev().find(|isa| isa.is_available()).unwrap_or(Isa::Baseline)
    }

    /// The levels this CPU runs, lowest first.
    pub fn available() -> Vec<Isa> {
        Isa::ALL.into_iter().filter(|isa| isa.is_available()).collect()
    }

    /// The detected level, or the lower one `VEACH_ISA` asks for.
    pub fn from_environment() -> Result<Isa, IsaError> {
        let detected = Isa::detected();
        match std::env::var(ISA_VARIABLE) {
            Err(_) => Ok(detected),
            Ok(name) => {
                let asked = Isa::parse(&name)?;
                match asked <= detected {
                    true => Ok(asked),
                    false => Err(IsaError::Unavailable { asked, detected }),
                }
            }
        }
    }

    /// `from_environment`, read once per process; the binary refuses a bad value at start, so
    /// a library caller that set one gets the detected level.
    pub fn selected() -> Isa {
        static SELECTED: OnceLock<Isa> = OnceLock::new();
        *SELECTED.get_or_init(|| Isa::from_environment().unwrap_or_else(|_| Isa::detected()))
    }

    /// Runs `kernel` compiled for this level. Its `with_simd` is generic over the level and
    /// `#[inline(always)]`, so each level's target-feature function gets its own copy of it
    /// and of all it inlines (a closure would be one function, compiled once, for the
    /// baseline). A level the CPU lacks runs the baseline copy.
    #[inline(always)]
    pub fn run<K: pulp::WithSimd>(self, kernel: K) -> K::Output {
        match self {
            Isa::V4 => match pulp::x86::V4::try_new() {
                Some(v4) => pulp::Simd::vectorize(v4, kernel),
                None => kernel.with_simd(pulp::Scalar::new()),
            },
            Isa::V3 => match pulp::x86::V3::try_new() {
                Some(v3) => pulp::Simd::vectorize(v3, kernel),
                None => kernel.with_simd(pulp::Scalar::new()),
            },
            Isa::Baseline => kernel.with_simd(pulp::Scalar::new()),
        }
    }
}

/// The CPU's model name, from `/proc/cpuinfo` (`unknown` where there is none).
pub fn cpu_model() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo.lines().find_map(|line| line.strip_prefix("model name")?.split_once(':'));
    model.map_or("unknown".to_string(), |(_, name)| name.trim().to_string())
}

impl Default for Isa {
    fn default() -> Isa {
        Isa::selected()
    }
}

impl std::fmt::Display for Isa {
    fn fmt(&self, formatter: &mut std::fmt::Formatter) -> std::fmt::Result {
        formatter.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back() {
        for isa in Isa::ALL {
            assert_eq!(Isa::parse(isa.name()), Ok(isa));
        }
        assert_eq!(Isa::parse("avx2"), Err(IsaError::Unknown("avx2".into())));
    }

    #[test]
    fn the_baseline_is_always_there_and_levels_nest() {
        let available = Isa::available();
        assert_eq!(available[0], Isa::Baseline);
        assert_eq!(*available.last().unwrap(), Isa::detected());
        // A CPU with a level has every level below it.
        assert_eq!(available, Isa::ALL[..available.len()].to_vec());
    }

    #[test]
    fn each_level_runs_its_kernel() {
        for isa in Isa::ALL {
            assert_eq!(isa.run(|| 6 * 7), 42);
        }
    }
}
