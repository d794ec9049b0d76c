// The pictures the CLI writes (render, query --render, segments --plot,
// eval --plot), drawn by tools/view over the public API.
#pragma once

#include <string>
#include <vector>

#include "motiondb/database.h"
#include "motiondb/positions.h"
#include "tools/view/pictures.h"

namespace motiondb::cli {

// The format of a plot's path: .svg or .png (a plot does not move, so no .gif).
Status PlotFormat(const std::string& path, view::ImageFormat* out);

// Writes `bytes` to `path` whole; IOError naming the path.
Status WritePicture(const std::string& path, const std::string& bytes);

// "frames [A, B)" of a take that starts at source frame `begin`.
std::string RangeText(uint32_t begin, uint32_t end);

// The example (its positions and label) in the first row, then each hit at
// its matching frames, labelled with rank, name, score and range.
Status RenderHits(const Database& db, view::Take example, const std::vector<QueryHit>& hits, Node node,
                  const std::string& path);

// The ISOMAP curve of `node` of `info` with its cuts and pattern ids.
Status PlotSegments(const Database& db, const SequenceInfo& info, Node node, const std::string& path);

// Per-class AP and the precision-recall curve.
Status PlotRetrieval(const view::RetrievalSummary& summary, const std::string& path);

}  // namespace motiondb::cli
