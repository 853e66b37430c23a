// film.h: where the records end up (docs/design.md section 4). A film stores unnormalized sums of
// record colors per pixel and, for the whole image, the number of paths each estimator has
// traced; pixel value = sum * W * H / N, computed once at output. Films merge by addition.
//
// Two stores behind one interface: MemoryFilm, the image in host RAM (float32 RGB padded to
// 16 bytes), and DiskFilm (disk_film.h), for images larger than the memory rayfilm may use:
// records binned by bands of rows in RAM and on disk, each band summed when it is read out.
// film/placement.h chooses between them.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "film/scatter.h"
#include "shared/rf_record.h"

namespace rf {

class WorkQueue;

enum class Estimator { Camera = 0, Light = 1 };

class Film {
 public:
  virtual ~Film() = default;
  Film(const Film&) = delete;
  Film& operator=(const Film&) = delete;

  int width() const { return m_width; }
  int height() const { return m_height; }

  // Scatter-adds a record list (docs/design.md M6, film/scatter.h for the rules and the counts).
  virtual ContributeStats contribute(const float4* records, size_t count) = 0;
  // Adds a dense image of W*H float4 sums (the device-film baseline's read-back).
  virtual void add_image(const float* rgba) = 0;
  // Adds the sums of rows [y0, y1), row-major W * (y1 - y0) float4 (.w ignored): a merged or
  // reduced film. By default as one record per non-zero pixel (exact: 0 + s = s).
  virtual void add_rows(int y0, int y1, const float4* sums);
  // The sums of rows [y0, y1), row-major, into out (W * (y1 - y0) float4). A film on disk
  // reads fastest when rows are asked for in increasing order, as the image writers do.
  virtual void read_rows(int y0, int y1, float4* out) const = 0;
  // Host memory the film holds, and a few words on how it is stored (for the summary).
  virtual size_t memory_bytes() const = 0;
  virtual std::string storage() const = 0;

  void add_paths(Estimator e, uint64_t n) { m_paths[static_cast<int>(e)] += n; }
  uint64_t paths(Estimator e) const { return m_paths[static_cast<int>(e)]; }
  // Both counts in place, in Estimator order: what a view that shares them (the Python
  // package's Film.paths) points at.
  uint64_t* path_counts() { return m_paths; }
  // The scale that turns sums into radiance (camera and light estimators share one film,
  // so IBPT, which traces equal counts, uses one factor; see docs/design.md section 4).
  double scale() const;

 protected:
  Film(int width, int height);
  int m_width, m_height;
  uint64_t m_paths[2] = {0, 0};
};

// The image in host memory, as one anonymous mapping (zero-filled lazily: a large film costs
// only the pages that are touched).
class MemoryFilm final : public Film {
 public:
  // huge_pages: back the image with 2 MB pages where the kernel allows (docs/design.md M9).
  // threads: the contribution's threads, each owning interleaved blocks of rows (scatter.h).
  MemoryFilm(int width, int height, bool huge_pages = true, int threads = 1);
  ~MemoryFilm() override;

  ContributeStats contribute(const float4* records, size_t count) override;
  void add_image(const float* rgba) override;
  void add_rows(int y0, int y1, const float4* sums) override;
  void read_rows(int y0, int y1, float4* out) const override;
  size_t memory_bytes() const override { return m_bytes; }
  std::string storage() const override;

  size_t bytes() const { return m_bytes; }
  int threads() const { return m_threads; }
  // Bytes of the film resident now, and of those the bytes in 2 MB pages (from
  // /proc/self/smaps; zeros where it cannot tell).
  struct Residency {
    size_t resident = 0, huge = 0;
  };
  Residency residency() const;
  void merge(const MemoryFilm& other);

  const float4& sum(int x, int y) const { return m_pixels[static_cast<size_t>(y) * m_width + x]; }
  // Normalized radiance of a pixel (box filter): sum * W * H / N.
  float3 value(int x, int y) const;
  PixelSums pixel_sums() const { return {m_pixels, static_cast<uint32_t>(m_width), static_cast<uint32_t>(m_height)}; }

 private:
  size_t m_bytes;
  float4* m_pixels;
  bool m_huge_pages;
  int m_threads;
  std::unique_ptr<WorkQueue> m_queue;
};

}  // namespace rf
