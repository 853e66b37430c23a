#include "film/exr_header.h"

#include <openexr.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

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
    for (int c = 0; c < ch->num_channels && problem.empty(); ++c)
      declared +=
          static_cast<double>(w) * static_cast<double>(h) * (ch->entries[c].pixel_type == EXR_PIXEL_HALF ? 2 : 4);
    if (problem.empty() && limits.max_compression > 0 && declared > static_cast<double>(limits.always_allowed) &&
        declared > limits.max_compression * static_cast<double>(file_bytes))
      problem = "declares " + size + " pixels, more than its " + std::to_string(file_bytes) +
                " bytes can hold (a corrupt or hostile file)";
  }
  exr_finish(&ctx);
  return problem;
}

void require_sound_exr(const std::string& path) {
  std::error_code ec;
  const uint64_t bytes = std::filesystem::file_size(path, ec);
  const std::string problem = ec ? "cannot be read" : exr_header_problem(path, bytes, ExrLimits{});
  if (!problem.empty()) throw std::invalid_argument(path + ": " + problem);
}

}  // namespace rf
