#pragma once
// UNDERACT_SIMD_CLONES: a function compiled also in an AVX2 version, chosen at load time where the
// processor has it (GCC's function multiversioning; other compilers get the baseline version).
// Without FMA, so each element gets the same multiply and subtract as in the baseline version:
// the same results to the bit, twice the lanes. For the Newton matrices' loops: the dense LU's
// (lu_substitution.cpp, pivoted_lu.cpp), the sparse LU's scan (sparse_lu.cpp) and the
// equilibration (equilibration.cpp).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define UNDERACT_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define UNDERACT_SIMD_CLONES
#endif
