#pragma once

#include <arb.h>

/// \file
/// A minimal C++ value type over Arb's arb_t (ball arithmetic, rigorous sin/cos/sqrt), with the operations the
/// templated margin enclosure (cablenav/model/MarginEnclosure.h) needs: used by bench_certify to compare Arb
/// against the Boost.Interval type of the certifier, on the same code.

namespace cablenav::bench
{
    constexpr slong arbPrecision = 53;

    class Ball
    {
    public:
        Ball()
        {
            arb_init(x);
        }
        Ball(double c)  // NOLINT: constants promote implicitly
        {
            arb_init(x);
            arb_set_d(x, c);
        }
        Ball(const Ball &o)
        {
            arb_init(x);
            arb_set(x, o.x);
        }
        Ball &operator=(const Ball &o)
        {
            arb_set(x, o.x);
            return *this;
        }
        ~Ball()
        {
            arb_clear(x);
        }
        Ball &operator+=(const Ball &o)
        {
            arb_add(x, x, o.x, arbPrecision);
            return *this;
        }
        Ball &operator-=(const Ball &o)
        {
            arb_sub(x, x, o.x, arbPrecision);
            return *this;
        }
        arb_t x;
    };

    inline Ball operator+(const Ball &a, const Ball &b)
    {
        Ball r;
        arb_add(r.x, a.x, b.x, arbPrecision);
        return r;
    }
    inline Ball operator-(const Ball &a, const Ball &b)
    {
        Ball r;
        arb_sub(r.x, a.x, b.x, arbPrecision);
        return r;
    }
    inline Ball operator-(const Ball &a)
    {
        Ball r;
        arb_neg(r.x, a.x);
        return r;
    }
    inline Ball operator*(const Ball &a, const Ball &b)
    {
        Ball r;
        arb_mul(r.x, a.x, b.x, arbPrecision);
        return r;
    }
    inline Ball operator/(const Ball &a, const Ball &b)
    {
        Ball r;
        arb_div(r.x, a.x, b.x, arbPrecision);
        return r;
    }
    inline Ball operator+(const Ball &a, double b)
    {
        return a + Ball(b);
    }
    inline Ball operator-(const Ball &a, double b)
    {
        return a - Ball(b);
    }
    inline Ball operator-(double a, const Ball &b)
    {
        return Ball(a) - b;
    }
    inline Ball operator*(const Ball &a, double b)
    {
        return a * Ball(b);
    }
    inline Ball operator*(double a, const Ball &b)
    {
        return Ball(a) * b;
    }
    inline Ball sqr(const Ball &a)
    {
        Ball r;
        arb_sqr(r.x, a.x, arbPrecision);
        return r;
    }
    inline Ball sqrtNonNegative(const Ball &a)
    {
        Ball r;
        arb_sqrtpos(r.x, a.x, arbPrecision);
        return r;
    }
    inline Ball sin(const Ball &a)
    {
        Ball r;
        arb_sin(r.x, a.x, arbPrecision);
        return r;
    }
    inline Ball cos(const Ball &a)
    {
        Ball r;
        arb_cos(r.x, a.x, arbPrecision);
        return r;
    }
    inline double lowerBound(const Ball &a)
    {
        arf_t t;
        arf_init(t);
        arb_get_lbound_arf(t, a.x, arbPrecision);
        const double d = arf_get_d(t, ARF_RND_FLOOR);
        arf_clear(t);
        return d;
    }
    inline double upperBound(const Ball &a)
    {
        arf_t t;
        arf_init(t);
        arb_get_ubound_arf(t, a.x, arbPrecision);
        const double d = arf_get_d(t, ARF_RND_CEIL);
        arf_clear(t);
        return d;
    }
    inline double midpoint(const Ball &a)
    {
        return arf_get_d(arb_midref(a.x), ARF_RND_NEAR);
    }
    inline bool containsZeroOrInvalid(const Ball &a)
    {
        return arb_contains_zero(a.x) || !arb_is_finite(a.x);
    }
    /// \brief The ball enclosing [lo, hi].
    inline Ball fromRange(double lo, double hi)
    {
        Ball r;
        arf_t a, b;
        arf_init(a);
        arf_init(b);
        arf_set_d(a, lo);
        arf_set_d(b, hi);
        arb_set_interval_arf(r.x, a, b, arbPrecision);
        arf_clear(a);
        arf_clear(b);
        return r;
    }
}  // namespace cablenav::bench
