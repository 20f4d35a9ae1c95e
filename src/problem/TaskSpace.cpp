#include "cablenav/problem/TaskSpace.h"

#include "cablenav/Errors.h"

namespace cablenav::problem
{
    double defaultPositionScale(const Problem &problem)
    {
        return manifold::magic::defaultPositionScaleFraction * problem.model->characteristicLength();
    }

    double defaultPositionBound(const Problem &problem)
    {
        return magic::positionBoundFactor * problem.model->limits().lengthHi.maxCoeff();
    }

    manifold::MotionMap makeMotionMap(const Problem &problem, double positionScale)
    {
        switch (problem.motion)
        {
            case MotionType::Free:
                return manifold::MotionMap::free(positionScale);
            case MotionType::Slice:
                return manifold::MotionMap::slice(problem.start, problem.fixed, positionScale);
            case MotionType::Sphere:
                return manifold::MotionMap::sphere(problem.sphere, problem.model->orientation());
        }
        throw InputError("unknown motion");
    }

    manifold::Clearance makeClearance(const Problem &problem)
    {
        manifold::Clearance c = manifold::Clearance::defaults(*problem.model);
        if (problem.clearanceTension >= 0)
            c.tension = problem.clearanceTension;
        if (problem.clearanceLength >= 0)
            c.length = problem.clearanceLength;
        return c;
    }

    TaskSpace::TaskSpace(const Problem &problem) : TaskSpace(problem, ParameterValues(problem, ""))
    {
    }

    TaskSpace::TaskSpace(const Problem &problem, const ParameterValues &values)
      : model_(problem.model)
      , formulation_(problem.manifold)
      , motion_(makeMotionMap(problem, values.number("space.position_scale", defaultPositionScale(problem))))
      , clearance_(makeClearance(problem))
      , cost_(problem.cost, problem.model->orientation(), motion_.positionScale(), problem.sphere)
      , positionBound_(values.number("space.position_bound", defaultPositionBound(problem)))
      , collision_(problem.collision)
    {
        clearance_.tension = values.number("problem.clearance.tension", clearance_.tension);
        clearance_.length = values.number("problem.clearance.length", clearance_.length);
        checker_ = std::make_shared<manifold::PoseMotionChecker>(
            model_, motion_, values.number("space.motion_resolution", manifold::magic::motionResolution));
        // motions stay in C_kappa like the states: margins >= clearance (a hair below: lifted states sit on it
        // within the projection tolerance)
        Margins required;
        required.head<12>().setConstant(clearance_.length * (1 - 1e-6));
        required.tail<12>().setConstant(clearance_.tension * (1 - 1e-6));
        checker_->setRequiredMargins(required);
        checker_->setCertify(values.boolean("space.motion_bounded_steps", true));
    }

    manifold::PoseMotionChecker TaskSpace::verificationChecker() const
    {
        manifold::PoseMotionChecker c = *checker_;
        c.setRequiredMargins(Margins::Zero());
        c.setCertify(false);  // "verified at resolution ρ" is the sampled test; certification is separate
        return c;
    }

    std::shared_ptr<manifold::NavigationConstraint> TaskSpace::makeConstraint() const
    {
        return manifold::makeNavigationConstraint(formulation_, model_, motion_, clearance_);
    }
}  // namespace cablenav::problem
