// disk_film.h: a film larger than the memory rayfilm may use (docs/film.md, "Out of core").
//
// The image is cut into bands of rows. A record is checked as the in-memory film checks it
// (film/scatter.h) and appended to its band's buffer in RAM; a full buffer is appended to the
// band's file on disk. Nothing is summed while rendering: a band's pixels are summed when
// the band is read out (by the image writers, top to bottom), from its file and its buffer,
// in the order the records came, so the sums are bitwise those of a MemoryFilm given the
// same records. When the records on disk reach the disk budget, the band with most of them
// is folded: summed once and stored as float32 RGB sums, its records dropped.
//
// The band files are unlinked as soon as they are made: an interrupted render leaves nothing
// on disk. A failed write (a full disk) throws std::runtime_error naming the directory.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "film/film.h"

namespace rf {

class DiskFilm final : public Film {
 public:
  struct Layout {
    int band_rows = 0, bands = 0;
    size_t buffer_records = 0;  // per band
    uint64_t memory_bytes = 0;  // the buffers and one band's sums
  };
  // The layout for a width x height film in `memory` bytes; band_rows = 0 where even one row
  // of sums and the smallest buffers do not fit.
  static Layout layout_for(int width, int height, uint64_t memory);

  // dir: where the band files go; memory: what the buffers and one band's sums may take;
  // disk: what the band files may take (records and folded sums together).
  DiskFilm(int width, int height, const std::string& dir, uint64_t memory, uint64_t disk);
  ~DiskFilm() override;

  ContributeStats contribute(const float4* records, size_t count) override;
  void add_image(const float* rgba) override;  // not for an out-of-core film: throws
  void read_rows(int y0, int y1, float4* out) const override;
  size_t memory_bytes() const override { return m_layout.memory_bytes; }
  std::string storage() const override;

  const Layout& layout() const { return m_layout; }
  uint64_t disk_bytes() const { return m_disk_used; }
  uint64_t peak_disk_bytes() const { return m_disk_peak; }
  int folds() const { return m_folds; }

 private:
  struct Band {
    int fd = -1;              // the band's records (appended) and, after a fold, its sums
    uint64_t record_bytes = 0;
    bool has_sums = false;    // sums stored at offset 0, records after them
    std::vector<float4> buffer;
    size_t used = 0;
  };
  void spill(int b);
  void fold(int b);
  // Sums of band b (zeros, its stored sums, its records on disk, then its buffer).
  void sum_band(int b, std::vector<float4>& sums) const;
  uint64_t sums_bytes(int b) const;
  int band_rows(int b) const;
  [[noreturn]] void io_failed(const char* what) const;

  std::string m_dir;
  uint64_t m_disk_budget;
  Layout m_layout;
  std::vector<Band> m_bands;
  uint64_t m_disk_used = 0, m_disk_peak = 0;
  int m_folds = 0;
  // the band last read out (image writers ask for rows in order)
  mutable int m_cached_band = -1;
  mutable std::vector<float4> m_cache;
};

}  // namespace rf
