#include "engine/io/text_scanner.h"

#include <algorithm>

namespace motiondb::io {

bool HasBinaryByte(std::string_view s) {
  return std::any_of(s.begin(), s.end(), [](char ch) {
    unsigned char c = static_cast<unsigned char>(ch);
    return (c < 0x20 && !IsSpace(ch)) || c == 0x7f;
  });
}

std::string Quote(std::string_view s) {
  // Long enough to recognise a token, short enough to keep the message one line.
  constexpr size_t kMaxQuoted = 40;
  // Bytes >= 0x80 are kept for UTF-8 names, but escaped in binary junk, where
  // they would make the message invalid text.
  const bool binary = HasBinaryByte(s);
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < kMaxQuoted; ++i) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f || (binary && c >= 0x80)) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (s.size() > kMaxQuoted) out += "...";
  out += "'";
  return out;
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

std::string Located(std::string_view source, size_t line, std::string_view reason) {
  std::string out(source);
  out += ':';
  out += std::to_string(line);
  out += ": ";
  out += reason;
  return out;
}

TextScanner::TextScanner(std::string_view text, std::string_view source)
    : text_(text), source_(source) {
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
}

bool TextScanner::SkipBlank() {
  while (pos_ < text_.size() && IsSpace(text_[pos_])) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  return pos_ < text_.size();
}

std::string_view TextScanner::Token() {
  if (!SkipBlank()) return {};
  size_t start = pos_;
  while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
  return text_.substr(start, pos_ - start);
}

std::string_view TextScanner::TokenOnLine() {
  while (pos_ < text_.size() && IsInlineSpace(text_[pos_])) ++pos_;
  if (pos_ >= text_.size() || text_[pos_] == '\n') return {};
  size_t start = pos_;
  while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
  return text_.substr(start, pos_ - start);
}

std::string_view TextScanner::RestOfLine() {
  size_t start = pos_;
  size_t nl = text_.find('\n', pos_);
  if (nl == std::string_view::npos) nl = text_.size();
  std::string_view rest = text_.substr(start, nl - start);
  pos_ = nl;
  if (pos_ < text_.size()) {
    ++pos_;
    ++line_;
  }
  return Trim(rest);
}

void TextScanner::AdvanceTo(const char* p) {
  size_t target = static_cast<size_t>(p - text_.data());
  line_ += static_cast<size_t>(std::count(text_.begin() + pos_, text_.begin() + target, '\n'));
  pos_ = target;
}

Status TextScanner::ErrorAt(size_t line, std::string_view reason) const {
  return Status::InvalidArgument(Located(source_, line, reason));
}

Status TextScanner::LimitErrorAt(size_t line, std::string_view reason) const {
  return Status::ResourceLimit(Located(source_, line, reason));
}

Status TextScanner::Unexpected(std::string_view token, std::string_view expected) const {
  if (token.empty()) return Error("unexpected end of file, expected " + std::string(expected));
  if (HasBinaryByte(token)) return Error("binary data " + Quote(token) + " in a text file");
  return Error("unexpected " + Quote(token) + ", expected " + std::string(expected));
}

}  // namespace motiondb::io
