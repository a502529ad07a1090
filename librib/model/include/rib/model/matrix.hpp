// SPDX-License-Identifier: Apache-2.0
// The toolkit's one vector and 4x4 matrix type, in RIB's conventions (facts §8.4), and
// the one rule for when a transformation is singular.
//
// Everything is double: RtFloat inputs widen exactly, scenes scaled by 1e-30 or 1e30 give
// the same image, and squares of 1e30 overflow float but not double. Points are row
// vectors, p' = p · M; Matrix4 is row-major with the translation in m[12..14], so its 16
// numbers in order are exactly a RIB Transform / ConcatTransform array (and also a glTF
// column-major matrix: the transpose of the transpose). Every transformation request
// pre-multiplies: CTM = T · CTM, written `t * ctm`.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <iosfwd>

namespace rib {

struct Vec3 {
    double x = 0, y = 0, z = 0;
    constexpr Vec3() = default;
    constexpr Vec3(double a, double b, double c) : x(a), y(b), z(c) {}
    double operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
    double& operator[](int i) { return i == 0 ? x : i == 1 ? y : z; }
    Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
    Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
    Vec3 operator-() const { return {-x, -y, -z}; }
    Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
    Vec3 operator/(double s) const { return {x / s, y / s, z / s}; }
    Vec3 operator*(const Vec3& o) const { return {x * o.x, y * o.y, z * o.z}; }
    Vec3& operator+=(const Vec3& o) { x += o.x, y += o.y, z += o.z; return *this; }
    Vec3& operator*=(double s) { x *= s, y *= s, z *= s; return *this; }
    friend bool operator==(const Vec3&, const Vec3&) = default;
};
inline Vec3 operator*(double s, const Vec3& v) { return v * s; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(const Vec3& v) { return std::hypot(v.x, v.y, v.z); }
/// Normalises without overflow for huge or tiny vectors (hypot scales internally).
inline Vec3 normalize(const Vec3& v) {
    const double l = length(v);
    return l > 0 ? v / l : Vec3{};
}
// Plain comparisons (inlined; std::fmin is a library call); callers keep NaN out.
inline Vec3 vmin(const Vec3& a, const Vec3& b) {
    return {a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z};
}
inline Vec3 vmax(const Vec3& a, const Vec3& b) {
    return {a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z};
}
inline bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// A 4x4 double matrix, row-major, row-vector convention; default-constructed it is the
/// identity.
struct Matrix4 {
    std::array<double, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

    static Matrix4 identity() { return {}; }
    /// The 16 numbers of a Transform or ConcatTransform, in RIB order.
    static Matrix4 fromFloats(const float* sixteen);
    static Matrix4 translate(double dx, double dy, double dz);
    static Matrix4 scale(double sx, double sy, double sz);
    /// Rotation by `degrees` about the axis (ax, ay, az) (normalised here); identity for the
    /// zero axis.
    static Matrix4 rotate(double degrees, double ax, double ay, double az);
    /// RiSkew: a shear turning direction d1 by `degrees` towards d2 (points move along the
    /// part of d2 perpendicular to d1, in proportion to their d1 component); identity when
    /// the angle cannot be reached or the directions are parallel.
    static Matrix4 skew(double degrees, const Vec3& d1, const Vec3& d2);
    /// RiPerspective(fov): [1 0 0 0][0 1 0 0][0 0 f f][0 0 -f 0], f = tan(fov/2).
    static Matrix4 perspective(double fovDegrees);

    double operator()(int row, int col) const { return m[static_cast<std::size_t>(row * 4 + col)]; }
    double& operator()(int row, int col) { return m[static_cast<std::size_t>(row * 4 + col)]; }
    bool isFinite() const;
    bool isAffine() const { return m[3] == 0 && m[7] == 0 && m[11] == 0 && m[15] == 1; }
    friend bool operator==(const Matrix4&, const Matrix4&) = default;
};
/// a then b: p (a b). The CTM update is `t * ctm`. Inline, as the renderer forms one
/// product per particle of a Points primitive.
inline Matrix4 operator*(const Matrix4& a, const Matrix4& b) {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a(i, k) * b(k, j);
            r(i, j) = s;
        }
    return r;
}
/// Written as the 16 numbers in shortest round-trip form: [1 0 0 0 ...].
std::ostream& operator<<(std::ostream&, const Matrix4&);

double determinant(const Matrix4& m);
/// Of the upper 3x3 (the linear part): its sign says whether the matrix mirrors.
double determinant3(const Matrix4& m);
/// General inverse by cofactors; false, leaving `out` unchanged, if the matrix is singular
/// or the inverse is not finite.
bool invert(const Matrix4& m, Matrix4& out);

/// p M with the homogeneous divide (w = 0 gives a non-finite point, which callers reject).
inline Vec3 xformPoint(const Vec3& p, const Matrix4& m) {
    const double x = p.x * m(0, 0) + p.y * m(1, 0) + p.z * m(2, 0) + m(3, 0);
    const double y = p.x * m(0, 1) + p.y * m(1, 1) + p.z * m(2, 1) + m(3, 1);
    const double z = p.x * m(0, 2) + p.y * m(1, 2) + p.z * m(2, 2) + m(3, 2);
    const double w = p.x * m(0, 3) + p.y * m(1, 3) + p.z * m(2, 3) + m(3, 3);
    if (w == 1.0) return {x, y, z};
    return {x / w, y / w, z / w};
}
/// v M for a direction (no translation, no divide).
inline Vec3 xformVector(const Vec3& v, const Matrix4& m) {
    return {v.x * m(0, 0) + v.y * m(1, 0) + v.z * m(2, 0), v.x * m(0, 1) + v.y * m(1, 1) + v.z * m(2, 1),
            v.x * m(0, 2) + v.y * m(1, 2) + v.z * m(2, 2)};
}
/// Normals transform by the inverse transpose: n' = n (M^-1)^T, i.e. column products.
inline Vec3 xformNormal(const Vec3& n, const Matrix4& inv) {
    return {n.x * inv(0, 0) + n.y * inv(0, 1) + n.z * inv(0, 2), n.x * inv(1, 0) + n.y * inv(1, 1) + n.z * inv(1, 2),
            n.x * inv(2, 0) + n.y * inv(2, 1) + n.z * inv(2, 2)};
}

/// Scale-free singularity measure: |det| divided by the product of the row norms
/// (Hadamard's bound) of the upper 3x3 for an affine matrix, of the whole matrix otherwise.
/// In [0, 1]: 1 for a rotation, 0 for a singular matrix; exact for rows too large or too
/// small for the product of their norms.
double conditionRatio(const Matrix4& m);

/// Below this condition ratio a transformation counts as singular. Normals and
/// object-space shading go through the inverse, whose entries grow as 1 / ratio: under
/// 1e-9 (about 2^-30) the double-precision inverse keeps fewer than the 24 significant bits
/// of the RtFloat input (53 - 30 = 23), so the result no longer means what the file says.
inline constexpr double kSingularConditionRatio = 1e-9;

enum class TransformValidity : std::uint8_t {
    Valid,
    NearlySingular,   ///< invertible, but the condition ratio is under kSingularConditionRatio
    Singular,         ///< no finite inverse (a zero scale, collapsed rows, non-finite entries)
};
/// The one validity rule for a transformation: ribcheck's singular-transform judges each
/// transformation request with it, ribrender the CTM at each primitive.
TransformValidity transformValidity(const Matrix4& m);

}  // namespace rib
