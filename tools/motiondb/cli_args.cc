#include "tools/motiondb/cli_args.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "motiondb/printable.h"

namespace motiondb::cli {

namespace {

// A plain decimal whole number (digits only) that fits in 64 bits.
bool ParseWhole(std::string_view s, uint64_t* v) {
  if (s.empty() || s.size() > 20) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
  return ec == std::errc() && p == s.data() + s.size();
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

CLI::Validator WholeIn(uint64_t lo, uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) {
        uint64_t v = 0;
        if (ParseWhole(text, &v) && v >= lo && v <= hi) return std::string();
        return Printable(text) + " is not a whole number in " + range;
      },
      "in " + range);
}

CLI::Validator RealIn(double lo, double hi, bool open_lo) {
  const std::string range = (open_lo ? "(" : "[") + Number(lo) + ", " + Number(hi) + "]";
  return CLI::Validator(
      [lo, hi, open_lo, range](std::string& text) {
        double v = 0;
        auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        const bool number = !text.empty() && ec == std::errc() && p == text.data() + text.size() && std::isfinite(v);
        if (number && (open_lo ? v > lo : v >= lo) && v <= hi) return std::string();
        return Printable(text) + " is not a number in " + range;
      },
      "in " + range);
}

Status FrameRange(const std::string& text, uint32_t frame_count, std::string_view what, uint32_t* begin,
                  uint32_t* end) {
  *begin = 0;
  *end = frame_count;
  if (text.empty()) return Status::OK();
  const std::string shown = "--frames " + Printable(text);
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return Status::InvalidArgument(shown + ": wants A:B (frames A to B, B excluded)");
  const std::string_view a = std::string_view(text).substr(0, colon), b = std::string_view(text).substr(colon + 1);
  uint64_t first = 0, last = frame_count;
  if ((!a.empty() && !ParseWhole(a, &first)) || (!b.empty() && !ParseWhole(b, &last)))
    return Status::InvalidArgument(shown + ": wants A:B with whole numbers A < B");
  if (!b.empty() && first >= last)
    return Status::InvalidArgument(shown + ": selects no frames (A must be less than B)");
  if (last > frame_count || first >= frame_count)
    return Status::InvalidArgument(shown + " is outside " + Printable(what) + ", which has frames 0:" +
                                   std::to_string(frame_count));
  *begin = static_cast<uint32_t>(first);
  *end = static_cast<uint32_t>(last);
  return Status::OK();
}

}  // namespace motiondb::cli
