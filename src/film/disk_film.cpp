#include "film/disk_film.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "film/placement.h"

namespace rf {
namespace {

constexpr uint64_t kMaxBandBytes = uint64_t{1} << 30;  // one band's sums at read-out
constexpr uint64_t kMinBufferBytes = 4096;
constexpr uint64_t kMaxBufferBytes = uint64_t{32} << 20;
constexpr int kMaxBands = 1024;
constexpr size_t kReadChunkRecords = size_t{1} << 19;  // 8 MiB of records read at a time

// An anonymous file in `dir`: O_TMPFILE where the file system has it, else a named file
// unlinked at once. Either way nothing is left when the process ends, however it ends.
int anonymous_file(const std::string& dir) {
#ifdef O_TMPFILE
  int fd = open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) return fd;
#endif
  std::string path = dir + "/.rayfilm-band-XXXXXX";
  std::vector<char> name(path.begin(), path.end());
  name.push_back('\0');
  int fd2 = mkstemp(name.data());
  if (fd2 >= 0) unlink(name.data());
  return fd2;
}

bool write_all(int fd, const void* data, size_t n, uint64_t offset) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    ssize_t w = pwrite(fd, p, n, static_cast<off_t>(offset));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = ENOSPC;
      return false;
    }
    p += w, n -= static_cast<size_t>(w), offset += static_cast<uint64_t>(w);
  }
  return true;
}

bool read_all(int fd, void* data, size_t n, uint64_t offset) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    ssize_t r = pread(fd, p, n, static_cast<off_t>(offset));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      if (r == 0) errno = EIO;  // shorter than written
      return false;
    }
    p += r, n -= static_cast<size_t>(r), offset += static_cast<uint64_t>(r);
  }
  return true;
}

// Adds checked records (all inside rows [row0, row0 + rows) of a width-wide image) into
// the band's sums, in order; the pixels are prefetched a group ahead, as in scatter.cpp.
void add_to_band(float4* sums, uint32_t width, uint32_t row0, const float4* recs, size_t n) {
  constexpr size_t kGroup = 32;
  size_t at[kGroup];
  for (size_t i = 0; i < n; i += kGroup) {
    const size_t g = std::min(kGroup, n - i);
    for (size_t j = 0; j < g; ++j) {
      const uint32_t bits = record_bits(recs[i + j]);
      at[j] = static_cast<size_t>(record_pixel_y(bits) - row0) * width + record_pixel_x(bits);
      __builtin_prefetch(sums + at[j], 1, 3);
    }
    for (size_t j = 0; j < g; ++j) {
      float4& px = sums[at[j]];
      px.x += recs[i + j].x;
      px.y += recs[i + j].y;
      px.z += recs[i + j].z;
    }
  }
}

}  // namespace

DiskFilm::Layout DiskFilm::layout_for(int width, int height, uint64_t memory) {
  Layout l;
  const uint64_t row_bytes = static_cast<uint64_t>(width) * sizeof(float4);
  // A quarter of the memory for the band being summed, the rest for the buffers.
  uint64_t band_bytes = std::min<uint64_t>(kMaxBandBytes, memory / 4);
  int rows = static_cast<int>(std::min<uint64_t>(static_cast<uint64_t>(height), std::max<uint64_t>(1, band_bytes / row_bytes)));
  rows = std::max(rows, (height + kMaxBands - 1) / kMaxBands);
  const int bands = (height + rows - 1) / rows;
  band_bytes = static_cast<uint64_t>(rows) * row_bytes;
  if (band_bytes + bands * kMinBufferBytes > memory) return l;  // does not fit
  const uint64_t buffer = std::clamp<uint64_t>((memory - band_bytes) / static_cast<uint64_t>(bands), kMinBufferBytes,
                                               kMaxBufferBytes);
  l.band_rows = rows;
  l.bands = bands;
  l.buffer_records = buffer / sizeof(float4);
  l.memory_bytes = band_bytes + static_cast<uint64_t>(bands) * l.buffer_records * sizeof(float4);
  return l;
}

DiskFilm::DiskFilm(int width, int height, const std::string& dir, uint64_t memory, uint64_t disk)
    : Film(width, height), m_dir(dir), m_disk_budget(disk), m_layout(layout_for(width, height, memory)) {
  if (m_layout.band_rows == 0)
    throw std::invalid_argument("an out-of-core " + std::to_string(width) + "x" + std::to_string(height) + " film needs " +
                                format_bytes(static_cast<uint64_t>(width) * sizeof(float4) + kMinBufferBytes) +
                                " of memory at least; it may use " + format_bytes(memory));
  m_bands.resize(static_cast<size_t>(m_layout.bands));
  for (Band& b : m_bands) {
    b.fd = anonymous_file(dir);
    if (b.fd < 0) io_failed("creating a band file");
    b.buffer.resize(m_layout.buffer_records);
  }
}

DiskFilm::~DiskFilm() {
  for (Band& b : m_bands)
    if (b.fd >= 0) close(b.fd);
}

void DiskFilm::io_failed(const char* what) const {
  throw std::runtime_error("out-of-core film in " + m_dir + ": " + what + " failed: " + std::strerror(errno));
}

int DiskFilm::band_rows(int b) const { return std::min(m_layout.band_rows, m_height - b * m_layout.band_rows); }

uint64_t DiskFilm::sums_bytes(int b) const { return static_cast<uint64_t>(band_rows(b)) * m_width * 3 * sizeof(float); }

ContributeStats DiskFilm::contribute(const float4* records, size_t count) {
  ContributeStats st;
  const uint32_t w = static_cast<uint32_t>(m_width), h = static_cast<uint32_t>(m_height);
  const uint32_t rows = static_cast<uint32_t>(m_layout.band_rows);
  for (size_t i = 0; i < count; ++i) {
    const float4 r = records[i];
    const RecordClass c = classify_record(r, w, h);  // the rules of every film (film/scatter.h)
    if (c != RecordClass::Add) {
      count_skipped(st, c);
      continue;
    }
    const uint32_t y = record_pixel_y(record_bits(r));
    const int b = static_cast<int>(y / rows);
    Band& band = m_bands[static_cast<size_t>(b)];
    band.buffer[band.used++] = r;
    if (band.used == band.buffer.size()) spill(b);
    ++st.added;
  }
  m_cached_band = -1;  // new records: a cached band is stale
  return st;
}

void DiskFilm::spill(int b) {
  Band& band = m_bands[static_cast<size_t>(b)];
  const uint64_t bytes = band.used * sizeof(float4);
  // Over the budget, fold the band with the most records on disk, until this buffer fits.
  // (The budget is what the disk was seen to hold; a write the disk refuses still fails.)
  while (m_disk_used + bytes > m_disk_budget) {
    int most = -1;
    for (int k = 0; k < m_layout.bands; ++k)
      if (m_bands[static_cast<size_t>(k)].record_bytes > 0 &&
          (most < 0 || m_bands[static_cast<size_t>(k)].record_bytes > m_bands[static_cast<size_t>(most)].record_bytes))
        most = k;
    if (most < 0 || most == b) {  // this band's buffer goes into its own sums
      fold(b);
      return;
    }
    fold(most);
  }
  const uint64_t offset = (band.has_sums ? sums_bytes(b) : 0) + band.record_bytes;
  if (!write_all(band.fd, band.buffer.data(), bytes, offset)) io_failed("writing records");
  band.record_bytes += bytes;
  band.used = 0;
  m_disk_used += bytes;
  m_disk_peak = std::max(m_disk_peak, m_disk_used);
}

void DiskFilm::fold(int b) {
  Band& band = m_bands[static_cast<size_t>(b)];
  std::vector<float4>& sums = m_cache;
  sum_band(b, sums);
  m_cached_band = -1;
  const size_t n = sums.size();
  std::vector<float> rgb(3 * n);
  for (size_t i = 0; i < n; ++i) rgb[3 * i] = sums[i].x, rgb[3 * i + 1] = sums[i].y, rgb[3 * i + 2] = sums[i].z;
  const uint64_t before = (band.has_sums ? sums_bytes(b) : 0) + band.record_bytes;
  if (!write_all(band.fd, rgb.data(), rgb.size() * sizeof(float), 0)) io_failed("writing folded sums");
  if (ftruncate(band.fd, static_cast<off_t>(sums_bytes(b))) != 0) io_failed("truncating a band file");
  band.has_sums = true;
  band.record_bytes = 0;
  band.used = 0;
  m_disk_used = m_disk_used - before + sums_bytes(b);
  m_disk_peak = std::max(m_disk_peak, m_disk_used);
  ++m_folds;
}

void DiskFilm::sum_band(int b, std::vector<float4>& sums) const {
  const Band& band = m_bands[static_cast<size_t>(b)];
  const size_t n = static_cast<size_t>(band_rows(b)) * m_width;
  sums.assign(n, make_float4(0.0f, 0.0f, 0.0f, 0.0f));
  const uint32_t row0 = static_cast<uint32_t>(b * m_layout.band_rows);
  if (band.has_sums) {
    std::vector<float> rgb(3 * n);
    if (!read_all(band.fd, rgb.data(), rgb.size() * sizeof(float), 0)) io_failed("reading folded sums");
    for (size_t i = 0; i < n; ++i) sums[i] = make_float4(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2], 0.0f);
  }
  const uint64_t base = band.has_sums ? sums_bytes(b) : 0;
  std::vector<float4> chunk;
  for (uint64_t done = 0; done < band.record_bytes;) {
    const size_t k = static_cast<size_t>(std::min<uint64_t>(kReadChunkRecords, (band.record_bytes - done) / sizeof(float4)));
    chunk.resize(k);
    if (!read_all(band.fd, chunk.data(), k * sizeof(float4), base + done)) io_failed("reading records");
    add_to_band(sums.data(), static_cast<uint32_t>(m_width), row0, chunk.data(), k);
    done += k * sizeof(float4);
  }
  add_to_band(sums.data(), static_cast<uint32_t>(m_width), row0, band.buffer.data(), band.used);
}

void DiskFilm::read_rows(int y0, int y1, float4* out) const {
  for (int y = y0; y < y1;) {
    const int b = y / m_layout.band_rows;
    if (m_cached_band != b) {
      sum_band(b, m_cache);
      m_cached_band = b;
    }
    const int r0 = b * m_layout.band_rows, r1 = std::min(y1, r0 + band_rows(b));
    std::memcpy(out + static_cast<size_t>(y - y0) * m_width, m_cache.data() + static_cast<size_t>(y - r0) * m_width,
                static_cast<size_t>(r1 - y) * m_width * sizeof(float4));
    y = r1;
  }
}

void DiskFilm::add_image(const float*) {
  throw std::logic_error("an out-of-core film cannot add a dense image (--film device keeps the image in memory)");
}

std::string DiskFilm::storage() const {
  return "out of core in " + m_dir + ": " + std::to_string(m_layout.bands) + " bands of " +
         std::to_string(m_layout.band_rows) + " rows, " + format_bytes(m_layout.memory_bytes) + " in memory, " +
         format_bytes(m_disk_peak) + " on disk at most, " + std::to_string(m_folds) + " bands folded";
}

}  // namespace rf
