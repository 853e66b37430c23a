// summary.h: the final report of a render (throughput, time split, memory).
#pragma once
#include <cstdio>
#include <string>

#include "render/render.h"

namespace rf {

void print_summary(FILE* out, const DeviceDesc& device, const RenderSettings& s, const RenderStats& st, int width,
                   int height);

}  // namespace rf
