// TextScanner: a cursor over capture-file text that yields whitespace-separated
// tokens and whole lines while counting lines, and formats the importers' errors.
//
// It never copies the text: tokens and lines are string_views into it, valid as
// long as the text is. Whitespace is space, tab, CR, FF and VT; only LF ends a
// line, so CRLF files read like LF files. A UTF-8 byte-order mark at the start is
// skipped. Errors are one line, "<source>:<line>: <reason>", with any quoted
// input made printable (Quote) so binary junk cannot break the line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "motiondb/status.h"

namespace motiondb::io {

inline bool IsInlineSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}
inline bool IsSpace(char c) { return c == '\n' || IsInlineSpace(c); }

// True when `s` holds a control byte other than whitespace (NUL, ESC, DEL ...):
// the sign of a binary file rather than a malformed text one.
bool HasBinaryByte(std::string_view s);

// `s` quoted for an error message: at most 40 bytes, control bytes as \xNN
// (and, in a string holding any, bytes >= 0x80 too).
std::string Quote(std::string_view s);

// ASCII case-insensitive equality (keywords; channel and unit names).
bool EqualsIgnoreCase(std::string_view a, std::string_view b);

// `s` without leading and trailing whitespace.
std::string_view Trim(std::string_view s);

class TextScanner {
 public:
  TextScanner(std::string_view text, std::string_view source);

  // The next token, skipping whitespace and line breaks; empty at the end.
  // line() is the token's line afterwards.
  std::string_view Token();
  // The next token only if it is on the current line; empty otherwise (the
  // cursor then stays before the line break).
  std::string_view TokenOnLine();
  // The rest of the current line, trimmed, consuming its line break.
  std::string_view RestOfLine();
  // Skips whitespace and line breaks; true if any text remains.
  bool SkipBlank();
  bool AtEnd() const { return pos_ >= text_.size(); }

  // 1-based line of the last token (or of the cursor after SkipBlank).
  size_t line() const { return line_; }
  std::string_view source() const { return source_; }
  const char* cursor() const { return text_.data() + pos_; }
  const char* end() const { return text_.data() + text_.size(); }
  // Moves the cursor to `p` (inside the text, after cursor()), counting the
  // line breaks skipped.
  void AdvanceTo(const char* p);

  // InvalidArgument("<source>:<line>: <reason>") at the current line.
  Status Error(std::string_view reason) const { return ErrorAt(line_, reason); }
  Status ErrorAt(size_t line, std::string_view reason) const;
  // ResourceLimit, same shape.
  Status LimitError(std::string_view reason) const { return LimitErrorAt(line_, reason); }
  Status LimitErrorAt(size_t line, std::string_view reason) const;
  // The error for an unexpected token: names binary data as such.
  Status Unexpected(std::string_view token, std::string_view expected) const;

 private:
  std::string_view text_;
  std::string_view source_;
  size_t pos_ = 0;
  size_t line_ = 1;
};

// "<source>:<line>: <reason>" — for code that reports without a scanner.
std::string Located(std::string_view source, size_t line, std::string_view reason);

}  // namespace motiondb::io
