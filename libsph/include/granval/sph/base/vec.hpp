#pragma once
// Small fixed-size vector used in pair loops; Dim and Real are compile-time parameters everywhere.
#include <array>
#include <cmath>

namespace granval::sph {

template <int Dim, class Real>
struct Vec {
    std::array<Real, Dim> c{};

    constexpr Real& operator[](int i) { return c[static_cast<std::size_t>(i)]; }
    constexpr Real operator[](int i) const { return c[static_cast<std::size_t>(i)]; }
    constexpr Vec& operator+=(const Vec& o) {
        for (int d = 0; d < Dim; ++d) (*this)[d] += o[d];
        return *this;
    }
    constexpr Vec& operator-=(const Vec& o) {
        for (int d = 0; d < Dim; ++d) (*this)[d] -= o[d];
        return *this;
    }
    constexpr Vec& operator*=(Real s) {
        for (int d = 0; d < Dim; ++d) (*this)[d] *= s;
        return *this;
    }
    friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
    friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
    friend constexpr Vec operator*(Vec a, Real s) { return a *= s; }
    friend constexpr Vec operator*(Real s, Vec a) { return a *= s; }
    friend constexpr Real dot(const Vec& a, const Vec& b) {
        Real s = 0;
        for (int d = 0; d < Dim; ++d) s += a[d] * b[d];
        return s;
    }
    friend constexpr Real norm2(const Vec& a) { return dot(a, a); }
};

} // namespace granval::sph
