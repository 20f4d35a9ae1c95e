#pragma once

#include <cmath>
#include <limits>

#include "cablenav/model/Interval.h"  // the Interval overloads must be visible before the templates

namespace cablenav::model
{
    /// \brief Forward-mode differentiation in one direction over a scalar type S (an interval type for the
    /// certified checks): v the value, d its derivative with respect to the segment parameter t. Evaluated
    /// over an interval T of t, (v, d) enclose the function and its derivative over all of T, which gives the
    /// mean-value form f(T) ⊆ f(t_m) + d · (T − t_m).
    template <class S>
    struct Dual
    {
        S v;  ///< value
        S d;  ///< derivative d/dt

        Dual() : v(0.0), d(0.0)
        {
        }
        Dual(double c) : v(c), d(0.0)  // NOLINT: constants promote implicitly
        {
        }
        Dual(const S &value, const S &derivative) : v(value), d(derivative)
        {
        }
        Dual &operator+=(const Dual &o)
        {
            v += o.v;
            d += o.d;
            return *this;
        }
        Dual &operator-=(const Dual &o)
        {
            v -= o.v;
            d -= o.d;
            return *this;
        }
    };

    template <class S>
    Dual<S> operator+(const Dual<S> &a, const Dual<S> &b)
    {
        return {a.v + b.v, a.d + b.d};
    }
    template <class S>
    Dual<S> operator-(const Dual<S> &a, const Dual<S> &b)
    {
        return {a.v - b.v, a.d - b.d};
    }
    template <class S>
    Dual<S> operator-(const Dual<S> &a)
    {
        return {-a.v, -a.d};
    }
    template <class S>
    Dual<S> operator*(const Dual<S> &a, const Dual<S> &b)
    {
        return {a.v * b.v, a.d * b.v + a.v * b.d};
    }
    template <class S>
    Dual<S> operator/(const Dual<S> &a, const Dual<S> &b)
    {
        const S q = a.v / b.v;
        return {q, (a.d - q * b.d) / b.v};
    }
    // with constants (exact doubles or enclosures of constants: derivative 0)
    template <class S>
    Dual<S> operator+(const Dual<S> &a, double c)
    {
        return {a.v + c, a.d};
    }
    template <class S>
    Dual<S> operator-(const Dual<S> &a, double c)
    {
        return {a.v - c, a.d};
    }
    template <class S>
    Dual<S> operator-(double c, const Dual<S> &a)
    {
        return {c - a.v, -a.d};
    }
    template <class S>
    Dual<S> operator*(const Dual<S> &a, double c)
    {
        return {a.v * c, a.d * c};
    }
    template <class S>
    Dual<S> operator*(double c, const Dual<S> &a)
    {
        return {a.v * c, a.d * c};
    }
    template <class S>
    Dual<S> operator+(const Dual<S> &a, const S &c)
    {
        return {a.v + c, a.d};
    }
    template <class S>
    Dual<S> operator-(const Dual<S> &a, const S &c)
    {
        return {a.v - c, a.d};
    }
    template <class S>
    Dual<S> operator-(const S &c, const Dual<S> &a)
    {
        return {c - a.v, -a.d};
    }
    template <class S>
    Dual<S> operator*(const Dual<S> &a, const S &c)
    {
        return {a.v * c, a.d * c};
    }
    template <class S>
    Dual<S> operator*(const S &c, const Dual<S> &a)
    {
        return {a.v * c, a.d * c};
    }

    template <class S>
    Dual<S> sqr(const Dual<S> &a)
    {
        return {sqr(a.v), 2.0 * (a.v * a.d)};
    }
    template <class S>
    Dual<S> sqrtNonNegative(const Dual<S> &a)
    {
        const S r = sqrtNonNegative(a.v);
        return {r, a.d / (2.0 * r)};
    }
    template <class S>
    Dual<S> sin(const Dual<S> &a)
    {
        using std::cos;
        using std::sin;
        return {sin(a.v), cos(a.v) * a.d};
    }
    template <class S>
    Dual<S> cos(const Dual<S> &a)
    {
        using std::cos;
        using std::sin;
        return {cos(a.v), -(sin(a.v) * a.d)};
    }
    template <class S>
    double lowerBound(const Dual<S> &a)
    {
        return lowerBound(a.v);
    }
    template <class S>
    double upperBound(const Dual<S> &a)
    {
        return upperBound(a.v);
    }
    template <class S>
    double midpoint(const Dual<S> &a)
    {
        return midpoint(a.v);
    }
    template <class S>
    bool containsZeroOrInvalid(const Dual<S> &a)
    {
        return containsZeroOrInvalid(a.v);
    }
}  // namespace cablenav::model
