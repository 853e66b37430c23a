// shapes.h: the procedural meshes of Mitsuba's shape plugins, in their local frames and with
// their texture coordinates, shared by the scene-file loader and the built-in scenes.
#pragma once
#include "scene/scene.h"

namespace rf::shapes {

Mesh rectangle();  // [-1, 1]^2 at z = 0, facing +z
Mesh cube();       // [-1, 1]^3, 24 vertices (4 per flat face), Mitsuba's uv and winding
// The unit sphere, z the polar axis: uv (phi / 2 pi, theta / pi), smooth normals, outward.
Mesh sphere(int rings = 64, int segments = 128);
// The unit disk at z = 0 facing +z: uv (radius, angle / 2 pi), no wrap inside a triangle.
Mesh disk(int segments = 128);
// The open unit cylinder along z from 0 to 1: uv (angle / 2 pi, z), normals outward.
Mesh cylinder(int segments = 128);

}  // namespace rf::shapes
