// multi_device.h: one render on several devices at once (--device all, --device 0,cpu). The
// devices take batches from one queue of the render's sample indices (index_source.h), each as
// fast as it goes, and their records go into one host film; the image is the single-device
// image up to the order of the float additions (docs/distributed.md gives the bound).
#pragma once
#include <vector>

#include "device/backend.h"
#include "film/film.h"
#include "render/render.h"
#include "scene/scene.h"

namespace rf {

// A device and the scene compiled for it (with or without rayfilm's BVH: compile_scene).
struct DeviceJob {
  Backend* device = nullptr;
  const CompiledScene* scene = nullptr;
};

// Renders s.samples samples of an index integrator ([s.first_index, + s.samples)) on every
// device of `jobs` into `film`. The stats are the totals, with each device's part in .shares.
// A device that fails stops the others at their next batch; its DeviceError (naming the device
// and what it was doing) is thrown once all have stopped, and the film must not be used.
// Checkpoints and Markov chains are not for several devices (std::invalid_argument).
RenderStats render_devices(const std::vector<DeviceJob>& jobs, const RfCamera& camera, const RenderSettings& s,
                           Film& film);

}  // namespace rf
