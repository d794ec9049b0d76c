// IEEE half-precision values (as their 16 bits) and floats, many at a time:
// the index stores signatures and coarse features as halves, a query process
// converts the signatures it aligns and the coarse features of the windows it
// reads, and every signature (a query's too) is rounded to halves as made.
// Every half is exactly a float, and both directions round to nearest even,
// so the hardware conversion (F16C, on any x86-64 CPU since 2012, chosen at
// run time) and the portable one give the same bits; NaN payloads are not
// promised (the readers refuse NaN anyway).
#pragma once

#include <cstddef>
#include <cstdint>

namespace motiondb {

// out[i] = the float value of half bits in[i], for i < n.
void HalvesToFloats(const uint16_t* in, size_t n, float* out);

// One half's value, portably (the reference of HalvesToFloats).
float HalfToFloat(uint16_t bits);

// out[i] = the half nearest in[i] (ties to even), saturated: a value beyond
// the largest finite half (65504) becomes it, so no finite value becomes
// infinite (the stored features are ~1; a wild one stays finite and large).
void FloatsToHalves(const float* in, size_t n, uint16_t* out);
// values[i] = the float value of the half FloatsToHalves makes of it.
void RoundToHalves(float* values, size_t n);

// One float's half, portably (the reference of FloatsToHalves).
uint16_t FloatToHalf(float v);

}  // namespace motiondb
