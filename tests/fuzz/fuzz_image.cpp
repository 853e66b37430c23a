// Fuzz target: the texture and environment image readers (EXR, PNG, JPEG, HDR, PFM, TGA, BMP
// through OpenImageIO, and rayfilm's checks around it), the format chosen by the input's first
// byte. The decoder is linked into this program (image_io.cpp uses a linked-in decoder before
// it looks for the module), so that its code is instrumented.
#include <exception>
#include <string>

#include "fuzz_common.h"
#include "scene/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const names[] = {"i.exr", "i.png", "i.jpg", "i.hdr", "i.pfm", "i.tga", "i.bmp"};
  const std::string path = rf_fuzz::write_file(names[data[0] % 7], data + 1, size - 1);
  try {
    rf::Image img = rf::read_image(path, "fuzz.xml:1", (data[0] & 0x80) != 0);
    (void)img;
  } catch (const std::exception&) {
  }
  return 0;
}
