#include "tools/motiondb/cli.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

namespace motiondb::cli {

int Report(std::string_view command, const Status& status) {
  if (status.ok()) return kExitOk;
  std::cerr << "motiondb " << command << ": " << Printable(status.message()) << "\n";
  return kExitFailed;
}

void Warn(std::string_view command, std::string_view message) {
  std::cerr << "motiondb " << command << ": warning: " << Printable(message) << "\n";
}

Status OpenDatabase(const std::string& path, bool read_only, std::unique_ptr<Database>* db) {
  OpenOptions options;
  options.read_only = read_only;
  return Database::Open(path, options, db);
}

Status ParseWhere(const std::vector<std::string>& args, Tags* out) {
  out->clear();
  for (const std::string& a : args) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      return Status::InvalidArgument("--where '" + a + "' is not KEY=VALUE");
    out->emplace_back(a.substr(0, eq), a.substr(eq + 1));
  }
  return Status::OK();
}

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO)) {}
ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Update(size_t done, size_t total, std::string_view detail) {
  if (!enabled_ || total == 0) return;
  const int64_t now = std::chrono::duration_cast<std::chrono::milliseconds>(
                          std::chrono::steady_clock::now().time_since_epoch())
                          .count();
  if (done < total && now - last_draw_ms_ < 100) return;  // 10 redraws a second is plenty
  last_draw_ms_ = now;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * done / total);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(kWidth, '.');
  const std::string tail = Printable(detail.substr(0, 40));
  std::fprintf(stderr, "\r%s [%s] %zu/%zu %-40s", label_.c_str(), bar.c_str(), done, total, tail.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::Finish() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

Status ReadTextFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IOError(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::IOError(path + ": read failed");
  *out = std::move(text).str();
  return Status::OK();
}

void PrintJson(const nlohmann::json& j) {
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

nlohmann::json SequenceJson(const SequenceInfo& info) {
  nlohmann::json tags = nlohmann::json::object();
  for (const auto& [k, v] : info.tags) tags[k] = v;
  return {{"id", info.id},
          {"name", info.name},
          {"frames", info.frame_count},
          {"fps", info.fps()},
          {"frame_time", info.frame_time},
          {"skeleton", info.skeleton_id},
          {"joints", info.joint_count},
          {"channels", info.channel_count},
          {"format", std::string(SourceFormatName(info.source))},
          {"tags", tags},
          {"stored_bytes", info.stored_bytes},
          {"source_path", info.source_path}};
}

}  // namespace motiondb::cli
