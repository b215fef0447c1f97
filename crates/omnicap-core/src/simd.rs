//! Runtime choice of the widest vector instructions the CPU has, for the
//! branch-free loops over a row of landings (the reset-ICP rows, the ICP
//! growths, the surrounding-set spans).
//!
//! The same loop body is compiled three times, for the x86-64 baseline
//! (SSE2: two `f64` lanes), for AVX2 (four) and for AVX-512F (eight), and
//! [`run`] calls the widest one the CPU supports, by
//! `is_x86_feature_detected!` (a cached atomic load: no allocation, no
//! lock). On other architectures only the baseline exists.
//!
//! **The results are bit for bit the same on every path.** Each lane
//! computes the same IEEE-754 operations in the same order: Rust never
//! fuses a multiply and an add into an FMA nor reassociates floating-point
//! arithmetic, and the exponential is this crate's own polynomial
//! ([`crate::numerics::exp`]), not a platform routine. Only the number of
//! lanes differs. A test runs every kernel on every path this CPU has and
//! compares the bits.
//!
//! This module holds the crate's only `unsafe`: the two calls of a
//! `#[target_feature]` function, each right after detecting that feature.
#![allow(unsafe_code)]

/// A loop body to compile per instruction set: `run` must be
/// `#[inline(always)]`, and so must everything it calls in its hot loop,
/// so that the body is compiled inside each `#[target_feature]` wrapper.
pub(crate) trait Kernel {
    /// The widest instruction set worth using: 512-bit vectors pay for
    /// arithmetic-heavy loops (the exponential) but not for loops bound by
    /// memory traffic, which keep 256 bits.
    const WIDEST: Isa = Isa::Avx512;
    /// What the kernel returns.
    type Output;
    /// Runs the kernel.
    fn run(self) -> Self::Output;
}

/// The instruction sets [`run`] chooses among.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Isa {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// AVX2 (x86-64).
    Avx2,
    /// AVX-512F (x86-64).
    Avx512,
}

impl Isa {
    /// The widest instruction set this CPU supports.
    #[inline]
    pub(crate) fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }
}

/// Runs `k` compiled for the widest instruction set of this CPU.
#[inline]
pub(crate) fn run<K: Kernel>(k: K) -> K::Output {
    let isa = match (Isa::detect(), K::WIDEST) {
        (Isa::Avx512, Isa::Avx2) => Isa::Avx2,
        (_, Isa::Baseline) => Isa::Baseline,
        (isa, _) => isa,
    };
    run_on(isa, k)
}

/// Runs `k` compiled for `isa`, or for the baseline where this CPU (or
/// target) does not support `isa`.
#[inline]
pub(crate) fn run_on<K: Kernel>(isa: Isa, k: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    match isa {
        Isa::Avx512 if std::arch::is_x86_feature_detected!("avx512f") => {
            // SAFETY: the CPU supports AVX-512F, detected on the line above,
            // and AVX-512F (with the features it implies) is all that
            // `run_avx512` enables.
            return unsafe { run_avx512(k) };
        }
        Isa::Avx2 if std::arch::is_x86_feature_detected!("avx2") => {
            // SAFETY: the CPU supports AVX2, detected on the line above, and
            // AVX2 (with the features it implies) is all that `run_avx2`
            // enables.
            return unsafe { run_avx2(k) };
        }
        _ => {}
    }
    let _ = isa;
    k.run()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2<K: Kernel>(k: K) -> K::Output {
    k.run()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn run_avx512<K: Kernel>(k: K) -> K::Output {
    k.run()
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Squares<'a>(&'a [f64], &'a mut [f64]);
    impl Kernel for Squares<'_> {
        type Output = f64;
        #[inline(always)]
        fn run(self) -> f64 {
            for (o, &x) in self.1.iter_mut().zip(self.0) {
                *o = crate::numerics::exp(x) * x + 0.1 * x;
            }
            self.1.iter().sum()
        }
    }

    /// Every path this CPU has gives the baseline's bits.
    #[test]
    fn every_instruction_set_gives_the_baseline_bits() {
        let x: Vec<f64> = (0..1000).map(|i| f64::from(i) * 0.0137 - 6.0).collect();
        let mut base = vec![0.0; x.len()];
        let sum = run_on(Isa::Baseline, Squares(&x, &mut base));
        for isa in [Isa::Avx2, Isa::Avx512] {
            let mut out = vec![0.0; x.len()];
            let s = run_on(isa, Squares(&x, &mut out));
            assert_eq!(s.to_bits(), sum.to_bits(), "{isa:?}");
            assert!(
                out.iter()
                    .zip(&base)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
            );
        }
        assert!(matches!(
            Isa::detect(),
            Isa::Baseline | Isa::Avx2 | Isa::Avx512
        ));
    }
}
