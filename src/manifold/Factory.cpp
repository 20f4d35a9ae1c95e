#include "cablenav/Errors.h"
#include "cablenav/manifold/FullNavigationConstraint.h"
#include "cablenav/manifold/NavigationConstraint.h"

namespace cablenav::manifold
{
    std::shared_ptr<NavigationConstraint> makeNavigationConstraint(const std::string &formulation,
                                                                  std::shared_ptr<const model::HexapodModel> model,
                                                                  MotionMap motion, Clearance clearance)
    {
        if (formulation.empty() || formulation == "reduced")
            return std::make_shared<ReducedNavigationConstraint>(std::move(model), std::move(motion), clearance);
        if (formulation == "full")
            return std::make_shared<FullNavigationConstraint>(std::move(model), std::move(motion), clearance);
        throw InputError("manifold: expected full | reduced, got \"" + formulation + "\"");
    }
}  // namespace cablenav::manifold
