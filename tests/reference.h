// reference.h: the reference images the tests compare rayfilm against (Mitsuba 3's renders of
// the scenes in tests/scenes, made by scripts/render_mitsuba_refs.py).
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

}  // namespace rf::test
