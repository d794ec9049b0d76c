// Label tables: a TSV whose header names the columns and whose first column is
// a sequence name (the format of the Bandai Namco dataset's labels.tsv):
//
//   file<TAB>content<TAB>style
//   dataset-1/dataset-1_bow_active_001.bvh<TAB>bow<TAB>active
//
// Each row becomes the tags {content: bow, style: active} of the sequence named
// in its first column. Blank lines and lines starting with '#' are skipped.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "motiondb/options.h"
#include "motiondb/status.h"

namespace motiondb::ingest {

struct LabelTable {
  std::vector<std::string> columns;    // header, first column included
  std::map<std::string, Tags> rows;    // name -> tags of the other columns

  // The tags for `name`, or null when the table has no row for it.
  const Tags* find(std::string_view name) const;
};

// Parses TSV text; errors name `source` and the line (wrong column count,
// duplicate name, empty header).
Status ParseLabels(std::string_view text, std::string_view source, LabelTable* out);
Status ReadLabels(const std::filesystem::path& path, LabelTable* out);

}  // namespace motiondb::ingest
