#include "engine/store/data_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>

namespace motiondb::store {

using lmdb::MetaPage;

Status Damaged(std::string_view file, std::string_view what) {
  return Status::Corruption(std::string(kDamagedPrefix) + std::string(file) + ": " + std::string(what));
}

Status AsDamage(const Status& s, std::string_view file) {
  if (!s.IsCorruption() || s.message().starts_with(kDamagedPrefix)) return s;
  return Damaged(file, s.message());
}

// ---- DataFile ----

Status DataFile::Open(const std::string& path, std::unique_ptr<DataFile>* out) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    if (e == ENOENT) return Status::NotFound(path + ": no such file");
    return Status::IOError(path + ": cannot open: " + std::strerror(e));
  }
  struct stat st;
  if (fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return Status::IOError(path + ": cannot stat: " + std::strerror(e));
  }
  std::unique_ptr<DataFile> f(new DataFile());
  f->path_ = path;
  f->size_ = static_cast<uint64_t>(st.st_size);
  if (f->size_ > 0) {
    void* map = mmap(nullptr, f->size_, PROT_READ, MAP_SHARED, fd, 0);
    if (map == MAP_FAILED) {
      const int e = errno;
      ::close(fd);
      return Status::IOError(path + ": cannot map: " + std::strerror(e));
    }
    f->data_ = static_cast<const uint8_t*>(map);
  }
  ::close(fd);
  *out = std::move(f);
  return Status::OK();
}

DataFile::~DataFile() {
  if (data_) munmap(const_cast<uint8_t*>(data_), size_);
}

DataFile::Meta DataFile::meta(int index) const {
  Meta m;
  uint64_t offset = 0;
  if (index == 1) {
    // LMDB finds page 1 at the page size page 0 gives; if page 0 is damaged,
    // the first power of two that holds a meta page numbered 1.
    const uint32_t ps0 = lmdb::ReadMetaPage(bytes()).page_size();
    offset = ps0 >= lmdb::kMinPageSize && ps0 <= lmdb::kMaxPageSize && std::has_single_bit(ps0) ? ps0 : 0;
    for (uint32_t ps = lmdb::kMinPageSize; offset == 0 && ps <= lmdb::kMaxPageSize; ps *= 2)
      if (ps < size_ && lmdb::ReadMetaPage(bytes().subspan(ps)).pgno == 1 &&
          lmdb::ReadMetaPage(bytes().subspan(ps)).magic == lmdb::kMagic)
        offset = ps;
    if (offset == 0) offset = 4096;  // the page size of every Linux LMDB file written here
  }
  const uint64_t needed = lmdb::kPageHeaderSize + lmdb::kMetaSize;
  if (size_ < offset + needed) {
    m.problem = "the file (" + std::to_string(size_) + " bytes) ends before it";
    return m;
  }
  m.page = lmdb::ReadMetaPage(bytes().subspan(offset));
  m.problem = lmdb::MetaProblem(m.page, index);
  if (!m.problem) {
    const uint64_t want = (m.page.last_page + 1) * m.page.page_size();
    if (size_ < want) m.truncated = true;
    if (size_ < want)
      m.problem = "names " + std::to_string(m.page.last_page + 1) + " pages (" + std::to_string(want) +
                  " bytes) but the file holds " + std::to_string(size_) + " bytes: it is truncated";
  }
  return m;
}

std::optional<MetaPage> DataFile::NewestMeta() const {
  const Meta a = meta(0), b = meta(1);
  if (!a.problem && (b.problem || a.page.txnid >= b.page.txnid)) return a.page;
  if (!b.problem) return b.page;
  return std::nullopt;
}

// ---- checks ----

Status CheckAtOpen(const std::string& data_path) {
  std::unique_ptr<DataFile> file;
  MOTIONDB_RETURN_IF_ERROR(DataFile::Open(data_path, &file));
  if (file->bytes().empty())
    return Damaged(data_path, "the file is empty (0 bytes): a database starts with two meta pages");
  const DataFile::Meta m[2] = {file->meta(0), file->meta(1)};
  // LMDB reads both meta pages and needs each to be one (flags, magic,
  // version, page size); it then uses the one with the greater txnid. The
  // other may hold the trees of a write whose meta write failed (LMDB then
  // writes the old txnid back over them, so that that page is never used):
  // only the newer one's trees and pages must be sound.
  std::optional<std::string> basic[2] = {lmdb::MetaPageProblem(m[0].page, 0), lmdb::MetaPageProblem(m[1].page, 1)};
  for (int i = 0; i < 2; ++i)
    if (m[i].problem && m[i].problem->find("ends before it") != std::string::npos) basic[i] = m[i].problem;
  if (basic[0] && basic[1])
    return Damaged(data_path, "neither meta page is usable (meta page 0 " + *basic[0] + "; meta page 1 " + *basic[1] +
                                  ")");
  for (int i = 0; i < 2; ++i)
    if (basic[i])
      return Damaged(data_path, "meta page " + std::to_string(i) + " " + *basic[i] + " (meta page " +
                                    std::to_string(1 - i) + " is intact: `motiondb recover` salvages from it)");
  if (m[0].page.page_size() != m[1].page.page_size())
    return Damaged(data_path, "the meta pages disagree on the page size (" + std::to_string(m[0].page.page_size()) +
                                  " and " + std::to_string(m[1].page.page_size()) + ")");
  const int n = m[1].page.txnid > m[0].page.txnid ? 1 : 0;
  const DataFile::Meta& newest = m[n];
  if (newest.truncated)
    return Damaged(data_path, "the file is truncated: it holds " + std::to_string(file->bytes().size()) +
                                  " bytes, its pages reach to " +
                                  std::to_string((newest.page.last_page + 1) * newest.page.page_size()) + " (page " +
                                  std::to_string(newest.page.last_page) + ")");
  if (newest.problem)
    return Damaged(data_path, "meta page " + std::to_string(n) + " " + *newest.problem + " (meta page " +
                                  std::to_string(1 - n) + " may be intact: `motiondb recover` salvages from it)");
  PageWalkOptions directory;
  directory.tables = false;
  PageWalkReport report;
  WalkPages(file->bytes(), newest.page, directory, &report);
  if (!report.ok())
    return Damaged(data_path, report.problems.front() +
                                  (report.problem_count > 1
                                       ? " (and " + std::to_string(report.problem_count - 1) + " more problems)"
                                       : std::string()));
  return Status::OK();
}

Status WalkSnapshot(const std::string& data_path, uint64_t txnid, const PageWalkOptions& options,
                    PageWalkReport* report, bool* found) {
  *found = false;
  std::unique_ptr<DataFile> file;
  MOTIONDB_RETURN_IF_ERROR(DataFile::Open(data_path, &file));
  for (int i = 0; i < 2; ++i) {
    const DataFile::Meta m = file->meta(i);
    if (m.problem || m.page.txnid != txnid) continue;
    *found = true;
    // The walk reads every page once: those read are unmapped as it goes
    // (they stay in the page cache), so a writable open of a 2.9 GB file
    // does not make the process's resident set 2.9 GB.
    PageWalkOptions walk = options;
    const auto bytes = file->bytes();
    walk.release = [&] {
      if (options.release) options.release();
      (void)madvise(const_cast<uint8_t*>(bytes.data()), bytes.size(), MADV_DONTNEED);
    };
    WalkPages(bytes, m.page, walk, report);
    return Status::OK();
  }
  return Status::OK();
}

}  // namespace motiondb::store
