// reference.h: the reference images the tests compare rayfilm against (Mitsuba 3's renders of
// the scenes in tests/scenes, made by scripts/render_mitsuba_refs.py), and their variances.
#pragma once
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <string>
#include <vector>

namespace rf::test {

struct Reference {
  int w = 0, h = 0;
  std::vector<float> rgb;  // row-major RGB
};

inline Reference read_exr(const std::string& path) {
  Imf::InputFile in(path.c_str());
  auto dw = in.header().dataWindow();
  Reference r;
  r.w = dw.max.x - dw.min.x + 1;
  r.h = dw.max.y - dw.min.y + 1;
  r.rgb.resize(static_cast<size_t>(r.w) * r.h * 3);
  Imf::FrameBuffer fb;
  for (int c = 0; c < 3; ++c)
    fb.insert(std::string(1, "RGB"[c]), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(r.rgb.data() + c),
                                                   3 * sizeof(float), 3 * sizeof(float) * r.w));
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  return r;
}

// NAME.var.exr beside a reference: one channel Y, per pixel the variance of the reference's
// channel mean (scripts/render_mitsuba_refs.py). Empty when the file has no such channel.
inline std::vector<float> read_variance_exr(const std::string& path, int w, int h) {
  Imf::InputFile in(path.c_str());
  auto dw = in.header().dataWindow();
  if (dw.max.x - dw.min.x + 1 != w || dw.max.y - dw.min.y + 1 != h || !in.header().channels().findChannel("Y"))
    return {};
  std::vector<float> v(static_cast<size_t>(w) * h);
  Imf::FrameBuffer fb;
  fb.insert("Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), sizeof(float), sizeof(float) * w));
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  return v;
}

}  // namespace rf::test
