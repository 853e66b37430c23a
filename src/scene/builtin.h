// builtin.h: the scenes compiled into rayfilm.
#pragma once
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rf {

std::vector<std::string> builtin_scene_names();
// Throws std::invalid_argument naming --scene when `name` is unknown.
Scene builtin_scene(const std::string& name);

// A closed box whose every face is diffuse with `albedo` and emits `radiance`, viewed from
// inside: the furnace, whose exact answer is radiance * (1 + a + ... + a^(depth-1)).
Scene furnace_scene(float albedo, float radiance);

// The Utah teapot's Bezier patches tessellated into `n` x `n` quads each, with normals from
// the patch derivatives; z up, as published.
Mesh tessellate_teapot(int n);

}  // namespace rf
