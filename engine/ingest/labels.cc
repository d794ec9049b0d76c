#include "motiondb/ingest.h"

#include <fstream>
#include <sstream>

namespace motiondb::ingest {

namespace {

std::vector<std::string> SplitTabs(std::string_view line) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    size_t tab = line.find('\t', start);
    out.emplace_back(line.substr(start, tab == std::string_view::npos ? std::string_view::npos : tab - start));
    if (tab == std::string_view::npos) return out;
    start = tab + 1;
  }
}

}  // namespace

const Tags* LabelTable::find(std::string_view name) const {
  auto it = rows.find(std::string(name));
  return it == rows.end() ? nullptr : &it->second;
}

Status ParseLabels(std::string_view text, std::string_view source, LabelTable* out) {
  *out = LabelTable();
  size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line[0] == '#') continue;
    const std::string where = std::string(source) + ":" + std::to_string(line_no) + ": ";
    std::vector<std::string> cells = SplitTabs(line);
    if (out->columns.empty()) {
      if (cells.size() < 2 || cells[0].empty())
        return Status::InvalidArgument(where + "header needs a name column and at least one label column");
      out->columns = std::move(cells);
      continue;
    }
    if (cells.size() != out->columns.size())
      return Status::InvalidArgument(where + "expected " + std::to_string(out->columns.size()) +
                                     " tab-separated columns, got " + std::to_string(cells.size()));
    if (cells[0].empty()) return Status::InvalidArgument(where + "empty name");
    Tags tags;
    for (size_t c = 1; c < cells.size(); ++c) tags.emplace_back(out->columns[c], cells[c]);
    if (!out->rows.emplace(cells[0], std::move(tags)).second)
      return Status::InvalidArgument(where + "'" + cells[0] + "' is labelled twice");
  }
  if (out->columns.empty()) return Status::InvalidArgument(std::string(source) + ": no header line");
  return Status::OK();
}

Status ReadLabels(const std::filesystem::path& path, LabelTable* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IOError(path.string() + ": cannot open");
  std::ostringstream buf;
  buf << in.rdbuf();
  return ParseLabels(buf.str(), path.string(), out);
}

}  // namespace motiondb::ingest
