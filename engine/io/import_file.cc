// ImportFile, ImportText and their helpers: from a path, a stream or bytes to
// a Motion.
//
// A file's size is checked against ImportLimits::max_file_bytes before
// anything is read, then it is read with one read() into a string; a stream
// (standard input) has no size, so it is read in blocks and refused as soon as
// it holds more. Error messages name the path as given, or the stream's name.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "engine/io/gltf.h"
#include "engine/io/import.h"

namespace motiondb::io {

namespace fs = std::filesystem;

namespace {

std::string LowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return ext;
}

Status ReadWholeFile(const fs::path& path, const ImportLimits& limits, std::string* out) {
  const std::string name = path.string();
  std::error_code ec;
  uintmax_t size = fs::file_size(path, ec);
  if (ec) {
    return ec == std::errc::no_such_file_or_directory ? Status::NotFound(name + ": no such file")
                                                      : Status::IOError(name + ": " + ec.message());
  }
  if (size > limits.max_file_bytes)
    return Status::ResourceLimit(name + ": " + std::to_string(size) + " bytes, beyond the limit of " +
                                 std::to_string(limits.max_file_bytes));
  std::FILE* f = std::fopen(name.c_str(), "rb");
  if (f == nullptr) return Status::IOError(name + ": " + std::strerror(errno));
  out->resize(static_cast<size_t>(size));
  size_t got = size > 0 ? std::fread(out->data(), 1, out->size(), f) : 0;
  bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return Status::IOError(name + ": read failed");
  out->resize(got);  // a file that shrank while being read
  return Status::OK();
}

// "01_01.amc" -> "01.asf" beside it, else the only .asf in the folder.
Status FindSkeletonFor(const fs::path& amc, fs::path* asf) {
  const fs::path dir = amc.parent_path().empty() ? fs::path(".") : amc.parent_path();
  std::string stem = amc.stem().string();
  std::string prefix = stem.substr(0, stem.find('_'));
  std::error_code ec;
  std::vector<fs::path> candidates;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    if (LowerExtension(it->path()) != ".asf") continue;
    if (it->path().stem().string() == prefix) {
      *asf = it->path();
      return Status::OK();
    }
    candidates.push_back(it->path());
  }
  if (candidates.size() == 1) {
    *asf = candidates[0];
    return Status::OK();
  }
  return Status::NotFound(amc.string() + ": no skeleton " + prefix + ".asf beside it" +
                          (candidates.empty() ? "" : " (and several other .asf files)"));
}

// AMC `text` (named `source`) with the skeleton of the ASF file `asf_path`.
Status ImportAmc(std::string_view text, std::string_view source, const fs::path& asf_path,
                 const ImportOptions& options, Motion* out) {
  std::string asf_text;
  MOTIONDB_RETURN_IF_ERROR(ReadWholeFile(asf_path, options.limits, &asf_text));
  Skeleton skeleton;
  MOTIONDB_RETURN_IF_ERROR(ReadAsf(asf_text, asf_path.string(), options.limits, &skeleton, options.warnings));
  MOTIONDB_RETURN_IF_ERROR(ReadAmc(text, source, skeleton, options.limits, out));
  if (options.amc_frames_per_second > 0) out->frame_time = 1.0 / options.amc_frames_per_second;
  return Status::OK();
}

// The first line of `text` that is neither blank nor a '#' comment, trimmed.
std::string_view FirstContentLine(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
  while (!text.empty()) {
    const size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    const size_t first = line.find_first_not_of(" \t\r");
    line = first == std::string_view::npos ? std::string_view() : line.substr(first);
    line = line.substr(0, line.find_last_not_of(" \t\r") + 1);
    if (!line.empty() && line[0] != '#') return line;
    if (eol == std::string_view::npos) break;
    text.remove_prefix(eol + 1);
  }
  return {};
}

char AsciiUpper(char c) { return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c; }

// Whether `line` starts with the word `word` (ASCII case-insensitive), followed
// by the end of the line or a blank.
bool StartsWithWord(std::string_view line, std::string_view word) {
  if (line.size() < word.size()) return false;
  for (size_t i = 0; i < word.size(); ++i)
    if (AsciiUpper(line[i]) != word[i]) return false;
  return line.size() == word.size() || line[word.size()] == ' ' || line[word.size()] == '\t';
}

bool IsGltf(const std::string& ext) { return ext == ".gltf" || ext == ".glb"; }

GltfReadOptions GltfOptions(const ImportOptions& options, const std::string& animation) {
  GltfReadOptions read;
  read.limits = options.limits;
  read.resample_fps = options.gltf_frames_per_second;
  read.animation = animation;
  return read;
}

// The captures of a glTF file (all, or the animation `animation` names).
Status ImportGltf(const fs::path& path, const ImportOptions& options, const std::string& animation,
                  std::vector<ImportedCapture>* out) {
  std::string bytes;
  MOTIONDB_RETURN_IF_ERROR(ReadWholeFile(path, options.limits, &bytes));
  return ReadGltf(bytes, path.string(), path.parent_path(), GltfOptions(options, animation), out);
}

// The one capture of glTF `all` (named `source`), or the list to choose from.
Status OnlyCapture(std::vector<ImportedCapture>* all, const std::string& source, Motion* out) {
  if (all->size() > 1) {
    std::string names;
    for (size_t i = 0; i < all->size() && i < 4; ++i) names += (i ? ", " : "") + source + (*all)[i].suffix;
    return Status::InvalidArgument(source + ": " + std::to_string(all->size()) + " animations; name one, as in " +
                                   names + (all->size() > 4 ? ", ..." : ""));
  }
  *out = std::move(all->front().motion);
  return Status::OK();
}

// "walk.glb#run" -> ("walk.glb", "run") when no file is named so and walk.glb is one.
bool SplitAnimation(const fs::path& path, fs::path* file, std::string* animation) {
  const std::string text = path.string();
  const size_t hash = text.rfind('#');
  if (hash == std::string::npos) return false;
  std::error_code ec;
  if (fs::exists(path, ec)) return false;
  const fs::path candidate = text.substr(0, hash);
  if (!IsGltf(LowerExtension(candidate)) || !fs::is_regular_file(candidate, ec)) return false;
  *file = candidate;
  *animation = text.substr(hash + 1);
  return true;
}

}  // namespace

bool IsCaptureFile(const fs::path& path) {
  std::string ext = LowerExtension(path);
  return ext == ".bvh" || ext == ".amc" || IsGltf(ext);
}

Status ImportFile(const fs::path& path, const ImportOptions& options, Motion* out) {
  fs::path file;
  std::string animation;
  if (SplitAnimation(path, &file, &animation)) {
    std::vector<ImportedCapture> one;
    MOTIONDB_RETURN_IF_ERROR(ImportGltf(file, options, animation, &one));
    *out = std::move(one.front().motion);
    return Status::OK();
  }
  std::string ext = LowerExtension(path);
  if (ext == ".asf")
    return Status::InvalidArgument(path.string() + ": an .asf file is a skeleton, not a capture; import its .amc files");
  if (!IsCaptureFile(path))
    return Status::NotSupported(path.string() + ": unknown capture format (expected .bvh, .amc, .gltf or .glb)");
  if (IsGltf(ext)) {
    std::vector<ImportedCapture> all;
    MOTIONDB_RETURN_IF_ERROR(ImportGltf(path, options, "", &all));
    return OnlyCapture(&all, path.string(), out);
  }
  std::string text;
  MOTIONDB_RETURN_IF_ERROR(ReadWholeFile(path, options.limits, &text));
  if (ext == ".bvh") return ReadBvh(text, path.string(), options.limits, out, options.warnings);
  fs::path asf_path = options.asf_override;
  if (asf_path.empty()) MOTIONDB_RETURN_IF_ERROR(FindSkeletonFor(path, &asf_path));
  return ImportAmc(text, path.string(), asf_path, options, out);
}

Status ImportCaptures(const fs::path& path, const ImportOptions& options, std::vector<ImportedCapture>* out) {
  out->clear();
  if (IsGltf(LowerExtension(path))) return ImportGltf(path, options, "", out);
  out->emplace_back();
  return ImportFile(path, options, &out->back().motion);
}

std::optional<SourceFormat> SniffFormat(std::string_view text) {
  if (text.substr(0, 4) == "glTF") return SourceFormat::kGltf;  // a GLB container
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text[first] == '{') return SourceFormat::kGltf;  // glTF JSON
  const std::string_view line = FirstContentLine(text);
  if (StartsWithWord(line, "HIERARCHY")) return SourceFormat::kBvh;
  for (std::string_view keyword : {":FULLY-SPECIFIED", ":DEGREES", ":RADIANS", ":SAMPLES-PER-SECOND"})
    if (StartsWithWord(line, keyword)) return SourceFormat::kAsfAmc;
  if (!line.empty() && line.find_first_not_of("0123456789") == std::string_view::npos)
    return SourceFormat::kAsfAmc;  // an AMC without a header starts with frame 1
  return std::nullopt;
}

Status ImportText(std::string_view text, SourceFormat format, std::string_view source,
                  const ImportOptions& options, Motion* out) {
  if (text.size() > options.limits.max_file_bytes)
    return Status::ResourceLimit(std::string(source) + ": " + std::to_string(text.size()) +
                                 " bytes, beyond the limit of " + std::to_string(options.limits.max_file_bytes));
  switch (format) {
    case SourceFormat::kBvh:
      return ReadBvh(text, source, options.limits, out, options.warnings);
    case SourceFormat::kAsfAmc:
      if (options.asf_override.empty())
        return Status::InvalidArgument(std::string(source) +
                                       ": an AMC motion needs its skeleton: give its .asf file");
      return ImportAmc(text, source, options.asf_override, options, out);
    case SourceFormat::kGltf: {  // no folder: external buffers are not found
      std::vector<ImportedCapture> all;
      MOTIONDB_RETURN_IF_ERROR(ReadGltf(text, source, "", GltfOptions(options, ""), &all));
      return OnlyCapture(&all, std::string(source), out);
    }
  }
  return Status::InvalidArgument(std::string(source) + ": unknown capture format " +
                                 std::to_string(static_cast<int>(format)));
}

Status ReadStream(std::FILE* stream, std::string_view source, const ImportLimits& limits, std::string* out) {
  out->clear();
  constexpr size_t kBlock = size_t{1} << 16;
  while (true) {
    const size_t had = out->size();
    // One byte past the limit is enough to know the stream is too long.
    const uint64_t room = limits.max_file_bytes + 1 - had;
    const size_t want = static_cast<size_t>(std::min<uint64_t>(kBlock, room));
    out->resize(had + want);
    const size_t got = std::fread(out->data() + had, 1, want, stream);
    out->resize(had + got);
    if (out->size() > limits.max_file_bytes) {
      out->clear();
      out->shrink_to_fit();
      return Status::ResourceLimit(std::string(source) + ": more than " + std::to_string(limits.max_file_bytes) +
                                   " bytes, beyond the limit");
    }
    if (got < want) break;
  }
  if (std::ferror(stream)) return Status::IOError(std::string(source) + ": read failed: " + std::strerror(errno));
  return Status::OK();
}

}  // namespace motiondb::io
