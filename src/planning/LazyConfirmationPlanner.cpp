#include "cablenav/planning/LazyConfirmationPlanner.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace cablenav::planning
{
    LazyConfirmationPlanner::LazyConfirmationPlanner(const ob::PlannerPtr &inner) : PlannerWrapper(inner)
    {
    }

    manifold::StagedMotionValidator *LazyConfirmationPlanner::staged() const
    {
        return dynamic_cast<manifold::StagedMotionValidator *>(si_->getMotionValidator().get());
    }

    ob::PlannerStatus LazyConfirmationPlanner::solve(const ob::PlannerTerminationCondition &ptc)
    {
        confirmations_ = refuted_ = searches_ = 0;
        manifold::StagedMotionValidator *validator = staged();
        if (validator == nullptr)
        {
            searches_ = 1;
            return inner_->solve(ptc);
        }
        for (;;)
        {
            ob::PlannerStatus status;
            {
                manifold::ScreeningScope screening(*validator);
                ++searches_;
                status = inner_->solve(ptc);
            }
            if (status != ob::PlannerStatus::EXACT_SOLUTION && status != ob::PlannerStatus::APPROXIMATE_SOLUTION)
                return status;
            const ob::PlannerStatus::StatusType kept = confirmSolutions(*validator);
            if (kept != ob::PlannerStatus::UNKNOWN)
                return kept;
            if (ptc)
                return ob::PlannerStatus::TIMEOUT;
            // search again from scratch: OMPL's planners offer no way to drop one edge of their tree or roadmap
            // (under the progress properties' lock: BIT*'s clear() drops the sample set one of them reads)
            std::lock_guard<std::mutex> lock(progressMutex());
            inner_->clear();
            if (!inner_->isSetup())
                inner_->setup();
        }
    }

    ob::PlannerStatus::StatusType LazyConfirmationPlanner::confirmSolutions(manifold::StagedMotionValidator &validator)
    {
        const std::vector<ob::PlannerSolution> solutions = pdef_->getSolutions();  // best first
        if (solutions.empty())
            return ob::PlannerStatus::TIMEOUT;  // a solved status without a path: nothing to return
        pdef_->clearSolutionPaths();
        for (const ob::PlannerSolution &s : solutions)
        {
            if (!s.path_)
                continue;
            if (const ob::PathPtr confirmed = confirmPath(validator, *s.path_))
            {
                ob::PlannerSolution kept = s;
                kept.path_ = confirmed;
                kept.length_ = confirmed->length();
                pdef_->addSolutionPath(kept);
                return s.approximate_ ? ob::PlannerStatus::APPROXIMATE_SOLUTION : ob::PlannerStatus::EXACT_SOLUTION;
            }
        }
        return ob::PlannerStatus::UNKNOWN;
    }

    ob::PathPtr LazyConfirmationPlanner::confirmPath(manifold::StagedMotionValidator &validator, const ob::Path &path)
    {
        const auto *geometric = dynamic_cast<const og::PathGeometric *>(&path);
        if (geometric == nullptr || geometric->getStateCount() == 0)
            return nullptr;  // not a path of straight motions: nothing to confirm it with
        auto confirmed = std::make_shared<og::PathGeometric>(si_, geometric->getState(0));
        std::vector<ob::State *> states;
        for (std::size_t k = 0; k + 1 < geometric->getStateCount(); ++k)
        {
            const ob::State *a = geometric->getState(k), *b = geometric->getState(k + 1);
            states.clear();
            const bool ok = confirmMotion(validator, a, b, 0, states);
            for (ob::State *s : states)
            {
                if (ok)
                    confirmed->append(s);  // copies it
                si_->freeState(s);
            }
            if (!ok)
            {
                ++refuted_;
                validator.refute(a, b);
                return nullptr;
            }
        }
        return confirmed;
    }

    bool LazyConfirmationPlanner::confirmMotion(const manifold::StagedMotionValidator &validator, const ob::State *a,
                                                const ob::State *b, int depth, std::vector<ob::State *> &out)
    {
        ++confirmations_;
        const auto verdict = validator.checkVerdict(a, b);
        if (verdict == manifold::StagedMotionValidator::Verdict::Valid)
        {
            out.push_back(si_->cloneState(b));
            return true;
        }
        if (verdict == manifold::StagedMotionValidator::Verdict::Invalid || depth >= magic::confirmationSplitDepth)
            return false;
        ob::State *mid = si_->allocState();
        if (!validator.midpoint(a, b, mid))
        {
            si_->freeState(mid);
            return false;
        }
        const bool ok = confirmMotion(validator, a, mid, depth + 1, out) && confirmMotion(validator, mid, b, depth + 1, out);
        si_->freeState(mid);
        return ok;
    }

    void LazyConfirmationPlanner::clear()
    {
        PlannerWrapper::clear();
        if (auto *validator = staged())
            validator->clearRefuted();
    }
}  // namespace cablenav::planning
