#include "engine/core/halves.h"

#include <Eigen/Core>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <cpuid.h>
#include <immintrin.h>
#define MOTIONDB_HAVE_F16C_PATH 1
#endif

namespace motiondb {

float HalfToFloat(uint16_t bits) { return static_cast<float>(Eigen::numext::bit_cast<Eigen::half>(bits)); }

namespace {

#ifdef MOTIONDB_HAVE_F16C_PATH
__attribute__((target("avx,f16c"))) void HalvesToFloatsF16c(const uint16_t* in, size_t n, float* out) {
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    _mm256_storeu_ps(out + i, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i))));
  for (; i < n; ++i) out[i] = _cvtsh_ss(in[i]);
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

}  // namespace motiondb
