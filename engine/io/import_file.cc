// ImportFile and IsCaptureFile: from a path to a Motion.
//
// The file's size is checked against ImportLimits::max_file_bytes before
// anything is read, then it is read with one read() into a string. Error
// messages name the path as given.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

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

Status ImportAmc(const fs::path& path, const ImportOptions& options, const std::string& text,
                 Motion* out) {
  fs::path asf_path = options.asf_override;
  if (asf_path.empty()) MOTIONDB_RETURN_IF_ERROR(FindSkeletonFor(path, &asf_path));
  std::string asf_text;
  MOTIONDB_RETURN_IF_ERROR(ReadWholeFile(asf_path, options.limits, &asf_text));
  Skeleton skeleton;
  MOTIONDB_RETURN_IF_ERROR(ReadAsf(asf_text, asf_path.string(), options.limits, &skeleton));
  MOTIONDB_RETURN_IF_ERROR(ReadAmc(text, path.string(), skeleton, options.limits, out));
  if (options.amc_frames_per_second > 0) out->frame_time = 1.0 / options.amc_frames_per_second;
  return Status::OK();
}

}  // namespace

bool IsCaptureFile(const fs::path& path) {
  std::string ext = LowerExtension(path);
  return ext == ".bvh" || ext == ".amc";
}

Status ImportFile(const fs::path& path, const ImportOptions& options, Motion* out) {
  std::string ext = LowerExtension(path);
  if (ext == ".asf")
    return Status::InvalidArgument(path.string() + ": an .asf file is a skeleton, not a capture; import its .amc files");
  if (!IsCaptureFile(path))
    return Status::NotSupported(path.string() + ": unknown capture format (expected .bvh or .amc)");
  std::string text;
  MOTIONDB_RETURN_IF_ERROR(ReadWholeFile(path, options.limits, &text));
  if (ext == ".bvh") return ReadBvh(text, path.string(), options.limits, out);
  return ImportAmc(path, options, text, out);
}

}  // namespace motiondb::io
