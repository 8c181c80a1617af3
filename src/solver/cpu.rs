//! CPU levels of the solver's hot loops, chosen at run time.
//!
//! The default build targets the architecture's baseline (any x86-64 machine, any aarch64
//! one), so that one binary runs everywhere. The stage sweep, which is nearly all of a step,
//! is compiled a second time for each x86-64 micro-architecture level of the psABI (v2, v3,
//! v4) with `#[target_feature]`, and the solver calls the highest level this CPU has, or the
//! lower one it is given. Every level computes the same operations in the same order (Rust
//! contracts no `a * b + c` into an FMA unless told, and the reductions fix their order), so
//! results are bit-identical across levels; `tests/solver_cpu_levels.rs` checks that.
//!
//! Pure: the choice comes in as a value; reading `CHUTEFLOW_CPU_LEVEL` is the start-up
//! layer's business. Detection asks the CPU (CPUID), not the environment.

use std::fmt;
use std::str::FromStr;

/// A set of instructions the solver's sweep may use, lowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum CpuLevel {
    /// What the build targets and nothing more: SSE2 on x86-64, NEON on aarch64. The only
    /// level on other architectures.
    Generic,
    /// x86-64-v2: SSE3, SSSE3, SSE4.1, SSE4.2, POPCNT, CMPXCHG16B.
    X86_64V2,
    /// x86-64-v3: v2 and AVX, AVX2, FMA, BMI1, BMI2, LZCNT, MOVBE, F16C.
    X86_64V3,
    /// x86-64-v4: v3 and AVX-512 F, BW, CD, DQ, VL.
    X86_64V4,
}

impl CpuLevel {
    /// Every level, lowest first.
    pub const ALL: [CpuLevel; 4] = [
        CpuLevel::Generic,
        CpuLevel::X86_64V2,
        CpuLevel::X86_64V3,
        CpuLevel::X86_64V4,
    ];

    /// The level's name, as `CHUTEFLOW_CPU_LEVEL` takes it and `/health` reports it.
    pub fn name(self) -> &'static str {
        match self {
            CpuLevel::Generic => "generic",
            CpuLevel::X86_64V2 => "x86-64-v2",
            CpuLevel::X86_64V3 => "x86-64-v3",
            CpuLevel::X86_64V4 => "x86-64-v4",
        }
    }

    /// Can this CPU run the level's code?
    pub fn is_supported(self) -> bool {
        match self {
            CpuLevel::Generic => true,
            #[cfg(target_arch = "x86_64")]
            CpuLevel::X86_64V2 => x86::has_v2(),
            #[cfg(target_arch = "x86_64")]
            CpuLevel::X86_64V3 => x86::has_v2() && x86::has_v3(),
            #[cfg(target_arch = "x86_64")]
            CpuLevel::X86_64V4 => x86::has_v2() && x86::has_v3() && x86::has_v4(),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The levels this CPU supports, lowest first.
    pub fn supported() -> Vec<CpuLevel> {
        Self::ALL.into_iter().filter(|l| l.is_supported()).collect()
    }

    /// The highest level this CPU supports.
    pub fn best() -> CpuLevel {
        Self::ALL
            .into_iter()
            .rev()
            .find(|l| l.is_supported())
            .unwrap_or(CpuLevel::Generic)
    }

    /// The level itself if this CPU supports it.
    pub fn check(self) -> Result<CpuLevel, CpuLevelError> {
        if self.is_supported() {
            Ok(self)
        } else {
            Err(CpuLevelError::Unsupported {
                requested: self,
                best: CpuLevel::best(),
            })
        }
    }
}

impl fmt::Display for CpuLevel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a CPU level cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CpuLevelError {
    #[error("unknown CPU level {0:?} (expected auto, generic, x86-64-v2, x86-64-v3 or x86-64-v4)")]
    Unknown(String),
    #[error("this CPU does not support {requested} (the highest level it supports is {best})")]
    Unsupported { requested: CpuLevel, best: CpuLevel },
}

impl FromStr for CpuLevel {
    type Err = CpuLevelError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|l| l.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| CpuLevelError::Unknown(s.to_string()))
    }
}

/// A requested level: `auto` (the highest this CPU supports) or a given one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CpuLevelChoice {
    #[default]
    Auto,
    Level(CpuLevel),
}

impl CpuLevelChoice {
    /// The level to run at: the best supported for `auto`, else the given level if this CPU
    /// supports it.
    pub fn resolve(self) -> Result<CpuLevel, CpuLevelError> {
        match self {
            CpuLevelChoice::Auto => Ok(CpuLevel::best()),
            CpuLevelChoice::Level(l) => l.check(),
        }
    }
}

impl FromStr for CpuLevelChoice {
    type Err = CpuLevelError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.trim().eq_ignore_ascii_case("auto") {
            Ok(CpuLevelChoice::Auto)
        } else {
            s.parse().map(CpuLevelChoice::Level)
        }
    }
}

impl fmt::Display for CpuLevelChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CpuLevelChoice::Auto => f.write_str("auto"),
            CpuLevelChoice::Level(l) => l.fmt(f),
        }
    }
}

/// Run-time detection of the x86-64 levels' features (cached by `std` after the first ask).
#[cfg(target_arch = "x86_64")]
mod x86 {
    pub fn has_v2() -> bool {
        is_x86_feature_detected!("sse3")
            && is_x86_feature_detected!("ssse3")
            && is_x86_feature_detected!("sse4.1")
            && is_x86_feature_detected!("sse4.2")
            && is_x86_feature_detected!("popcnt")
            && is_x86_feature_detected!("cmpxchg16b")
    }

    pub fn has_v3() -> bool {
        is_x86_feature_detected!("avx")
            && is_x86_feature_detected!("avx2")
            && is_x86_feature_detected!("fma")
            && is_x86_feature_detected!("bmi1")
            && is_x86_feature_detected!("bmi2")
            && is_x86_feature_detected!("lzcnt")
            && is_x86_feature_detected!("movbe")
            && is_x86_feature_detected!("f16c")
    }

    pub fn has_v4() -> bool {
        is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512bw")
            && is_x86_feature_detected!("avx512cd")
            && is_x86_feature_detected!("avx512dq")
            && is_x86_feature_detected!("avx512vl")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_auto_resolves_to_the_best() {
        for l in CpuLevel::ALL {
            assert_eq!(l.name().parse::<CpuLevel>(), Ok(l));
            assert_eq!(
                l.name().parse::<CpuLevelChoice>(),
                Ok(CpuLevelChoice::Level(l))
            );
        }
        assert_eq!("auto".parse(), Ok(CpuLevelChoice::Auto));
        assert!(matches!(
            "x86-64-v9".parse::<CpuLevelChoice>(),
            Err(CpuLevelError::Unknown(_))
        ));
        assert_eq!(CpuLevelChoice::Auto.resolve(), Ok(CpuLevel::best()));
        assert!(CpuLevel::Generic.is_supported());
        let supported = CpuLevel::supported();
        assert_eq!(supported.last(), Some(&CpuLevel::best()));
        // The levels nest: a CPU with one has every lower one.
        assert_eq!(supported, CpuLevel::ALL[..supported.len()]);
    }
}
