// Vector-width clones for the segmenter's hottest loops.
//
// A loop marked MOTIONDB_AVX2_CLONE is compiled twice by GCC's target_clones,
// for AVX2 and for the x86-64 baseline (SSE2), and the loader picks one by
// CPUID, so the binary runs on any x86-64 and uses 4-double vectors where the
// CPU has them; other compilers and targets get the portable loop. The loops
// are written so that every lane computes its own element with the same
// operations in the same order, and AVX2 does not enable FMA contraction:
// both clones give the same bits.
#pragma once

//
// MOTIONDB_AVX512_CLONE adds an AVX-512 clone (8 doubles a step). AVX-512F
// brings fused multiply-add instructions, which would round a product and a
// sum once instead of twice; the segment library is compiled with
// -ffp-contract=off (engine/segment/CMakeLists.txt), so no clone fuses them
// and loops with products give the same bits in this clone too.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MOTIONDB_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#define MOTIONDB_AVX512_CLONE __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define MOTIONDB_AVX2_CLONE
#define MOTIONDB_AVX512_CLONE
#endif
