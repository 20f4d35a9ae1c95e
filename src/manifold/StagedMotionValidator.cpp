#include "cablenav/manifold/StagedMotionValidator.h"

#include <ompl/base/SpaceInformation.h>

namespace ob = ompl::base;

namespace cablenav::manifold
{
    bool StagedMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2) const
    {
        if (!screening())
            return checkVerdict(s1, s2) == Verdict::Valid;  // counted there
        const bool ok = !refuted(s1, s2) && screenMotion(s1, s2);
        ok ? ++valid_ : ++invalid_;
        return ok;
    }

    std::vector<double> StagedMotionValidator::values(const ob::State *s) const
    {
        std::vector<double> v;
        si_->getStateSpace()->copyToReals(v, s);
        return v;
    }

    void StagedMotionValidator::refute(const ob::State *s1, const ob::State *s2)
    {
        if (!refuted(s1, s2))
            refuted_.emplace_back(values(s1), values(s2));
    }

    bool StagedMotionValidator::refuted(const ob::State *s1, const ob::State *s2) const
    {
        if (refuted_.empty())
            return false;
        const std::vector<double> a = values(s1), b = values(s2);
        for (const auto &[x, y] : refuted_)
            if ((x == a && y == b) || (x == b && y == a))
                return true;
        return false;
    }
}  // namespace cablenav::manifold
