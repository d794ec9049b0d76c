// Printable: text from captures and databases made safe to show on a terminal
// or inside a one-line message. Sequence, joint, file and tag names are
// whatever bytes their authors wrote: printed raw, an escape sequence could
// move the cursor, recolour or clear the screen, and a newline could forge a
// line of output. JSON output needs none of this (JSON escapes its own).
//
// Thread safety: a pure function.
#pragma once

#include <string>
#include <string_view>

namespace motiondb {

// `text` with control characters escaped — C0 controls and DEL as \xNN, C1
// controls and the Unicode characters that break or reorder lines (U+2028,
// U+2029, bidirectional marks, embeddings, overrides and isolates) as
// \u{NNNN} — and each byte that is not part of valid UTF-8 as \xNN. Every
// other character, backslash included, is kept as it is.
std::string Printable(std::string_view text);

}  // namespace motiondb
