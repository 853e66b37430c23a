#include "scene/exr_header.h"

#include <openexr.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

namespace rf {
namespace {
// OpenEXRCore reports a bad attribute (a string declared 2 GB long in a 535-byte file) through
// this callback and goes on reading, where OpenEXR's C++ library would allocate it: the first
// report is kept, and any report refuses the file.
void keep_first(exr_const_context_t ctx, exr_result_t, const char* msg) {
  void* user = nullptr;
  if (exr_get_user_data(ctx, &user) != EXR_ERR_SUCCESS || !user) return;
  std::string& first = *static_cast<std::string*>(user);
  if (first.empty()) first = msg ? msg : "a damaged header";
}
}  // namespace

bool is_exr_file(const std::string& path) {
  unsigned char m[4] = {0, 0, 0, 0};
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  const size_t n = std::fread(m, 1, 4, f);
  std::fclose(f);
  return n == 4 && m[0] == 0x76 && m[1] == 0x2f && m[2] == 0x31 && m[3] == 0x01;
}

namespace {

// The chunk offset tables as stored: after the headers (each a list of attributes, name\0
// type\0 int32 size, data, ended by \0; a multi-part file ends the list with an empty
// header), one table per part of chunks[part] little-endian uint64 offsets. Each must point
// past the tables and leave room for a chunk's leader within the file: OpenEXR's C++ library
// rebuilds a table that does not (below). Checked here because OpenEXRCore 3.1 finds the
// chunks of ripmapped tiled parts at the wrong table index.
bool offset_tables_sound(const std::string& path, uint64_t file_bytes, const std::vector<int32_t>& chunks) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return false;
  unsigned char magic[8];
  if (std::fread(magic, 1, 8, f.get()) != 8) return false;
  const bool multipart = (magic[5] & 0x10) != 0;  // version flags, bit 12
  auto read_name = [&](std::string& out) {
    out.clear();
    for (int c; (c = std::fgetc(f.get())) != 0;) {
      if (c == EOF || out.size() > 255) return false;
      out += static_cast<char>(c);
    }
    return true;
  };
  std::string name, type;
  for (size_t part = 0;; ++part) {
    bool empty = true;
    for (;;) {
      if (!read_name(name)) return false;
      if (name.empty()) break;
      empty = false;
      unsigned char size[4];
      if (!read_name(type) || std::fread(size, 1, 4, f.get()) != 4) return false;
      const uint32_t n = size[0] | size[1] << 8 | size[2] << 16 | static_cast<uint32_t>(size[3]) << 24;
      if (n > file_bytes || std::fseek(f.get(), static_cast<long>(n), SEEK_CUR) != 0) return false;
    }
    if (!multipart || empty) break;
    if (part > chunks.size()) return false;
  }
  const long tables = std::ftell(f.get());
  uint64_t entries = 0;
  for (int32_t c : chunks) entries += static_cast<uint64_t>(c);
  const uint64_t first_chunk = static_cast<uint64_t>(tables) + 8 * entries;
  for (uint64_t i = 0; i < entries; ++i) {
    unsigned char b[8];
    if (std::fread(b, 1, 8, f.get()) != 8) return false;
    uint64_t offset = 0;
    for (int k = 7; k >= 0; --k) offset = offset << 8 | b[k];
    if (offset < first_chunk || offset > file_bytes || file_bytes - offset < 8) return false;
  }
  return true;
}

// Every chunk of the part found where its offset table says, of a size the file can hold.
// OpenEXR's C++ library, given a damaged table, rebuilds it by scanning the file with buffers
// sized by what it finds (a 303-byte file cost 1.8 GB and 3 s: fuzz_image's fifth finding).
std::string chunk_table_problem(exr_context_t ctx, int part, const exr_attr_box2i_t& dw, uint64_t file_bytes) {
  const std::string damaged = "has a damaged chunk table (a truncated or corrupt file)";
  int32_t chunks = 0;
  // the table holds 8 bytes per chunk
  if (exr_get_chunk_count(ctx, part, &chunks) != EXR_ERR_SUCCESS || chunks < 1 ||
      static_cast<uint64_t>(chunks) * 8 > file_bytes)
    return damaged;
  auto sound = [&](exr_result_t r, const exr_chunk_info_t& ci) {
    return r == EXR_ERR_SUCCESS && ci.packed_size <= file_bytes && ci.data_offset <= file_bytes - ci.packed_size;
  };
  exr_storage_t storage;
  if (exr_get_storage(ctx, part, &storage) != EXR_ERR_SUCCESS) return damaged;
  if (storage == EXR_STORAGE_SCANLINE || storage == EXR_STORAGE_DEEP_SCANLINE) {
    int32_t lines = 0;
    if (exr_get_scanlines_per_chunk(ctx, part, &lines) != EXR_ERR_SUCCESS || lines < 1) return damaged;
    for (int64_t y = dw.min.y; y <= dw.max.y; y += lines) {
      exr_chunk_info_t ci{};
      if (!sound(exr_read_scanline_chunk_info(ctx, part, static_cast<int>(y), &ci), ci)) return damaged;
    }
    return "";
  }
  int32_t levels_x = 0, levels_y = 0;
  uint32_t tile_w = 0, tile_h = 0;
  exr_tile_level_mode_t mode;
  exr_tile_round_mode_t round;
  if (exr_get_tile_levels(ctx, part, &levels_x, &levels_y) != EXR_ERR_SUCCESS ||
      exr_get_tile_descriptor(ctx, part, &tile_w, &tile_h, &mode, &round) != EXR_ERR_SUCCESS)
    return damaged;
  for (int ly = 0; ly < levels_y; ++ly)
    for (int lx = 0; lx < levels_x; ++lx) {
      if (mode == EXR_TILE_RIPMAP_LEVELS) return "";  // offset_tables_sound checks their table
      if (lx != ly) continue;
      int32_t w = 0, h = 0, tw = 0, th = 0;
      if (exr_get_level_sizes(ctx, part, lx, ly, &w, &h) != EXR_ERR_SUCCESS ||
          exr_get_tile_sizes(ctx, part, lx, ly, &tw, &th) != EXR_ERR_SUCCESS || tw < 1 || th < 1)
        return damaged;
      for (int ty = 0; ty < (h + th - 1) / th; ++ty)
        for (int tx = 0; tx < (w + tw - 1) / tw; ++tx) {
          exr_chunk_info_t ci{};
          if (!sound(exr_read_tile_chunk_info(ctx, part, tx, ty, lx, ly, &ci), ci)) return damaged;
        }
    }
  return "";
}

}  // namespace

std::string exr_header_problem(const std::string& path, uint64_t file_bytes, const ExrLimits& limits) {
  std::string reported;
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = &keep_first;
  init.user_data = &reported;
  exr_context_t ctx = nullptr;
  if (exr_start_read(&ctx, path.c_str(), &init) != EXR_ERR_SUCCESS) {
    if (ctx) exr_finish(&ctx);
    return "not a readable OpenEXR file";
  }
  std::string problem;
  if (!reported.empty()) {
    // the message names the file first ("PATH: (CODE) text"): keep the text
    const size_t at = reported.find(") ");
    problem = "a damaged OpenEXR header (" + (at == std::string::npos ? reported : reported.substr(at + 2)) + ")";
  }
  int parts = 0;
  if (problem.empty() && (exr_get_count(ctx, &parts) != EXR_ERR_SUCCESS || parts < 1)) problem = "has no image parts";
  const int64_t max_texels = limits.max_texels > 0 ? limits.max_texels : limits.max_side * limits.max_side;
  double declared = 0;
  for (int p = 0; p < parts && problem.empty(); ++p) {
    exr_attr_box2i_t dw;
    const exr_attr_chlist_t* ch = nullptr;
    if (exr_get_data_window(ctx, p, &dw) != EXR_ERR_SUCCESS || exr_get_channels(ctx, p, &ch) != EXR_ERR_SUCCESS ||
        !ch) {
      problem = "has a part without a data window or channels";
      break;
    }
    const int64_t w = static_cast<int64_t>(dw.max.x) - dw.min.x + 1, h = static_cast<int64_t>(dw.max.y) - dw.min.y + 1;
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    if (w < 1 || h < 1)
      problem = "has an empty data window (" + size + ")";
    else if (w > limits.max_side || h > limits.max_side || w * h > max_texels)
      problem = "declares " + size + " pixels, more than rayfilm reads";
    if (problem.empty()) problem = chunk_table_problem(ctx, p, dw, file_bytes);
    for (int c = 0; c < ch->num_channels && problem.empty(); ++c)
      declared +=
          static_cast<double>(w) * static_cast<double>(h) * (ch->entries[c].pixel_type == EXR_PIXEL_HALF ? 2 : 4);
    if (problem.empty() && limits.max_compression > 0 && declared > static_cast<double>(limits.always_allowed) &&
        declared > limits.max_compression * static_cast<double>(file_bytes))
      problem = "declares " + size + " pixels, more than its " + std::to_string(file_bytes) +
                " bytes can hold (a corrupt or hostile file)";
  }
  std::vector<int32_t> chunks(static_cast<size_t>(std::max(parts, 0)));
  for (int p = 0; p < parts && problem.empty(); ++p)
    if (exr_get_chunk_count(ctx, p, &chunks[static_cast<size_t>(p)]) != EXR_ERR_SUCCESS)
      problem = "has a damaged chunk table (a truncated or corrupt file)";
  exr_finish(&ctx);
  if (problem.empty() && !offset_tables_sound(path, file_bytes, chunks))
    problem = "has a damaged chunk table (a truncated or corrupt file)";
  return problem;
}

void require_sound_exr(const std::string& path) {
  std::error_code ec;
  const uint64_t bytes = std::filesystem::file_size(path, ec);
  const std::string problem = ec ? "cannot be read" : exr_header_problem(path, bytes, ExrLimits{});
  if (!problem.empty()) throw std::invalid_argument(path + ": " + problem);
}

}  // namespace rf
