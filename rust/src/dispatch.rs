//! Runtime dispatch between the SIMD widths the CPU has: AVX-512 (8 rows at once), AVX2 (4) or
//! the portable build (4 rows in baseline instructions). `pulp` detects the features and
//! compiles the kernel for each; the kernel uses no fused multiply-add and only exactly rounded
//! operations, so every path gives the same bits.

use crate::error::{Error, Result};
use std::sync::{OnceLock, RwLock};

/// A SIMD path of the kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimdPath {
    /// AVX-512F: 8 rows in one 512-bit register.
    Avx512,
    /// AVX2 with FMA present (x86-64-v3): 4 rows in one 256-bit register.
    Avx2,
    /// Any CPU: 4 rows in whatever the baseline target has (SSE2 on x86-64).
    Portable,
}

impl SimdPath {
    /// Every path, widest first.
    pub const ALL: [SimdPath; 3] = [SimdPath::Avx512, SimdPath::Avx2, SimdPath::Portable];

    /// The path's name: `"avx512"`, `"avx2"` or `"portable"`.
    pub fn name(self) -> &'static str {
        match self {
            SimdPath::Avx512 => "avx512",
            SimdPath::Avx2 => "avx2",
            SimdPath::Portable => "portable",
        }
    }

    /// Whether this CPU can run the path.
    pub fn available(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            SimdPath::Avx512 => pulp::x86::V4::try_new().is_some(),
            #[cfg(target_arch = "x86_64")]
            SimdPath::Avx2 => pulp::x86::V3::try_new().is_some(),
            SimdPath::Portable => true,
            #[allow(unreachable_patterns)] // on other architectures
            _ => false,
        }
    }

    /// The path named `name`, if this CPU can run it.
    pub fn parse(name: &str) -> Result<Self> {
        let path = Self::ALL.into_iter().find(|p| p.name() == name);
        match path {
            Some(path) if path.available() => Ok(path),
            _ => Err(Error::BadOption {
                arg: "PLANARIK_SIMD",
                allowed: "one of this CPU's paths (planarik.simd_paths())",
                got: format!("{name:?}"),
            }),
        }
    }

    /// The default path: AVX2 where the CPU has it, else the portable build (or AVX-512 on a
    /// CPU with AVX-512 but not AVX2, which does not exist).
    ///
    /// Not the widest: the sweep is bound by divisions and square roots, whose units are no
    /// wider on AVX-512 than on AVX2, and 8 lanes measured 10-30% slower than 4 on this
    /// project's Xeon (benches/report.py prints a row per path). `PLANARIK_SIMD=avx512` asks
    /// for it.
    pub fn best() -> Self {
        [SimdPath::Avx2, SimdPath::Avx512]
            .into_iter()
            .find(|p| p.available())
            .unwrap_or(SimdPath::Portable)
    }

    /// The path every call uses: the one [`SimdPath::set`] chose, else `PLANARIK_SIMD` if set
    /// (read once), else [`SimdPath::best`].
    pub fn current() -> Result<Self> {
        static FROM_ENVIRONMENT: OnceLock<Result<SimdPath>> = OnceLock::new();
        if let Some(path) = *CHOSEN.read().unwrap_or_else(|e| e.into_inner()) {
            return Ok(path);
        }
        FROM_ENVIRONMENT
            .get_or_init(|| match std::env::var("PLANARIK_SIMD") {
                Ok(name) if !name.is_empty() => SimdPath::parse(&name),
                _ => Ok(SimdPath::best()),
            })
            .clone()
    }

    /// Makes every later call use `path` (`None`: back to the environment's or the default), for
    /// benchmarks and tests that compare the paths in one process.
    pub fn set(path: Option<SimdPath>) {
        *CHOSEN.write().unwrap_or_else(|e| e.into_inner()) = path;
    }
}

/// The path [`SimdPath::set`] chose.
static CHOSEN: RwLock<Option<SimdPath>> = RwLock::new(None);

/// Work generic over the lane width `W`, run by [`dispatch`] at the width of a path.
pub(crate) trait Lanes {
    /// What the work returns.
    type Output;
    /// Runs the work `W` rows at a time. Everything it calls must be `#[inline(always)]` to be
    /// compiled for the path's instructions.
    fn run<const W: usize>(self) -> Self::Output;
}

/// Runs `work` on `path` (which must be available).
#[inline]
pub(crate) fn dispatch<L: Lanes>(path: SimdPath, work: L) -> L::Output {
    match path {
        #[cfg(target_arch = "x86_64")]
        SimdPath::Avx512 => match pulp::x86::V4::try_new() {
            Some(simd) => simd.vectorize(move || work.run::<8>()),
            None => work.run::<4>(),
        },
        #[cfg(target_arch = "x86_64")]
        SimdPath::Avx2 => match pulp::x86::V3::try_new() {
            Some(simd) => simd.vectorize(move || work.run::<4>()),
            None => work.run::<4>(),
        },
        _ => work.run::<4>(),
    }
}
