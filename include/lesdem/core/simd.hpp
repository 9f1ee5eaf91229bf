// SPDX-License-Identifier: MIT
// LESDEM_SIMD marks a loop whose iterations are independent so that the compiler vectorises
// it. Hot loops over contacts use it: their cost is square roots and divisions, 8 lanes wide.
// Two build settings make such loops vectorisable, and the lesdem CMake target sets both:
// -fno-math-errno (GCC/Clang vectorise sqrt only when it need not set errno) and
// EIGEN_UNALIGNED_VECTORIZE=0 (Eigen's own 2-wide code for 3-vectors would otherwise block
// vectorising across contacts). Without them the loops are still correct, only scalar.
#pragma once

// `GCC ivdep` rather than `omp simd`: GCC's omp simd turns the loop's structs (a
// ContactPoint) into per-lane arrays before inlining, which then fails to vectorise.
#if defined(__clang__)
/// Vectorise the next loop (its iterations must not depend on each other).
#define LESDEM_SIMD _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define LESDEM_SIMD _Pragma("GCC ivdep")
#elif defined(_OPENMP)
#define LESDEM_SIMD _Pragma("omp simd")
#else
#define LESDEM_SIMD
#endif

// LESDEM_ALWAYS_INLINE marks a small function called inside a LESDEM_SIMD loop (a policy's
// per-contact term): a call the compiler declines to inline (it weighs the whole translation
// unit, so a large program's loop can lose what a benchmark's keeps) stops the loop from
// vectorising. Seen on the rolling torque in the barchan scene's contact loop.
#if defined(__GNUC__) || defined(__clang__)
#define LESDEM_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define LESDEM_ALWAYS_INLINE inline
#endif
