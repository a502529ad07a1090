// SPDX-License-Identifier: Apache-2.0
// Matrix4: constructors of the transformation requests, products, inverse, and the one
// singular-transform rule (RISpec's row-vector conventions, facts §8.4).
#include "rib/model/matrix.hpp"

#include <charconv>
#include <numbers>
#include <ostream>
#include <string_view>

namespace rib {

Matrix4 Matrix4::fromFloats(const float* sixteen) {
    Matrix4 r;
    for (std::size_t i = 0; i < 16; ++i) r.m[i] = static_cast<double>(sixteen[i]);
    return r;
}

Matrix4 Matrix4::translate(double dx, double dy, double dz) {
    Matrix4 r;
    r(3, 0) = dx, r(3, 1) = dy, r(3, 2) = dz;
    return r;
}

Matrix4 Matrix4::scale(double sx, double sy, double sz) {
    Matrix4 r;
    r(0, 0) = sx, r(1, 1) = sy, r(2, 2) = sz;
    return r;
}

Matrix4 Matrix4::rotate(double degrees, double ax, double ay, double az) {
    Matrix4 r;
    const double len = std::hypot(ax, ay, az);
    if (!(len > 0)) return r;
    ax /= len, ay /= len, az /= len;
    const double a = degrees * std::numbers::pi / 180.0;
    const double c = std::cos(a), s = std::sin(a), t = 1 - c;
    r(0, 0) = t * ax * ax + c, r(0, 1) = t * ax * ay + s * az, r(0, 2) = t * ax * az - s * ay;
    r(1, 0) = t * ax * ay - s * az, r(1, 1) = t * ay * ay + c, r(1, 2) = t * ay * az + s * ax;
    r(2, 0) = t * ax * az + s * ay, r(2, 1) = t * ay * az - s * ax, r(2, 2) = t * az * az + c;
    return r;
}

// Built in the orthonormal frame (d1, e), e the unit part of d2 perpendicular to d1:
// p' = p + tan(angle) (p . d1) e turns d1 by `angle` towards d2.
Matrix4 Matrix4::skew(double degrees, const Vec3& d1in, const Vec3& d2in) {
    Matrix4 r;
    const Vec3 d1 = normalize(d1in);
    const Vec3 d2 = normalize(d2in);
    const Vec3 perp = d2 - d1 * dot(d1, d2);
    const double pl = length(perp);
    if (!(pl > 0)) return r;
    const Vec3 e = perp / pl;
    const double d1d2 = dot(d1, d2);
    const double ang = degrees * std::numbers::pi / 180.0;
    // The angle of d2 from d1 in the (d1, e) plane bounds the reachable angles (AQ).
    const double a2 = std::atan2(pl, d1d2);
    if (ang >= a2 || ang <= a2 - std::numbers::pi) return r;
    const double k = std::tan(ang);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r(i, j) += k * d1[i] * e[j];
    return r;
}

Matrix4 Matrix4::perspective(double fovDegrees) {
    const double f = std::tan(fovDegrees * std::numbers::pi / 360.0);
    Matrix4 r;
    r(2, 2) = f, r(2, 3) = f, r(3, 2) = -f, r(3, 3) = 0;
    return r;
}

bool Matrix4::isFinite() const {
    for (double v : m)
        if (!std::isfinite(v)) return false;
    return true;
}

std::ostream& operator<<(std::ostream& os, const Matrix4& mat) {
    os << '[';
    for (std::size_t i = 0; i < 16; ++i) {
        char buf[32];
        auto res = std::to_chars(buf, buf + sizeof buf, mat.m[i]);
        if (i) os << ' ';
        os << std::string_view(buf, static_cast<std::size_t>(res.ptr - buf));
    }
    return os << ']';
}

double determinant(const Matrix4& mat) {
    const auto& a = mat.m;
    const double s0 = a[0] * a[5] - a[4] * a[1], s1 = a[0] * a[6] - a[4] * a[2];
    const double s2 = a[0] * a[7] - a[4] * a[3], s3 = a[1] * a[6] - a[5] * a[2];
    const double s4 = a[1] * a[7] - a[5] * a[3], s5 = a[2] * a[7] - a[6] * a[3];
    const double c5 = a[10] * a[15] - a[14] * a[11], c4 = a[9] * a[15] - a[13] * a[11];
    const double c3 = a[9] * a[14] - a[13] * a[10], c2 = a[8] * a[15] - a[12] * a[11];
    const double c1 = a[8] * a[14] - a[12] * a[10], c0 = a[8] * a[13] - a[12] * a[9];
    return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
}

double determinant3(const Matrix4& m) {
    return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

bool invert(const Matrix4& a, Matrix4& out) {
    const auto& m = a.m;
    std::array<double, 16> inv{};
    inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] + m[9] * m[7] * m[14] + m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
    inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] - m[8] * m[7] * m[14] - m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
    inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] + m[8] * m[7] * m[13] + m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
    inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] - m[8] * m[6] * m[13] - m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
    inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] - m[9] * m[3] * m[14] - m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
    inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] + m[8] * m[3] * m[14] + m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
    inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] - m[8] * m[3] * m[13] - m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
    inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] + m[8] * m[2] * m[13] + m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
    inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] + m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
    inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] - m[4] * m[3] * m[14] - m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
    inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] + m[4] * m[3] * m[13] + m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
    inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] - m[4] * m[2] * m[13] - m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
    inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] - m[5] * m[3] * m[10] - m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
    inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] + m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
    inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] - m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
    inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] + m[8] * m[1] * m[6] - m[8] * m[2] * m[5];
    const double det = m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
    if (det == 0 || !std::isfinite(det)) return false;
    Matrix4 result;
    for (std::size_t i = 0; i < 16; ++i) {
        result.m[i] = inv[i] / det;
        if (!std::isfinite(result.m[i])) return false;
    }
    out = result;
    return true;
}

double conditionRatio(const Matrix4& a) {
    const int n = a.isAffine() ? 3 : 4;
    auto rowNorm = [&](int r) {
        return n == 3 ? std::hypot(a(r, 0), a(r, 1), a(r, 2))
                      : std::hypot(std::hypot(a(r, 0), a(r, 1)), std::hypot(a(r, 2), a(r, 3)));
    };
    auto det = [n](const Matrix4& x) { return n == 3 ? determinant3(x) : determinant(x); };
    double norms[4] = {0, 0, 0, 0};
    double bound = 1;
    for (int r = 0; r < n; ++r) {
        norms[r] = rowNorm(r);
        if (!(norms[r] > 0)) return 0;   // a zero row collapses space
        bound *= norms[r];
    }
    if (bound > 0 && std::isfinite(bound)) return std::fabs(det(a)) / bound;
    // Norms whose product overflows or underflows: measure the normalised rows instead.
    Matrix4 unit = a;
    for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) unit(r, c) = a(r, c) / norms[r];
    return std::fabs(det(unit));
}

namespace {
// Every entry 0 or of magnitude in [1e-60, 1e60], as any matrix of RtFloats is.
bool entriesInSafeRange(const Matrix4& m) {
    for (double v : m.m) {
        const double a = std::fabs(v);
        if (!(a == 0 || (a >= 1e-60 && a <= 1e60))) return false;
    }
    return true;
}
}  // namespace

TransformValidity transformValidity(const Matrix4& m) {
    const double ratio = conditionRatio(m);
    // Fast path, same verdict as invert() (a cofactor inverse per request was the cost):
    // with ratio >= 1e-9 and entries in the safe range, |det| >= 1e-9 times the product of
    // the row norms (>= 1e-249) so it neither underflows nor cancels to 0, cofactors stay
    // under 1e181 and the inverse's entries under about 1e130: invert() cannot fail.
    if (ratio >= kSingularConditionRatio && entriesInSafeRange(m)) return TransformValidity::Valid;
    Matrix4 inverse;
    if (!invert(m, inverse)) return TransformValidity::Singular;
    return ratio < kSingularConditionRatio ? TransformValidity::NearlySingular : TransformValidity::Valid;
}

}  // namespace rib
