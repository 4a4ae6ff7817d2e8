#pragma once
/// @file tableExpPair.h
/// tableExp (sim/tableExp.h) in the two lanes of an SSE2 vector, for Actuator::stepPair's
/// derivatives of the two actuators side by side. x86-64 only (SSE2 is its baseline); elsewhere
/// this header declares nothing and stepPair keeps its scalar path. Kept apart from tableExp.h so
/// that the headers most of the project includes stay as they are.

#include "sim/tableExp.h"

#if defined(__SSE2__)
#include <emmintrin.h>

namespace rigbench::sim {

/// tableExp in the two lanes of an SSE2 vector: the same IEEE operations in the same order (no
/// FMA on baseline x86-64), so each lane has tableExp's bits (tests/sim/tableExpTest.cpp). For
/// the two actuators' derivatives evaluated side by side (Actuator::stepPair). The same domain.
/// @note real-time safe: no allocation, no call, no branch.
inline __m128d tableExpPair(__m128d x) {
  const __m128d shift = _mm_set1_pd(0x1.8p52);
  const __m128d shifted = _mm_add_pd(_mm_mul_pd(x, _mm_set1_pd(0x1.71547652b82fep+7)), shift);
  const __m128d k = _mm_sub_pd(shifted, shift);
  const __m128d r = _mm_sub_pd(_mm_sub_pd(x, _mm_mul_pd(k, _mm_set1_pd(0x1.62e42fef00000p-8))),
                               _mm_mul_pd(k, _mm_set1_pd(0x1.473de6af278edp-41)));
  const __m128i bits = _mm_castpd_si128(shifted);
  const int j0 = _mm_cvtsi128_si32(bits) & 127;
  const int j1 = _mm_cvtsi128_si32(_mm_unpackhi_epi64(bits, bits)) & 127;
  const __m128d entries =
      _mm_loadh_pd(_mm_load_sd(&tableExpDetail::kExp2Table[static_cast<std::size_t>(j0)]),
                   &tableExpDetail::kExp2Table[static_cast<std::size_t>(j1)]);
  // ((n - j) / 128) << 52 of tableExp, modulo 2^64, is (n - j) << 45: bits 7..18 of n, which are
  // those of `bits` (the sign extension of n's low 32 bits is shifted out).
  const __m128i exponent = _mm_slli_epi64(_mm_andnot_si128(_mm_set1_epi64x(127), bits), 45);
  const __m128d scale = _mm_castsi128_pd(_mm_add_epi64(_mm_castpd_si128(entries), exponent));
  const __m128d r2 = _mm_mul_pd(r, r);
  const __m128d low = _mm_add_pd(_mm_set1_pd(0.5), _mm_mul_pd(r, _mm_set1_pd(1.0 / 6.0)));
  const __m128d high = _mm_add_pd(_mm_set1_pd(1.0 / 24.0), _mm_mul_pd(r, _mm_set1_pd(1.0 / 120.0)));
  const __m128d tail = _mm_add_pd(r, _mm_mul_pd(r2, _mm_add_pd(low, _mm_mul_pd(r2, high))));
  return _mm_add_pd(scale, _mm_mul_pd(scale, tail));
}

}  // namespace rigbench::sim

#endif
