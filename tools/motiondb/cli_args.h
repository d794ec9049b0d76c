// Checking what the user typed and printing what the database holds: the
// ranges of numeric options, the one rule for frame ranges, and names made
// safe for a terminal. Shared by every subcommand.
//
// Ranges. A numeric option is checked as text, before CLI11 converts it (CLI11
// reads an unsigned "-1" as 2^64-1, "010" as octal 8 and lets "nan" through
// a range), so anything but a plain decimal number inside the option's range
// is a usage error (exit 2) that names the option and the range:
//   motiondb query: --top: -1 is not a whole number in [1, 100000]
//
// Frame ranges. `--frames A:B` selects frames [A, B) of a capture of N frames;
// A defaults to 0 and B to N. It must satisfy A < B <= N, whatever the command
// (query --seq, query FILE, export, render; the Python module's frames= too):
// a range past the end or an empty one is a usage error naming the capture's
// frames, never a silently shorter range.
//
// Names. Every name the commands print goes through motiondb::Printable
// (motiondb/printable.h), so no sequence, joint, file or tag name can act on
// the terminal or break a line; JSON output is exact instead, with JSON's own
// escapes.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <string_view>

#include "motiondb/status.h"

namespace motiondb::cli {

// A whole decimal number in [lo, hi] (no sign, no hex or octal, no exponent).
CLI::Validator WholeIn(uint64_t lo, uint64_t hi);
// A finite decimal number in [lo, hi], or (lo, hi] with `open_lo`.
CLI::Validator RealIn(double lo, double hi, bool open_lo = false);

// Frames [*begin, *end) of a capture of `frame_count` frames named `what` in
// errors, from "A:B" (either side may be empty) by the rule above; an empty
// `text` selects every frame. InvalidArgument (a usage error) otherwise.
Status FrameRange(const std::string& text, uint32_t frame_count, std::string_view what, uint32_t* begin,
                  uint32_t* end);

}  // namespace motiondb::cli
