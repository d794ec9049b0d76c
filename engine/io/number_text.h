// Numbers as capture files spell them: parsing with std::from_chars and printing
// with std::to_chars, shared by every reader and writer in engine/io.
//
// Parsing takes a whole token (no surrounding whitespace) and succeeds only if
// every byte of it is part of the number, so "1.5x" is refused rather than read
// as 1.5. A leading '+' is accepted (some exporters write it; from_chars does
// not), "nan" and "inf" are refused, and floats are the float32 nearest the text.
// Printing gives the shortest text that parses back to the same bits.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace motiondb::io {

enum class NumberError {
  kOk,
  kNotANumber,  // not a decimal number at all ("abc", "1.5x", "")
  kNonFinite,   // nan, inf, or a magnitude beyond the type's range
};

NumberError ParseFloat(std::string_view token, float* out);
NumberError ParseDouble(std::string_view token, double* out);
// Digits only (no sign, no fraction).
NumberError ParseUint(std::string_view token, uint64_t* out);

// Parses a float that starts at `p` (before `end`) and returns the byte after
// it, or nullptr when no finite number starts there. Used by the frame loops,
// which then check that a delimiter follows.
const char* ParseFloatPrefix(const char* p, const char* end, float* out);

// Appends the shortest round-trip text of `v`.
void AppendFloat(std::string* out, float v);
void AppendDouble(std::string* out, double v);

}  // namespace motiondb::io
