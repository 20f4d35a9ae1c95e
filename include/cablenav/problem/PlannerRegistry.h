#pragma once

#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

namespace cablenav::problem
{
    /// \brief Kinds of state space a planner runs on ("planner:space").
    enum class SpaceKind
    {
        Atlas,           ///< ompl::base::AtlasStateSpace on the navigation constraint
        Projected,       ///< ompl::base::ProjectedStateSpace
        TangentBundle,   ///< ompl::base::TangentBundleStateSpace
        Pointwise,       ///< motion coordinates, closed-form validity, pose-space motion validator
        PointwiseNaive   ///< motion coordinates, closed-form validity, OMPL's discrete motion checks (1 %)
    };

    std::string toString(SpaceKind k);

    /// \brief true for the spaces built on the navigation constraint (atlas, projected, tangent-bundle).
    bool isConstrained(SpaceKind k);
    /// \brief true for the spaces with an atlas (atlas, tangent-bundle).
    bool hasAtlas(SpaceKind k);

    /// \brief A parsed "planner:space" (or atlas-astar / atlas-gbf, which need no space).
    struct PlannerSpec
    {
        std::string text;      ///< as given
        std::string planner;   ///< "atlas-astar", "rrtconnect", ...
        SpaceKind space = SpaceKind::Atlas;

        /// \brief true for atlas-astar / atlas-gbf.
        bool continuation() const;
        /// \brief An OMPL planner whose motions cablenav's staged validator checks (every space but
        /// pointwise-naive, which keeps OMPL's discrete checks): the planners lazy confirmation wraps.
        bool lazyConfirmable() const;
        /// \brief Owner name of the planner's parameters: "continuation" or the OMPL planner's name.
        std::string parameterOwner() const;

        /// \brief Parse; throws InputError naming the unknown planner or space and the accepted ones.
        static PlannerSpec parse(const std::string &spec);
    };

    /// \brief The planner names accepted before ":space" (OMPL geometric planners, lower case), and the
    /// continuation planner names (atlas-astar, atlas-gbf) that need no space.
    const std::vector<std::string> &plannerNames();
    const std::vector<std::string> &spaceNames();

    /// \brief A new OMPL geometric planner by its lower-case name (not the continuation planner: the planning
    /// context builds that one). Throws InputError on unknown names.
    ompl::base::PlannerPtr allocateOmplPlanner(const std::string &name, const ompl::base::SpaceInformationPtr &si);
}  // namespace cablenav::problem
