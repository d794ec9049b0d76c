#include "engine/core/halves.h"

#include <Eigen/Core>
#include <algorithm>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <cpuid.h>
#include <immintrin.h>
#define MOTIONDB_HAVE_F16C_PATH 1
#endif

namespace motiondb {

float HalfToFloat(uint16_t bits) { return static_cast<float>(Eigen::numext::bit_cast<Eigen::half>(bits)); }

namespace {

constexpr float kHalfMax = 65504.0f;

}  // namespace

uint16_t FloatToHalf(float v) {
  // std::clamp passes NaN through.
  return Eigen::numext::bit_cast<uint16_t>(Eigen::half(std::clamp(v, -kHalfMax, kHalfMax)));
}

namespace {

#ifdef MOTIONDB_HAVE_F16C_PATH
__attribute__((target("avx,f16c"))) void HalvesToFloatsF16c(const uint16_t* in, size_t n, float* out) {
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    _mm256_storeu_ps(out + i, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i))));
  for (; i < n; ++i) out[i] = _cvtsh_ss(in[i]);
}

// x clamped to the finite halves. MINPS and MAXPS answer their second
// operand when either is NaN, so with x second a NaN passes through, as in
// FloatToHalf.
__attribute__((target("avx,f16c"))) __m256 Saturated(__m256 x) {
  const __m256 hi = _mm256_set1_ps(kHalfMax), lo = _mm256_set1_ps(-kHalfMax);
  return _mm256_max_ps(lo, _mm256_min_ps(hi, x));
}

__attribute__((target("avx,f16c"))) void FloatsToHalvesF16c(const float* in, size_t n, uint16_t* out) {
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m128i h = _mm256_cvtps_ph(Saturated(_mm256_loadu_ps(in + i)), _MM_FROUND_TO_NEAREST_INT);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), h);
  }
  for (; i < n; ++i) out[i] = FloatToHalf(in[i]);
}

__attribute__((target("avx,f16c"))) void RoundToHalvesF16c(float* values, size_t n) {
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m128i h = _mm256_cvtps_ph(Saturated(_mm256_loadu_ps(values + i)), _MM_FROUND_TO_NEAREST_INT);
    _mm256_storeu_ps(values + i, _mm256_cvtph_ps(h));
  }
  for (; i < n; ++i) values[i] = HalfToFloat(FloatToHalf(values[i]));
}

// AVX with the OS's support for it (what __builtin_cpu_supports checks), and
// F16C from CPUID leaf 1 (ECX bit 29), which not every compiler's builtin names.
bool HasF16c() {
  static const bool has = [] {
    unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
    if (!__builtin_cpu_supports("avx") || !__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return false;
    return (ecx & (1u << 29)) != 0;
  }();
  return has;
}
#endif

}  // namespace

void HalvesToFloats(const uint16_t* in, size_t n, float* out) {
#ifdef MOTIONDB_HAVE_F16C_PATH
  if (HasF16c()) return HalvesToFloatsF16c(in, n, out);
#endif
  for (size_t i = 0; i < n; ++i) out[i] = HalfToFloat(in[i]);
}

void FloatsToHalves(const float* in, size_t n, uint16_t* out) {
#ifdef MOTIONDB_HAVE_F16C_PATH
  if (HasF16c()) return FloatsToHalvesF16c(in, n, out);
#endif
  for (size_t i = 0; i < n; ++i) out[i] = FloatToHalf(in[i]);
}

void RoundToHalves(float* values, size_t n) {
#ifdef MOTIONDB_HAVE_F16C_PATH
  if (HasF16c()) return RoundToHalvesF16c(values, n);
#endif
  for (size_t i = 0; i < n; ++i) values[i] = HalfToFloat(FloatToHalf(values[i]));
}

}  // namespace motiondb
