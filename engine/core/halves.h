// IEEE half-precision values (as their 16 bits) to floats, many at a time:
// the index stores signatures and coarse features as halves, and a query
// process converts every sequence's signature when it loads the hot index.
// Every half is exactly a float, so the hardware conversion (F16C, on any
// x86-64 CPU since 2012, chosen at run time) and the portable one give the
// same bits; NaN payloads are not promised (the readers refuse NaN anyway).
#pragma once

#include <cstddef>
#include <cstdint>

namespace motiondb {

// out[i] = the float value of half bits in[i], for i < n.
void HalvesToFloats(const uint16_t* in, size_t n, float* out);

// One half's value, portably (the reference of HalvesToFloats).
float HalfToFloat(uint16_t bits);

}  // namespace motiondb
