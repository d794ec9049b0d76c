#include "engine/io/number_text.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace motiondb::io {

namespace {

// from_chars rejects '+', but "+1.5" is valid C/strtod syntax that some tools
// write; accept it only directly before a digit or '.', so "+-1" stays invalid.
const char* SkipPlus(const char* p, const char* end) {
  if (end - p > 1 && *p == '+' && (p[1] == '.' || (p[1] >= '0' && p[1] <= '9'))) return p + 1;
  return p;
}

// The power of ten of the first significant digit of a decimal number that
// from_chars accepted ("0.004e2" -> -1, "12e3" -> 4). Tells an out-of-range
// underflow from an overflow, which from_chars reports alike.
int64_t LeadingPowerOfTen(const char* p, const char* end) {
  if (p < end && (*p == '-' || *p == '+')) ++p;
  int64_t integer_digits = 0;  // integer-part digits from the first non-zero one
  for (; p < end && *p >= '0' && *p <= '9'; ++p)
    if (integer_digits > 0 || *p != '0') ++integer_digits;
  int64_t power = integer_digits - 1;
  if (p < end && *p == '.') {
    ++p;
    int64_t position = 0;  // 1 for the first digit after the point
    bool found = integer_digits > 0;
    for (; p < end && *p >= '0' && *p <= '9'; ++p) {
      ++position;
      if (!found && *p != '0') {
        power = -position;
        found = true;
      }
    }
  }
  int64_t exponent = 0;
  while (p < end && *p != 'e' && *p != 'E') ++p;
  if (p < end) {
    ++p;
    bool negative = p < end && *p == '-';
    if (p < end && (*p == '-' || *p == '+')) ++p;
    // Exponents beyond 10^6 are all the same under- or overflow; stop there so
    // the sum cannot overflow int64 whatever the digit count.
    for (; p < end && *p >= '0' && *p <= '9'; ++p)
      if (exponent < 1000000) exponent = exponent * 10 + (*p - '0');
    if (negative) exponent = -exponent;
  }
  return power + exponent;
}

// Out of range for float: a tiny magnitude (a double exporter writing 1e-50) is a
// legitimate value whose nearest float is a subnormal or a signed zero, so it is
// recovered through double (the double rounding can only matter at an exact
// float halfway point, far below any capture's precision); overflow is an error.
const char* ParseFloatOutOfRange(const char* p, const char* end, float* out) {
  double d = 0;
  auto [next, ec] = std::from_chars(p, end, d);
  if (next == p) return nullptr;
  if (LeadingPowerOfTen(p, next) >= 0) return nullptr;  // overflow
  if (ec == std::errc::result_out_of_range) d = 0.0;      // below double's range too
  *out = static_cast<float>(*p == '-' ? -std::fabs(d) : std::fabs(d));
  return next;
}

}  // namespace

const char* ParseFloatPrefix(const char* p, const char* end, float* out) {
  p = SkipPlus(p, end);
  auto [next, ec] = std::from_chars(p, end, *out);
  if (ec == std::errc()) return std::isfinite(*out) ? next : nullptr;
  if (ec == std::errc::result_out_of_range) return ParseFloatOutOfRange(p, end, out);
  return nullptr;
}

NumberError ParseFloat(std::string_view token, float* out) {
  const char* end = token.data() + token.size();
  const char* start = SkipPlus(token.data(), end);
  auto [next, ec] = std::from_chars(start, end, *out);
  if (ec == std::errc::invalid_argument || next != end || token.empty())
    return NumberError::kNotANumber;
  if (ec == std::errc::result_out_of_range) {
    return ParseFloatOutOfRange(start, end, out) == end ? NumberError::kOk : NumberError::kNonFinite;
  }
  return std::isfinite(*out) ? NumberError::kOk : NumberError::kNonFinite;
}

NumberError ParseDouble(std::string_view token, double* out) {
  const char* end = token.data() + token.size();
  const char* start = SkipPlus(token.data(), end);
  auto [next, ec] = std::from_chars(start, end, *out);
  if (ec == std::errc::invalid_argument || next != end || token.empty())
    return NumberError::kNotANumber;
  if (ec == std::errc::result_out_of_range) {
    // As for floats: underflow is a signed zero, overflow is an error.
    if (LeadingPowerOfTen(start, end) >= 0) return NumberError::kNonFinite;
    *out = (*start == '-') ? -0.0 : 0.0;
    return NumberError::kOk;
  }
  return std::isfinite(*out) ? NumberError::kOk : NumberError::kNonFinite;
}

NumberError ParseUint(std::string_view token, uint64_t* out) {
  if (token.empty() || token[0] < '0' || token[0] > '9') return NumberError::kNotANumber;
  const char* end = token.data() + token.size();
  auto [next, ec] = std::from_chars(token.data(), end, *out);
  if (next != end) return NumberError::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberError::kNonFinite;
  return ec == std::errc() ? NumberError::kOk : NumberError::kNotANumber;
}

void AppendFloat(std::string* out, float v) {
  char buf[32];  // the shortest float text is at most 15 bytes ("-1.1754944e-38")
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, ec == std::errc() ? end : buf);
}

void AppendDouble(std::string* out, double v) {
  char buf[40];  // the shortest double text is at most 24 bytes
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, ec == std::errc() ? end : buf);
}

}  // namespace motiondb::io
