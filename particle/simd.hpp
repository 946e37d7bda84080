#pragma once
// The AVX-512 intrinsics, for simd_kernels_avx512.cpp (built for AVX-512). GCC 12 warns falsely inside
// its own intrinsic headers (the _mm512_undefined_pd() start value of many intrinsics is
// "uninitialized"); the warnings are silenced for those headers' lines only.
#if defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
