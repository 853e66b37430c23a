// transform.h: Mitsuba's <transform> operations (translate, rotate, scale, lookat, matrix)
// as 4x4 matrices in double precision, composed in document order, and their application to
// points, vectors and normals.
#pragma once
#include <array>
#include <map>
#include <string>

#include "shared/rf_platform.h"

namespace rf::mitsuba {

using Mat4 = std::array<double, 16>;  // row-major

Mat4 identity();
Mat4 mul(const Mat4& a, const Mat4& b);
Mat4 translate_matrix(double x, double y, double z);
Mat4 scale_matrix(double x, double y, double z);

// One operation element (`tag` with its substituted attributes) as Mitsuba defines it:
// rotate builds the matrix from the axis as given (a non-unit axis is not a pure rotation,
// drjit's rotate()); lookat without `up` takes one from the frame of the view direction
// (Mitsuba's coordinate_system). Errors name the file and line.
Mat4 transform_operation(const std::string& file, int line, const std::string& tag,
                         const std::map<std::string, std::string>& attrs);

float3 xform_point(const Mat4& m, float3 p);
float3 xform_vector(const Mat4& m, float3 v);
// Normals transform by the inverse transpose of the upper 3x3 (normalized).
float3 xform_normal(const Mat4& m, float3 n);
double det3(const Mat4& m);

}  // namespace rf::mitsuba
