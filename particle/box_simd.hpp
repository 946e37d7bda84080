#pragma once
// LeesEdwardsBox::minimumImage on eight lanes (AVX-512): the same operations in the same order,
// so the same bits. Shared by the packed pair kernel and the neighbour list build.
#include "particle/box.hpp"
#include "particle/simd.hpp"
#if defined(__AVX512F__)

namespace rheoband::particle {

struct MinimumImageSimd {
  __m512d length, half, minusHalf, offset, one;
  explicit MinimumImageSimd(const LeesEdwardsBox& box)
      : length(_mm512_set1_pd(box.length())),
        half(_mm512_set1_pd(0.5 * box.length())),
        minusHalf(_mm512_set1_pd(-(0.5 * box.length()))),
        offset(_mm512_set1_pd(box.wrappedOffset())),
        one(_mm512_set1_pd(1.0)) {}
  // (dx, dy) = r_i - r_j in, nearest-image separation out; returns the y image shift (+1, 0, -1)
  __m512d apply(__m512d& dx, __m512d& dy) const {
    const __m512d shiftY =
        _mm512_sub_pd(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, half, _CMP_GT_OQ), one),
                      _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, minusHalf, _CMP_LT_OQ), one));
    dy = _mm512_sub_pd(dy, _mm512_mul_pd(shiftY, length));
    dx = _mm512_sub_pd(dx, _mm512_mul_pd(shiftY, offset));
    const __m512d shiftX =
        _mm512_sub_pd(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dx, half, _CMP_GT_OQ), one),
                      _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dx, minusHalf, _CMP_LT_OQ), one));
    dx = _mm512_sub_pd(dx, _mm512_mul_pd(shiftX, length));
    return shiftY;
  }
};

}  // namespace rheoband::particle
#endif
