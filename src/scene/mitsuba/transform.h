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
Mat4 inverse_transpose(const Mat4& m);  // of the upper 3x3 (affine normals)

// A transform as Mitsuba keeps it: the matrix, and the matrix it applies to normals (its
// inverse transpose, which Mitsuba's rotate sets to the rotation itself: for a non-unit axis,
// whose matrix is not orthogonal, Mitsuba's normals follow that rule, and so do rayfilm's).
struct Transform {
  Mat4 m = identity();
  Mat4 normal = identity();
};
Transform operator*(const Transform& a, const Transform& b);
Transform affine(const Mat4& m);  // with the true inverse transpose

// One operation element (`tag` with its substituted attributes) as Mitsuba defines it:
// rotate builds the matrix from the axis as given (a non-unit axis is not a pure rotation,
// drjit's rotate()); lookat without `up` takes one from the frame of the view direction
// (Mitsuba's coordinate_system). Errors name the file and line.
Transform transform_operation(const std::string& file, int line, const std::string& tag,
                              const std::map<std::string, std::string>& attrs);

float3 xform_point(const Mat4& m, float3 p);
float3 xform_vector(const Mat4& m, float3 v);
float3 xform_normal(const Transform& t, float3 n);  // normalized
double det3(const Mat4& m);

}  // namespace rf::mitsuba
