#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <boost/numeric/interval.hpp>

/// \file
/// The interval type of the certified checks: Boost.Interval on double with a rounding policy that keeps the
/// processor in round-to-nearest and moves every computed bound one ulp outward. IEEE 754 rounds +, −, ×, ÷
/// and √ correctly (error ≤ ½ ulp), so the exact result lies within one ulp of the computed one: stepping one
/// ulp outward encloses it, with no change of the rounding mode (thread-safe, and the libm stays in its
/// documented mode). sin and cos come from glibc, whose documented error in round-to-nearest is ≤ 1 ulp
/// (glibc manual, "Known Maximum Errors in Math Functions"); they are widened by two ulps and clamped to
/// [−1, 1]. Boost's interval cos/sin do the range reduction with an enclosure of π and split at the extrema.

namespace cablenav::model
{
    namespace detail
    {
        /// \brief The next double towards −∞ (−∞, NaN unchanged).
        inline double nextDown(double x)
        {
            if (!(x > -std::numeric_limits<double>::infinity()))
                return x;
            if (x == 0)
                return -std::numeric_limits<double>::denorm_min();
            std::uint64_t u;
            std::memcpy(&u, &x, sizeof u);
            if (x > 0)
                --u;
            else
                ++u;
            std::memcpy(&x, &u, sizeof u);
            return x;
        }
        /// \brief The next double towards +∞.
        inline double nextUp(double x)
        {
            return -nextDown(-x);
        }

        /// \brief Boost.Interval rounding policy: round to nearest, then one ulp outward (see the file comment).
        struct OutwardRounding
        {
            template <class U>
            double conv_down(const U &v)
            {
                return static_cast<double>(v) == v ? static_cast<double>(v) : nextDown(static_cast<double>(v));
            }
            template <class U>
            double conv_up(const U &v)
            {
                return static_cast<double>(v) == v ? static_cast<double>(v) : nextUp(static_cast<double>(v));
            }
            double add_down(double x, double y)
            {
                return nextDown(x + y);
            }
            double add_up(double x, double y)
            {
                return nextUp(x + y);
            }
            double sub_down(double x, double y)
            {
                return nextDown(x - y);
            }
            double sub_up(double x, double y)
            {
                return nextUp(x - y);
            }
            double mul_down(double x, double y)
            {
                return nextDown(x * y);
            }
            double mul_up(double x, double y)
            {
                return nextUp(x * y);
            }
            double div_down(double x, double y)
            {
                return nextDown(x / y);
            }
            double div_up(double x, double y)
            {
                return nextUp(x / y);
            }
            double median(double x, double y)
            {
                return 0.5 * x + 0.5 * y;
            }
            double sqrt_down(double x)
            {
                return std::max(0.0, nextDown(std::sqrt(x)));
            }
            double sqrt_up(double x)
            {
                return nextUp(std::sqrt(x));
            }
            double int_down(double x)
            {
                return std::floor(x);
            }
            double int_up(double x)
            {
                return std::ceil(x);
            }
            double cos_down(double x)
            {
                return std::max(-1.0, nextDown(nextDown(std::cos(x))));
            }
            double cos_up(double x)
            {
                return std::min(1.0, nextUp(nextUp(std::cos(x))));
            }
            double sin_down(double x)
            {
                return std::max(-1.0, nextDown(nextDown(std::sin(x))));
            }
            double sin_up(double x)
            {
                return std::min(1.0, nextUp(nextUp(std::sin(x))));
            }
            // the rounding-mode interface Boost expects (nothing to save: the mode never changes)
            void to_nearest() {}
            void downward() {}
            void upward() {}
            double force_rounding(double x)
            {
                return x;
            }
            double to_int(double x)
            {
                return std::nearbyint(x);
            }
        };
    }  // namespace detail

    /// \brief Closed interval of doubles with outward rounding in every operation (see the file comment).
    using Interval = boost::numeric::interval<
        double, boost::numeric::interval_lib::policies<
                    boost::numeric::interval_lib::save_state_nothing<detail::OutwardRounding>,
                    boost::numeric::interval_lib::checking_base<double>>>;

    /// \brief Helpers shared by every scalar type of the certified evaluation (Interval here; Dual and Arb
    /// balls overload them).
    inline double lowerBound(const Interval &x)
    {
        return x.lower();
    }
    inline double upperBound(const Interval &x)
    {
        return x.upper();
    }
    inline double midpoint(const Interval &x)
    {
        return 0.5 * x.lower() + 0.5 * x.upper();
    }
    /// \brief true if 0 ∈ x or x is not a proper interval (NaN bounds): a pivot that must not be used.
    inline bool containsZeroOrInvalid(const Interval &x)
    {
        return !(x.lower() > 0 || x.upper() < 0);
    }
    inline Interval sqr(const Interval &x)
    {
        return boost::numeric::square(x);
    }
    /// \brief √x for x whose true value is known to be ≥ 0: the negative part of the enclosure is dropped.
    inline Interval sqrtNonNegative(const Interval &x)
    {
        if (!(x.upper() >= 0))
            return Interval(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(), true);
        return boost::numeric::sqrt(Interval(std::max(0.0, x.lower()), x.upper(), true));
    }
}  // namespace cablenav::model
