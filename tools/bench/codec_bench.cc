// codec_bench: the frame codec against the BVH text it replaces.
//
//   codec_bench [DATA_DIR] [--level N]... [--version V]... [--text-zstd] [--repeat R]
//
// Reads every .bvh under DATA_DIR (default: ../shared/data/bandai beside the
// source tree), parses it with io::ReadBvh, cuts it into kDefaultChunkFrames
// chunks as the store does, encodes them in each chunk --version at each
// --level (0: the version's default, what the store writes for the current
// version) and decodes them back (checked bit for bit). Prints sizes (text, zstd of the text with
// --text-zstd, chunks) and speeds (parse vs decode, in MB/s of float32 output
// and frames/s). Timings are the best of R runs, in CPU time of the one
// thread doing the work, so other processes on a shared machine do not count.
#include <CLI/CLI.hpp>
#include <zstd.h>

#include <algorithm>
#include <bit>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/io/import.h"
#include "format/frame_codec.h"

namespace {

using motiondb::Motion;
using motiondb::Status;
namespace fs = std::filesystem;
namespace fmt = motiondb::format;

struct Capture {
  std::string name;
  std::string text;
  Motion motion;
};

struct Chunk {
  const Capture* capture;
  uint32_t begin, frames, channels;
  std::string bytes;
};

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

template <typename F>
double BestOf(int repeat, F&& run) {
  double best = 1e300;
  for (int i = 0; i < repeat; ++i) {
    const double start = ThreadCpuSeconds();
    run();
    best = std::min(best, ThreadCpuSeconds() - start);
  }
  return best;
}

std::vector<Capture> LoadTexts(const fs::path& dir) {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bvh") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<Capture> captures;
  for (const auto& path : paths) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    captures.push_back({path.filename().string(), ss.str(), {}});
  }
  return captures;
}

Status ParseAll(std::vector<Capture>* captures) {
  for (Capture& c : *captures) {
    MOTIONDB_RETURN_IF_ERROR(
        motiondb::io::ReadBvh(c.text, c.name, motiondb::io::ImportLimits{}, &c.motion));
  }
  return Status::OK();
}

std::vector<Chunk> CutChunks(const std::vector<Capture>& captures) {
  std::vector<Chunk> chunks;
  for (const Capture& c : captures) {
    const auto channels = static_cast<uint32_t>(c.motion.channel_count());
    for (uint32_t b = 0; b < c.motion.frame_count; b += fmt::kDefaultChunkFrames) {
      chunks.push_back({&c, b, std::min(fmt::kDefaultChunkFrames, c.motion.frame_count - b),
                        channels, {}});
    }
  }
  return chunks;
}

std::span<const float> ChunkValues(const Chunk& k) {
  return {k.capture->motion.values.data() + size_t{k.begin} * k.channels,
          size_t{k.frames} * k.channels};
}

Status EncodeAll(std::vector<Chunk>* chunks, const fmt::FrameChunkOptions& options,
                 fmt::FrameChunkStats* total) {
  *total = {};
  for (Chunk& k : *chunks) {
    fmt::FrameChunkStats s;
    MOTIONDB_RETURN_IF_ERROR(
        fmt::EncodeFrameChunk(ChunkValues(k), k.frames, k.channels, options, &k.bytes, &s));
    total->constant_channels += s.constant_channels;
    total->decimal_channels += s.decimal_channels;
    total->raw_channels += s.raw_channels;
    total->escaped_values += s.escaped_values;
    total->payload_bytes += s.payload_bytes;
    total->chunk_bytes += s.chunk_bytes;
  }
  return Status::OK();
}

Status DecodeAll(const std::vector<Chunk>& chunks, bool verify) {
  std::vector<float> out;
  for (const Chunk& k : chunks) {
    MOTIONDB_RETURN_IF_ERROR(fmt::DecodeFrameChunk(k.bytes, k.frames, k.channels, &out));
    if (!verify) continue;
    const auto want = ChunkValues(k);
    for (size_t i = 0; i < want.size(); ++i) {
      if (std::bit_cast<uint32_t>(out[i]) != std::bit_cast<uint32_t>(want[i])) {
        return Status::Corruption(k.capture->name + ": value " + std::to_string(i) + " differs");
      }
    }
  }
  return Status::OK();
}

uint64_t ZstdOfTexts(const std::vector<Capture>& captures, int level) {
  uint64_t total = 0;
  std::string buf;
  for (const Capture& c : captures) {
    buf.resize(ZSTD_compressBound(c.text.size()));
    total += ZSTD_compress(buf.data(), buf.size(), c.text.data(), c.text.size(), level);
  }
  return total;
}

double MB(double bytes) { return bytes / 1e6; }

int Run(const fs::path& dir, const std::vector<int>& versions, const std::vector<int>& levels,
        bool text_zstd, int repeat) {
  std::vector<Capture> captures = LoadTexts(dir);
  if (captures.empty()) {
    std::fprintf(stderr, "codec_bench: no .bvh files under %s\n", dir.c_str());
    return 1;
  }
  uint64_t text_bytes = 0, frames = 0, values = 0;
  Status status;
  const double parse_s = BestOf(repeat, [&] { status = ParseAll(&captures); });
  if (!status.ok()) {
    std::fprintf(stderr, "codec_bench: %s\n", status.ToString().c_str());
    return 1;
  }
  for (const Capture& c : captures) {
    text_bytes += c.text.size();
    frames += c.motion.frame_count;
    values += c.motion.values.size();
  }
  const double float_bytes = 4.0 * values;
  std::printf("data: %s\n%zu files, %llu frames, %llu values (%.1f MB as float32)\n\n",
              dir.c_str(), captures.size(), (unsigned long long)frames,
              (unsigned long long)values, MB(float_bytes));
  std::printf("%-28s %12s %9s\n", "storage", "bytes", "vs text");
  std::printf("%-28s %12llu %8.1f%%\n", "BVH text", (unsigned long long)text_bytes, 100.0);
  if (text_zstd) {
    const uint64_t z = ZstdOfTexts(captures, 19);
    std::printf("%-28s %12llu %8.1f%%\n", "zstd -19 of each BVH file", (unsigned long long)z,
                100.0 * z / text_bytes);
  }
  std::vector<Chunk> chunks = CutChunks(captures);
  std::vector<std::string> speed_rows;
  for (int version : versions) {
    for (int level : levels) {
      fmt::FrameChunkStats stats;
      const fmt::FrameChunkOptions options{static_cast<uint8_t>(version), level};
      const double encode_s = BestOf(1, [&] { status = EncodeAll(&chunks, options, &stats); });
      if (status.ok()) status = DecodeAll(chunks, /*verify=*/true);
      if (!status.ok()) {
        std::fprintf(stderr, "codec_bench: %s\n", status.ToString().c_str());
        return 1;
      }
      const double decode_s = BestOf(repeat, [&] { status = DecodeAll(chunks, false); });
      char label[64];
      if (level == 0) std::snprintf(label, sizeof label, "chunks v%d, default zstd", version);
      else std::snprintf(label, sizeof label, "chunks v%d, zstd %d", version, level);
      std::printf("%-28s %12llu %8.1f%%   (%zu chunks; channels: %u constant, %u decimal, "
                  "%u raw; %llu escapes; %.1f MB before zstd)\n",
                  label, (unsigned long long)stats.chunk_bytes, 100.0 * stats.chunk_bytes / text_bytes,
                  chunks.size(), stats.constant_channels, stats.decimal_channels, stats.raw_channels,
                  (unsigned long long)stats.escaped_values, MB(stats.payload_bytes));
      char row[256];
      std::snprintf(row, sizeof row, "%-28s %9.3f s %9.1f MB/s %12.0f frames/s   (encode %.2f s)",
                    label, decode_s, MB(float_bytes) / decode_s, frames / decode_s, encode_s);
      speed_rows.push_back(row);
    }
  }
  std::printf("\n%-28s %11s %14s %19s\n", "reading frames", "time", "float32 out", "");
  std::printf("%-28s %9.3f s %9.1f MB/s %12.0f frames/s   (%.1f MB/s of text)\n",
              "io::ReadBvh (parse text)", parse_s, MB(float_bytes) / parse_s, frames / parse_s,
              MB(text_bytes) / parse_s);
  for (const std::string& row : speed_rows) std::printf("%s\n", row.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"codec_bench: frame codec sizes and speeds against BVH text"};
  std::string dir = std::string(MOTIONDB_SOURCE_DIR) + "/../shared/data/bandai";
  std::vector<int> levels, versions;
  bool text_zstd = false;
  int repeat = 3;
  app.add_option("data_dir", dir, "folder searched recursively for .bvh files");
  app.add_option("--level", levels, "zstd level(s) of the chunks; 0 (default): the version's own")
      ->check(CLI::Range(0, 22));
  app.add_option("--version", versions, "chunk version(s) to write (default: the store's)")
      ->check(CLI::Range(int{fmt::kOldestFrameChunkVersion}, int{fmt::kFrameChunkVersion}));
  app.add_flag("--text-zstd", text_zstd, "also compress each BVH file with zstd -19 (slow)");
  app.add_option("--repeat", repeat, "timed runs of parse and decode; the best is shown")
      ->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);
  if (levels.empty()) levels.push_back(0);
  if (versions.empty()) versions.push_back(fmt::kFrameChunkVersion);
  return Run(dir, versions, levels, text_zstd, repeat);
}
