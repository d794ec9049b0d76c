// make_seeds OUTDIR: writes the seed corpus of every fuzz target into
// OUTDIR/<target>/ (bvh_fuzz, asf_amc_fuzz, mapping_fuzz, frame_codec_fuzz,
// record_fuzz, query_fuzz, gltf_fuzz, data_file_fuzz). Every seed is made here, from text written in this file or from
// structures encoded by the project's own writers (synthetic motions from
// tools/synth, the frame codec, the record encoders): nothing is copied from
// third-party captures. Deterministic: same build, same bytes.
//
// Seeds are small on purpose (a few KB): libFuzzer mutates short inputs much
// faster, and each seed only needs to reach deep code (a valid header, a valid
// envelope) for mutation to explore from there. Exit status 0, or 1 with a
// one-line error when a file cannot be written or a writer fails.
#include <zstd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/index/index_records.h"
#include "engine/io/gltf.h"
#include "engine/io/import.h"
#include "engine/store/frame_store.h"
#include "engine/store/records.h"
#include "format/frame_codec.h"
#include "format/varint.h"
#include "fuzz/query_input.h"
#include "motiondb/database.h"
#include "fuzz/record_cases.h"
#include "tools/synth/synth.h"

namespace {

namespace fs = std::filesystem;
using namespace motiondb;

// Frames kept from each synthetic motion: enough for the codec's predictors
// to warm up (2 values per channel) and to span a partial chunk, few enough
// that a seed stays a few KB.
constexpr uint32_t kSeedFrames = 12;

bool g_failed = false;

void Write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  std::ofstream f(dir / name, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) {
    std::fprintf(stderr, "make_seeds: %s: cannot write\n", (dir / name).c_str());
    g_failed = true;
  }
}

void Require(const Status& s, const char* what) {
  if (s.ok()) return;
  std::fprintf(stderr, "make_seeds: %s: %s\n", what, s.ToString().c_str());
  std::exit(1);
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// The first kSeedFrames frames of synthetic sequence `index` (a walk, a jump...).
Motion SyntheticMotion(uint64_t index) {
  synth::SynthOptions options;
  options.min_seconds = options.max_seconds = 1;
  Motion m = synth::Generate(index, options).motion;
  m.frame_count = std::min(m.frame_count, kSeedFrames);
  m.values.resize(size_t{m.frame_count} * m.channel_count());
  return m;
}

// ---- BVH ----

constexpr const char* kSmallBvh =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0.00 0.00 0.00\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT LeftUpLeg\n"
    "  {\n"
    "    OFFSET 9.5 -4 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 -40 0\n"
    "    }\n"
    "  }\n"
    "  JOINT Spine\n"
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 3 Xrotation Yrotation Zrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 30 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 3\n"
    "Frame Time: 0.0333333\n"
    "0 90 0 0 0 0 1.5 -2.25 3 -0 1e-3 359.999\n"
    "0.5 90.1 -0.25 10 -20 30 1.6 -2.3 3.1 0.1 2E+1 -180\n"
    "1 90.2 -0.5 179.9 -179.9 0.000001 1.7 -2.4 3.2 0.2 3 4\n";

void BvhSeeds(const fs::path& dir) {
  Write(dir, "small.bvh", kSmallBvh);
  Write(dir, "small_crlf.bvh", Replace(kSmallBvh, "\n", "\r\n"));
  Write(dir, "small_tabs.bvh", Replace(Replace(kSmallBvh, "  ", "\t"), " ", " \t "));
  std::string no_newline = kSmallBvh;
  no_newline.pop_back();
  Write(dir, "no_final_newline.bvh", no_newline);
  std::string zero = kSmallBvh;
  zero = zero.substr(0, zero.find("Frames:")) + "Frames: 0\nFrame Time: 0.008333\n";
  Write(dir, "zero_frames.bvh", zero);
  // Exporters that give every joint six channels (MotionBuilder) and
  // namespaced names (Mixamo).
  std::string six = Replace(kSmallBvh, "CHANNELS 3 Zrotation Xrotation Yrotation",
                            "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation");
  six = Replace(six, "0 90 0 0 0 0 1.5", "0 90 0 0 0 0 9.5 -4 0 1.5");
  six = Replace(six, "0.5 90.1 -0.25 10 -20 30 1.6", "0.5 90.1 -0.25 10 -20 30 9.5 -4 0 1.6");
  six = Replace(six, "1 90.2 -0.5 179.9 -179.9 0.000001 1.7", "1 90.2 -0.5 179.9 -179.9 0.000001 9.5 -4 0 1.7");
  Write(dir, "six_channel_joint.bvh", six);
  Write(dir, "mixamo_names.bvh", Replace(Replace(kSmallBvh, "Hips", "mixamorig:Hips"), "Spine", "mixamorig:Spine"));
  // Full synthetic humans (21 joints) as exported by the project's writer.
  for (uint64_t index : {0, 2, 5}) {
    Motion m = SyntheticMotion(index);
    Write(dir, "synth_" + std::to_string(index) + ".bvh", io::WriteBvh(m, 0, m.frame_count));
  }
}

// ---- ASF/AMC (asf_amc_fuzz input: ASF text, "\n@@AMC@@\n", AMC text) ----

constexpr const char* kAsf =
    ":version 1.10\n"
    ":name seed\n"
    ":units\n"
    "  mass 1.0\n"
    "  length 0.45\n"
    "  angle deg\n"
    ":documentation\n"
    "  written by fuzz/make_seeds.cc\n"
    ":root\n"
    "  order TX TY TZ RX RY RZ\n"
    "  axis XYZ\n"
    "  position 0 0 0\n"
    "  orientation 0 0 0\n"
    ":bonedata\n"
    "  begin\n"
    "    id 1\n"
    "    name lfemur\n"
    "    direction 0.34 -0.94 0\n"
    "    length 7.1\n"
    "    axis 0 0 20 XYZ\n"
    "    dof rx ry rz\n"
    "    limits (-160.0 20.0)\n"
    "           (-70.0 70.0)\n"
    "           (-60.0 70.0)\n"
    "  end\n"
    "  begin\n"
    "    id 2\n"
    "    name ltibia\n"
    "    direction 0.34 -0.94 0\n"
    "    length 7.4\n"
    "    axis 0 0 20 XYZ\n"
    "    dof rx\n"
    "    limits (-10.0 170.0)\n"
    "  end\n"
    "  begin\n"
    "    id 3\n"
    "    name lowerback\n"
    "    direction 0 1 0\n"
    "    length 2.0\n"
    "    axis 0 0 0 XYZ\n"
    "    dof rx ry rz\n"
    "    limits (-20.0 45.0)\n"
    "           (-30.0 30.0)\n"
    "           (-30.0 30.0)\n"
    "  end\n"
    ":hierarchy\n"
    "  begin\n"
    "    root lfemur lowerback\n"
    "    lfemur ltibia\n"
    "  end\n";

constexpr const char* kAmc =
    ":FULLY-SPECIFIED\n"
    ":DEGREES\n"
    "1\n"
    "root 9.37 17.8 -17.4 -2.1 5.6 -3.3\n"
    "lfemur -22.5 2.1 11.0\n"
    "ltibia 35.2\n"
    "lowerback 4.1 -0.3 1.2\n"
    "2\n"
    "lowerback 4.2 -0.2 1.1\n"
    "root 9.38 17.9 -17.3 -2.0 5.5 -3.2\n"
    "ltibia 36.0\n"
    "lfemur -22.0 2.0 10.5\n";

void AsfAmcSeeds(const fs::path& dir) {
  const std::string sep = "\n@@AMC@@\n";
  Write(dir, "cmu_like.txt", std::string(kAsf) + sep + kAmc);
  Write(dir, "asf_only.txt", kAsf);
  Write(dir, "crlf.txt", Replace(std::string(kAsf) + sep + kAmc, "\n", "\r\n"));
  std::string radians = Replace(kAsf, "angle deg", "angle rad");
  Write(dir, "radians.txt", radians + sep + Replace(Replace(kAmc, ":DEGREES", ":RADIANS"), "35.2", "0.61"));
  Write(dir, "samples_per_second.txt", std::string(kAsf) + sep + ":SAMPLES-PER-SECOND 60\n" + kAmc);
  Write(dir, "no_frames.txt", std::string(kAsf) + sep + ":FULLY-SPECIFIED\n:DEGREES\n");
  // The project's own exporters, on the skeleton parsed above.
  Skeleton skeleton;
  Require(io::ReadAsf(kAsf, "seed.asf", io::ImportLimits(), &skeleton), "seed.asf");
  Motion m;
  Require(io::ReadAmc(kAmc, "seed.amc", skeleton, io::ImportLimits(), &m), "seed.amc");
  Write(dir, "rewritten.txt", io::WriteAsf(skeleton) + sep + io::WriteAmc(m, 0, m.frame_count));
}

// ---- mapping files (mapping_fuzz's fixed human names Hips, LeftThigh, ...) ----

void MappingSeeds(const fs::path& dir) {
  const std::string full =
      "# every required landmark, by name\n"
      "Hips = pelvis\nSpine = spine\nChest = chest\nNeck = neck\nHead = head\n"
      "LeftThigh = left_thigh\nLeftShin = left_shin\nLeftFoot = left_foot\nLeftToe = left_toe\n"
      "RightThigh = right_thigh\nRightShin = right_shin\nRightFoot = right_foot\nRightToe = right_toe\n"
      "LeftUpperArm = left_upper_arm\nLeftForeArm = left_forearm\nLeftHand = left_hand\n"
      "RightUpperArm = right_upper_arm\nRightForeArm = right_forearm\nRightHand = right_hand\n";
  Write(dir, "full.map", full);
  Write(dir, "bom_crlf.map", "\xEF\xBB\xBF" + Replace(full, "\n", "\r\n"));
  Write(dir, "leaves_and_ignores.map",
        "Bip01 Ponytail1 = head   # a name with spaces\n"
        "Head = leaf:head\n"
        "ignore Bip01 Prop1\n"
        "\n"
        "   LeftHand   =   leaf:left_hand  \n"
        "a=b=left_foot\n");
  Write(dir, "empty.map", "");
}

// ---- frame codec (frame_codec_fuzz input: frames:u16le channels:u16le mode:u8 body) ----

// The target's modes (fuzz/frame_codec_fuzz.cc).
enum class CodecMode : char { kChunk = 0, kVersion1Payload = 1, kVersion2Streams = 3 };

std::string CodecPrefix(uint32_t frames, uint32_t channels, CodecMode mode) {
  std::string p;
  for (uint32_t v : {frames, channels}) {
    p.push_back(static_cast<char>(v & 0xff));
    p.push_back(static_cast<char>((v >> 8) & 0xff));
  }
  p.push_back(static_cast<char>(mode));
  return p;
}

// The residual streams inside a version 1 chunk (header varints, zstd frame,
// 4-byte checksum), for the mode that has the target compress them itself.
std::string Version1Payload(const std::string& chunk) {
  std::string_view in(chunk);
  in.remove_prefix(1);  // version
  uint64_t frames = 0, channels = 0, payload = 0;
  if (!format::GetVarint64(&in, &frames) || !format::GetVarint64(&in, &channels) ||
      !format::GetVarint64(&in, &payload) || in.size() < 4)
    return std::string();
  in.remove_suffix(4);
  std::string out(payload, '\0');
  const size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
  if (ZSTD_isError(n)) return std::string();
  out.resize(n);
  return out;
}

// The six streams inside a version 2 chunk, each as a varint size and its
// bytes (the target's version 2 stream mode).
std::string Version2Streams(const std::string& chunk) {
  std::string_view in(chunk);
  in.remove_prefix(1);  // version
  uint64_t frames = 0, channels = 0;
  if (!format::GetVarint64(&in, &frames) || !format::GetVarint64(&in, &channels) || in.size() < 4)
    return std::string();
  in.remove_suffix(4);
  std::string out;
  for (int i = 0; i < 6; ++i) {
    uint64_t size = 0, body = 0;
    if (!format::GetVarint64(&in, &size) || in.empty()) return std::string();
    const char coding = in[0];
    in.remove_prefix(1);
    body = size;
    if (coding == 1 && !format::GetVarint64(&in, &body)) return std::string();
    if (body > in.size()) return std::string();
    std::string stream(in.substr(0, body));
    in.remove_prefix(body);
    if (coding == 1) {
      std::string raw(size, '\0');
      if (ZSTD_decompress(raw.data(), raw.size(), stream.data(), stream.size()) != size)
        return std::string();
      stream = raw;
    }
    if (i < 5) format::PutVarint64(&out, stream.size());
    out += stream;
  }
  return out;
}

void CodecSeeds(const fs::path& dir) {
  for (uint64_t index : {0, 3}) {
    Motion m = SyntheticMotion(index);
    const uint32_t channels = static_cast<uint32_t>(m.channel_count());
    std::string v1, v2;
    Require(format::EncodeFrameChunk(m.values, m.frame_count, channels, {1, 3}, &v1), "frame codec");
    Require(format::EncodeFrameChunk(m.values, m.frame_count, channels, {2, 0}, &v2), "frame codec");
    const std::string name = "synth_" + std::to_string(index);
    Write(dir, name + "_chunk", CodecPrefix(m.frame_count, channels, CodecMode::kChunk) + v1.substr(0, v1.size() - 4));
    Write(dir, name + "_payload",
          CodecPrefix(m.frame_count, channels, CodecMode::kVersion1Payload) + Version1Payload(v1));
    Write(dir, name + "_chunk_v2", CodecPrefix(m.frame_count, channels, CodecMode::kChunk) + v2.substr(0, v2.size() - 4));
    Write(dir, name + "_streams_v2",
          CodecPrefix(m.frame_count, channels, CodecMode::kVersion2Streams) + Version2Streams(v2));
  }
  // Values no model predicts: NaN payloads, infinities, -0, denormals.
  const std::vector<float> odd = {std::numeric_limits<float>::quiet_NaN(), -0.0f,
                                  std::numeric_limits<float>::infinity(), 1e-45f, 3.0f, 3.0f};
  for (uint8_t version : {1, 2}) {
    std::string chunk;
    Require(format::EncodeFrameChunk(odd, 3, 2, {version, 3}, &chunk), "frame codec");
    Write(dir, version == 1 ? "special_values_chunk" : "special_values_chunk_v2",
          CodecPrefix(3, 2, CodecMode::kChunk) + chunk.substr(0, chunk.size() - 4));
  }
}

// ---- store records (record_fuzz input: fuzz/record_cases.h) ----

void WriteRecord(const fs::path& dir, const std::string& name, fuzz::RecordCase c,
                 const std::string& sealed) {
  const char selector = static_cast<char>(c);
  Write(dir, name + "_value", std::string(1, selector) + sealed);
  // The payload alone, for the mode in which the target seals it.
  const std::string payload = sealed.substr(2, sealed.size() - format::kEnvelopeOverhead);
  Write(dir, name + "_payload", std::string(1, static_cast<char>(selector | fuzz::kSealFlag)) + payload);
}

// One valid record of each index type under its case's key, each checked to
// decode so that the fuzzer starts from records the decoders accept.
void IndexRecordSeeds(const fs::path& dir) {
  using fuzz::KeyOf;
  using fuzz::RecordCase;
  index::IndexMeta meta;
  meta.generation = 3;
  meta.params = index::DefaultIndexParams();
  for (int n = 0; n < kNodeCount; ++n) meta.pattern_count[n] = 10 + n;
  std::string value = index::EncodeIndexMeta(meta);
  Require(index::DecodeIndexMeta(value, &meta), "index meta seed");
  WriteRecord(dir, "index_meta", RecordCase::kIndexMeta, value);

  index::SequenceIndex si;
  si.sequence_id = fuzz::kSequenceId;
  for (int i = 0; i < body::kLandmarkCount; ++i) si.landmarks[i] = i % 4 == 3 ? -1 : i;
  si.analysis_frames = fuzz::kSequenceFrames;
  std::string key = KeyOf(RecordCase::kSequenceIndex);
  value = index::EncodeSequenceIndex(si, key);  // as written before coarse features
  Require(index::DecodeSequenceIndex(key, value, &si), "sequence index seed");
  WriteRecord(dir, "sequence_index_without_coarse", RecordCase::kSequenceIndex, value);
  features::SequenceFeatures analysed;
  analysed.frames = si.analysis_frames;
  analysed.source_fps = 30;
  analysed.source_frames = si.analysis_frames;
  for (size_t l = 0; l < analysed.leaf.size(); ++l) {
    Eigen::MatrixXf& leaf = analysed.leaf[l];
    leaf.resize(analysed.frames, features::kLeafDims[l]);
    for (Eigen::Index i = 0; i < leaf.rows(); ++i)
      for (Eigen::Index j = 0; j < leaf.cols(); ++j) leaf(i, j) = std::sin(0.1f * float(i) + float(j + l));
  }
  si.coarse = features::Coarsen(analysed);
  si.has_coarse = true;
  value = index::EncodeSequenceIndex(si, key);
  Require(index::DecodeSequenceIndex(key, value, &si), "sequence index seed");
  WriteRecord(dir, "sequence_index", RecordCase::kSequenceIndex, value);
  key = KeyOf(RecordCase::kSignature);
  value = index::EncodeSignature(fuzz::kSequenceId, features::SignatureOf(si.coarse, 0, si.coarse.frames), key);
  features::SequenceSignature signature;
  Require(index::DecodeSignature(key, value, &signature), "signature seed");
  WriteRecord(dir, "signature", RecordCase::kSignature, value);
  key = KeyOf(RecordCase::kSummaryBlock);
  index::SummaryBlock block;
  block.block = index::SummaryBlockOf(fuzz::kSequenceId);
  for (uint64_t id : {fuzz::kSequenceId, fuzz::kSequenceId + 1})
    block.rows.push_back({id, fuzz::kSequenceFrames, features::SummaryOf(signature)});
  value = index::EncodeSummaryBlock(block, key);
  Require(index::DecodeSummaryBlock(key, value, &block), "summary block seed");
  WriteRecord(dir, "summary_block", RecordCase::kSummaryBlock, value);

  index::PatternRow pattern{fuzz::kNode, fuzz::kPatternId, 7, 0.25f, Eigen::VectorXf::LinSpaced(13, -1.0f, 1.0f)};
  key = KeyOf(RecordCase::kPattern);
  value = index::EncodePattern(pattern, key);
  Require(index::DecodePattern(key, value, &pattern), "pattern seed");
  WriteRecord(dir, "pattern", RecordCase::kPattern, value);

  index::PatternList list{fuzz::kSequenceId, fuzz::kNode, {5, 2, 5}, {0, 30, 61}, {30, 61, 100}, {0, 10, 20, 33}};
  key = KeyOf(RecordCase::kPatternList);
  value = index::EncodePatternList(list, key);
  Require(index::DecodePatternList(key, value, &list), "pattern list seed");
  WriteRecord(dir, "pattern_list", RecordCase::kPatternList, value);

  std::vector<index::PostingEntry> posting = {{fuzz::kSequenceId, 0}, {fuzz::kSequenceId, 2}, {4, 1}, {300, 0}};
  key = KeyOf(RecordCase::kPosting);
  value = index::EncodePosting(fuzz::kNode, fuzz::kPatternId, posting, key);
  Require(index::DecodePosting(key, value, &posting), "posting seed");
  WriteRecord(dir, "posting", RecordCase::kPosting, value);
}

void RecordSeeds(const fs::path& dir) {
  using fuzz::KeyOf;
  using fuzz::RecordCase;
  store::Meta meta;
  meta.library_version = "0.1.0";
  meta.created_unix_ms = 1700000000000;
  meta.chunk_frames = fuzz::kChunkFrames;
  meta.params = {{"isomap_k", "8"}, {"qt_diameter", "0.5"}};
  WriteRecord(dir, "meta", RecordCase::kMeta, store::EncodeMeta(meta));

  Motion m = SyntheticMotion(1);
  Skeleton skeleton;
  Require(io::ReadAsf(kAsf, "seed.asf", io::ImportLimits(), &skeleton), "seed.asf");
  WriteRecord(dir, "skeleton_bvh", RecordCase::kSkeleton,
              store::EncodeSkeleton(fuzz::kSkeletonId, m.skeleton, KeyOf(RecordCase::kSkeleton)));
  WriteRecord(dir, "skeleton_asf", RecordCase::kSkeleton,
              store::EncodeSkeleton(fuzz::kSkeletonId, skeleton, KeyOf(RecordCase::kSkeleton)));

  const uint32_t channels = static_cast<uint32_t>(m.channel_count());
  store::SequenceRow row;
  row.info = {.id = fuzz::kSequenceId, .name = "synth_walk.bvh", .frame_count = fuzz::kSequenceFrames,
              .frame_time = 1.0 / 30, .skeleton_id = fuzz::kSkeletonId,
              .joint_count = static_cast<uint32_t>(m.skeleton.joints.size()), .channel_count = channels,
              .source = SourceFormat::kBvh, .tags = {{"content", "walk"}, {"studio", "synth"}},
              .content_hash = fuzz::kContentHash, .stored_bytes = 4096,
              .source_path = "captures/synth_walk.bvh", .ingested_unix_ms = 1700000000000};
  row.chunk_frames = fuzz::kChunkFrames;
  row.chunk_count = (fuzz::kSequenceFrames + fuzz::kChunkFrames - 1) / fuzz::kChunkFrames;
  WriteRecord(dir, "sequence", RecordCase::kSequence, store::EncodeSequence(row, KeyOf(RecordCase::kSequence)));

  // The chunk the fixed key names: frames 64..99 of a 100-frame sequence.
  std::vector<float> values;
  for (uint32_t f = 0; f < fuzz::kChunkFrameCount; ++f)
    for (uint32_t c = 0; c < channels; ++c) values.push_back(m.values[(f % m.frame_count) * channels + c]);
  std::vector<std::string> codec;
  Require(store::EncodeChunks(values, fuzz::kChunkFrameCount, channels, fuzz::kChunkFrameCount, &codec),
          "frame codec");
  store::FrameChunk chunk{fuzz::kSequenceId, fuzz::kChunkIndex, fuzz::kChunkFirstFrame,
                          fuzz::kChunkFrameCount, channels, codec.at(0)};
  WriteRecord(dir, "frame_chunk", RecordCase::kFrameChunk,
              store::EncodeFrameChunk(chunk, KeyOf(RecordCase::kFrameChunk)));

  for (RecordCase c : {RecordCase::kNameRef, RecordCase::kHashRef, RecordCase::kSkeletonHashRef})
    WriteRecord(dir, "id_ref_" + std::to_string(static_cast<int>(c)), c,
                store::EncodeIdRef(fuzz::TypeOf(c), 42, KeyOf(c)));
  IndexRecordSeeds(dir);
}

// ---- queries (query_fuzz input: fuzz/query_input.h) ----

// Frames of a BVH query seed: the longest query the target runs
// (fuzz::kMaxQuerySeconds at the synth's 30 fps); a seed stays ~15 KB.
constexpr uint32_t kQueryFrames = 15;

void QuerySeeds(const fs::path& dir) {
  using fuzz::QueryInput;
  auto stored = [](uint8_t sequence, uint8_t node, uint32_t begin, uint32_t end, uint8_t extra_flags = 0) {
    QueryInput q;
    q.flags = fuzz::kStoredFlag | extra_flags;
    q.sequence = sequence;
    q.node = node;
    q.begin = begin;
    q.end = end;
    return q;
  };
  // Whole stored sequences, every node; frame ranges; re-ranking.
  for (uint8_t n = 0; n < kNodeCount; ++n)
    Write(dir, "stored_node_" + std::to_string(n), EncodeQueryInput(stored(n % 8, n, 0, 0xffffffff)));
  Write(dir, "stored_range", EncodeQueryInput(stored(1, 0, 10, 40, fuzz::kExcludeSelfFlag)));
  Write(dir, "stored_index_only", EncodeQueryInput(stored(2, 4, 0, 30, fuzz::kIndexOnlyFlag | fuzz::kExcludeSelfFlag)));
  Write(dir, "stored_index_scores", EncodeQueryInput(stored(3, 0, 0, 0xffffffff, fuzz::kIndexScoresFlag)));
  for (uint32_t filter : {1u, 2u, 5u}) {
    QueryInput filtered = stored(1, 0, 0, 0xffffffff);
    filtered.filter = filter;
    Write(dir, "stored_filter_" + std::to_string(filter), EncodeQueryInput(filtered));
  }
  // Values at and past the edges of every field.
  QueryInput edge = stored(3, 0, 0, 0xffffffff);
  edge.top_k = fuzz::kSizeMax;
  edge.filter = fuzz::kSizeMax;
  edge.max_candidates = 1;
  edge.alpha = 1;
  Write(dir, "stored_edges", EncodeQueryInput(edge));
  edge = stored(200, kNodeCount, 59, 60, fuzz::kIndexOnlyFlag);
  edge.top_k = 0;
  edge.alpha = std::numeric_limits<float>::quiet_NaN();
  Write(dir, "stored_out_of_range", EncodeQueryInput(edge));
  // Nodes past the last one (the enum's byte can hold any value).
  for (uint8_t n : {uint8_t{kNodeCount}, uint8_t{255}})
    Write(dir, "stored_node_" + std::to_string(n), EncodeQueryInput(stored(0, n, 0, 0xffffffff)));
  Write(dir, "stored_empty_range", EncodeQueryInput(stored(0, 0, 40, 10)));
  // BVH queries: synthetic humans written by io::WriteBvh.
  synth::SynthOptions options;
  options.seed = 3;  // not the target's database seed: these are new captures
  options.min_seconds = options.max_seconds = 2;  // cut to kQueryFrames below
  const std::pair<uint64_t, uint8_t> queries[] = {{0, 0}, {3, static_cast<uint8_t>(Node::kLeftArmChain)},
                                                  {6, static_cast<uint8_t>(Node::kLowerBody)}};
  for (const auto& [index, node] : queries) {
    Motion m = synth::Generate(index, options).motion;
    const std::string bvh = io::WriteBvh(m, 0, std::min(m.frame_count, kQueryFrames));
    QueryInput q;
    q.node = node;
    q.bvh = bvh;
    Write(dir, "bvh_" + std::to_string(index), EncodeQueryInput(q));
    q.flags = fuzz::kIndexOnlyFlag;
    q.top_k = 3;
    Write(dir, "bvh_index_only_" + std::to_string(index), EncodeQueryInput(q));
  }
}

// data_file_fuzz: the data.mdb of small databases made through the public
// API (2 s synthetic captures): two captures with their index, the same with
// one removed (free pages, an older snapshot that differs), three without an
// index. 40-90 KB each.
void DataFileSeeds(const fs::path& dir) {
  struct Variant {
    const char* name;
    uint32_t captures;
    bool index, remove;
  };
  for (const Variant& v : {Variant{"indexed", 2, true, false}, Variant{"removed", 3, true, true},
                           Variant{"plain", 3, false, false}}) {
    const fs::path db = dir / (std::string(v.name) + ".tmp");
    std::error_code ec;
    fs::remove_all(db, ec);
    {
      std::unique_ptr<Database> d;
      OpenOptions open;
      open.create_if_missing = true;
      Require(Database::Open(db, open, &d), "seed database");
      synth::SynthOptions options;
      options.seed = 3;
      options.min_seconds = options.max_seconds = 2;
      options.chain_fraction = 0;
      for (uint32_t i = 0; i < v.captures; ++i) {
        synth::SynthSequence seq = synth::Generate(i, options);
        IngestOptions ingest;
        ingest.name = seq.name + ".bvh";
        ingest.tags = {{"content", seq.label}};
        IngestResult r;
        Require(d->Ingest(seq.motion, ingest, &r), "seed ingest");
      }
      IndexBuildReport report;
      if (v.index) Require(d->BuildIndex({}, &report), "seed index");
      if (v.remove) Require(d->Remove("2"), "seed remove");
    }
    std::ifstream in(db / "data.mdb", std::ios::binary);
    Write(dir, v.name, std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
    fs::remove_all(db, ec);
  }
}

}  // namespace

// ---- glTF (gltf_fuzz input: a .glb or .gltf file) ----

// Files as WriteGltf makes them: a 3-joint chain (a few KB, GLB and JSON) and
// a few frames of a synthetic human (its mesh makes it ~40 KB).
void GltfSeeds(const fs::path& dir) {
  Motion chain;
  chain.frame_time = 1.0 / 24;
  for (int j = 0; j < 3; ++j) {
    Joint joint;
    joint.name = j == 0 ? "Hips" : j == 1 ? "Spine" : "Head";
    joint.parent = j - 1;
    joint.offset = {0, j == 0 ? 1.0 : 0.3, 0};
    if (j == 0) joint.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    joint.channels.insert(joint.channels.end(), {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation});
    chain.skeleton.joints.push_back(joint);
  }
  chain.skeleton.joints[2].end_site = std::array<double, 3>{0, 0.2, 0};
  chain.frame_count = 4;
  for (uint32_t f = 0; f < chain.frame_count; ++f)
    for (size_t c = 0; c < chain.channel_count(); ++c) chain.values.push_back(static_cast<float>(f * 10 + c));
  io::GltfWriteOptions options;
  std::string bytes;
  Require(io::WriteGltf(chain, 0, chain.frame_count, options, &bytes), "WriteGltf");
  Write(dir, "chain.glb", bytes);
  options.binary = false;
  Require(io::WriteGltf(chain, 0, chain.frame_count, options, &bytes), "WriteGltf");
  Write(dir, "chain.gltf", bytes);
  Motion human = SyntheticMotion(3);
  options.binary = true;
  Require(io::WriteGltf(human, 0, 3, options, &bytes), "WriteGltf");
  Write(dir, "synth_3.glb", bytes);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds OUTDIR   (writes OUTDIR/<target>/...)\n");
    return 2;
  }
  const fs::path out = argv[1];
  BvhSeeds(out / "bvh_fuzz");
  AsfAmcSeeds(out / "asf_amc_fuzz");
  MappingSeeds(out / "mapping_fuzz");
  CodecSeeds(out / "frame_codec_fuzz");
  RecordSeeds(out / "record_fuzz");
  QuerySeeds(out / "query_fuzz");
  GltfSeeds(out / "gltf_fuzz");
  DataFileSeeds(out / "data_file_fuzz");
  return g_failed ? 1 : 0;
}
