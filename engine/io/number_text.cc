#include "engine/io/number_text.h"

#include <bit>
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

// Powers of ten that float (up to 10^10: 5^10 < 2^24) and double (up to
// 10^22: 5^22 < 2^53) hold exactly.
constexpr float kExactPowerF[] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 1e7f, 1e8f, 1e9f, 1e10f};
constexpr double kExactPowerD[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                   1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// Capture files spell nearly every number as [-]digits[.digits] with few
// digits. Such a number m / 10^f with m and 10^f both exact in float (or in
// double) is one correctly rounded division away (Clinger's fast path), the
// same float from_chars gives, at a fraction of its cost. Returns nullptr for
// anything else (an exponent, many digits, no digits), which from_chars
// parses. The double path rounds twice, which differs from rounding once only
// when the double lands exactly halfway between two floats (any other double
// is nearer the true value than every halfway point, itself a double): that
// case also goes to from_chars.
const char* ParseSimpleDecimal(const char* p, const char* end, float* out) {
  const bool negative = p < end && *p == '-';
  if (negative) ++p;
  uint64_t m = 0;
  int digits = 0, fraction = 0;  // significant digits in m; digits after the point
  const char* start = p;
  // Digits from the first non-zero one are counted whatever m holds: past 19
  // it may have wrapped, and the number is refused below.
  auto digit = [&](unsigned d) {
    digits += digits > 0 || d != 0;
    m = m * 10 + d;
  };
  for (; p < end && static_cast<unsigned>(*p - '0') < 10; ++p) digit(static_cast<unsigned>(*p - '0'));
  const char* integer_end = p;
  if (p < end && *p == '.')
    for (++p; p < end && static_cast<unsigned>(*p - '0') < 10; ++p, ++fraction) digit(static_cast<unsigned>(*p - '0'));
  if (integer_end == start && fraction == 0) return nullptr;  // "", "-", ".", "-."
  if (digits > 19 || fraction > 22 || (p < end && (*p == 'e' || *p == 'E'))) return nullptr;
  float v;
  if (m <= (uint64_t{1} << 24) && fraction <= 10) {
    v = static_cast<float>(m) / kExactPowerF[fraction];
  } else if (m <= (uint64_t{1} << 53)) {
    const double d = static_cast<double>(m) / kExactPowerD[fraction];
    // Halfway: of the 29 mantissa bits a (normal) float drops, only the top
    // one is set. Such a d goes to from_chars, which rounds once.
    if ((std::bit_cast<uint64_t>(d) & ((uint64_t{1} << 29) - 1)) == uint64_t{1} << 28) return nullptr;
    v = static_cast<float>(d);
  } else {
    return nullptr;
  }
  *out = negative ? -v : v;
  return p;
}

}  // namespace

const char* ParseFloatPrefix(const char* p, const char* end, float* out) {
  p = SkipPlus(p, end);
  if (const char* next = ParseSimpleDecimal(p, end, out)) return next;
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
