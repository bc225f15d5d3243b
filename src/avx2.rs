//! One way to run a function's vector loops four lanes wide where the CPU can.
//!
//! The crate is built for baseline x86-64 (two f64 lanes per vector), so that its binaries run
//! anywhere. [`with_avx2!`] defines a function whose body is compiled twice, once as is and once
//! with AVX2 enabled, and picks the AVX2 copy at run time where the CPU has it. Both copies do
//! the same operations in the same order, so they give the same bits: AVX2 brings wider vectors,
//! not fused multiply-adds (Rust never contracts `a * b + c`; FMA is a separate feature that is
//! not enabled). The body must call only `#[inline(always)]` code for the width to reach it: a
//! function or closure compiled on its own is compiled for the baseline.

/// `with_avx2! { /// docs \n pub fn name(args) -> Ret { body } }`: see the module documentation.
macro_rules! with_avx2 {
    ($(#[$meta:meta])* $vis:vis fn $name:ident $(<$($lt:lifetime),*>)? ($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty $body:block) => {
        $(#[$meta])*
        $vis fn $name $(<$($lt),*>)? ($($arg: $ty),*) -> $ret {
            #[inline(always)]
            fn body $(<$($lt),*>)? ($($arg: $ty),*) -> $ret $body
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2")]
            fn avx2 $(<$($lt),*>)? ($($arg: $ty),*) -> $ret {
                body($($arg),*)
            }
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: `avx2` needs only AVX2, which the CPU has (checked just above).
                return unsafe { avx2($($arg),*) };
            }
            body($($arg),*)
        }
    };
}
pub(crate) use with_avx2;
