#include "cablenav/model/DetJCertificate.h"

#include <cstdio>

#include "cablenav/model/ArbKinematics.h"

namespace cablenav::model
{
    namespace
    {
        std::string number(double v)
        {
            char buf[40];
            std::snprintf(buf, sizeof buf, "%.17g", v);
            return buf;
        }
        const char *signWord(int s)
        {
            return s > 0 ? "positive" : s < 0 ? "negative" : "undecided (the enclosure contains 0)";
        }
    }  // namespace

    std::string DetJCertificate::Enclosure::toString() const
    {
        return "[" + number(lower) + ", " + number(upper) + "]";
    }

    DetJCertificate::Enclosure DetJCertificate::enclose(const HexapodModel &model, const Pose &q)
    {
        Enclosure e;
        ArbKinematics kin(model);
        arb_t det;
        arb_init(det);
        arf_t bound;
        arf_init(bound);
        for (const long prec : magic::detJPrecisions)
        {
            kin.setPrecision(prec);
            kin.compute(q);
            kin.determinant(det);
            e.precision = prec;
            e.sign = arb_is_positive(det) ? 1 : arb_is_negative(det) ? -1 : 0;
            arb_get_lbound_arf(bound, det, prec);
            e.lower = arf_get_d(bound, ARF_RND_FLOOR);
            arb_get_ubound_arf(bound, det, prec);
            e.upper = arf_get_d(bound, ARF_RND_CEIL);
            e.mid = arf_get_d(arb_midref(det), ARF_RND_NEAR);
            if (e.sign != 0 || !arb_is_finite(det))
                break;
        }
        arf_clear(bound);
        arb_clear(det);
        return e;
    }

    DetJCertificate::DetJCertificate(const HexapodModel &model, const Pose &start, const Pose &goal)
      : start_(enclose(model, start)), goal_(enclose(model, goal))
    {
    }

    std::string DetJCertificate::message() const
    {
        const std::string both = "det J(start) in " + start_.toString() + " (" + signWord(start_.sign) +
                                 "), det J(goal) in " + goal_.toString() + " (" + signWord(goal_.sign) +
                                 ") (length unit cubed; rigorous ball-arithmetic enclosures)";
        if (provesInfeasible())
            return "no feasible path exists: det J has opposite signs at start and goal, " + both +
                   "; J is invertible at every wrench-feasible pose and det J is continuous along any continuous "
                   "path, so a feasible path cannot change its sign (whatever the planner, clearance, bounds and "
                   "resolution)";
        if (start_.sign == 0 || goal_.sign == 0)
            return "det J sign certificate does not apply (a sign is not proven): " + both;
        return "det J sign certificate does not apply: det J has the same sign at start and goal, " + both;
    }
}  // namespace cablenav::model
