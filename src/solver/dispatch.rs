//! The stage sweep of one chunk at a [`CpuLevel`]: the one place where the solver picks the
//! instruction set, since the sweep is nearly all of a step.
//!
//! Each x86-64 level is a `#[target_feature]` clone of [`View::chunk`]; that function and
//! everything it calls are `#[inline(always)]`, so the whole sweep (flux, slope and update
//! loops) is compiled into each clone with the level's vector units. A call that stayed a
//! call would run at the build's baseline (SSE2) — `chuteflow bench` at each level shows
//! whether it did.

use super::cpu::CpuLevel;
use super::kernel::Coeffs;
use super::real::Real;
use super::sweep::{MassFluxes, Scratch, SharedOutput, StageSums, View};
use super::tiles::StaticTiles;

impl<R: Real> View<'_, R> {
    /// [`View::chunk`] compiled for `level`.
    ///
    /// # Safety
    /// As [`View::chunk`]; and this CPU must support `level` ([`CpuLevel::is_supported`]).
    #[allow(clippy::too_many_arguments)]
    pub unsafe fn chunk_at<const SECOND_STAGE: bool>(
        &self,
        level: CpuLevel,
        c: &Coeffs<R>,
        scr: &mut Scratch<R>,
        j0: usize,
        rows: usize,
        mass: &mut MassFluxes<R>,
        out: &SharedOutput<'_, R>,
        tiles: &StaticTiles,
    ) -> StageSums {
        // SAFETY: the caller's contract covers both the cells and the level's features.
        unsafe {
            match level {
                #[cfg(target_arch = "x86_64")]
                CpuLevel::X86_64V4 => {
                    x86::v4::<R, SECOND_STAGE>(self, c, scr, j0, rows, mass, out, tiles)
                }
                #[cfg(target_arch = "x86_64")]
                CpuLevel::X86_64V3 => {
                    x86::v3::<R, SECOND_STAGE>(self, c, scr, j0, rows, mass, out, tiles)
                }
                #[cfg(target_arch = "x86_64")]
                CpuLevel::X86_64V2 => {
                    x86::v2::<R, SECOND_STAGE>(self, c, scr, j0, rows, mass, out, tiles)
                }
                _ => self.chunk::<SECOND_STAGE>(c, scr, j0, rows, mass, out, tiles),
            }
        }
    }
}

/// The x86-64 clones, one per psABI level (feature lists as in the psABI; `cpu.rs` detects
/// the same ones).
#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::*;

    /// `unsafe fn $name` = [`View::chunk`] with the target features `$features`.
    macro_rules! clone_for {
        ($name:ident, $features:literal) => {
            #[target_feature(enable = $features)]
            pub(super) unsafe fn $name<R: Real, const SECOND_STAGE: bool>(
                view: &View<'_, R>,
                c: &Coeffs<R>,
                scr: &mut Scratch<R>,
                j0: usize,
                rows: usize,
                mass: &mut MassFluxes<R>,
                out: &SharedOutput<'_, R>,
                tiles: &StaticTiles,
            ) -> StageSums {
                // SAFETY: forwarded from the caller (`chunk_at`).
                unsafe { view.chunk::<SECOND_STAGE>(c, scr, j0, rows, mass, out, tiles) }
            }
        };
    }

    clone_for!(v2, "sse3,ssse3,sse4.1,sse4.2,popcnt,cmpxchg16b");
    clone_for!(
        v3,
        "sse3,ssse3,sse4.1,sse4.2,popcnt,cmpxchg16b,avx,avx2,fma,bmi1,bmi2,lzcnt,movbe,f16c"
    );
    clone_for!(
        v4,
        "sse3,ssse3,sse4.1,sse4.2,popcnt,cmpxchg16b,avx,avx2,fma,bmi1,bmi2,lzcnt,movbe,f16c,\
         avx512f,avx512bw,avx512cd,avx512dq,avx512vl"
    );
}
