#include "cablenav/problem/PlannerRegistry.h"

#include <functional>
#include <map>

#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

#include "cablenav/Errors.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace cablenav::problem
{
    namespace
    {
        using Allocator = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr &)>;

        template <class P>
        Allocator alloc()
        {
            return [](const ob::SpaceInformationPtr &si) { return std::make_shared<P>(si); };
        }

        // LBTRRT is not offered: it aborts in OMPL's DynamicSSSP on these spaces (docs/decisions.md)
        const std::map<std::string, Allocator> &plannerAllocators()
        {
            static const std::map<std::string, Allocator> m = {
                {"rrt", alloc<og::RRT>()},
                {"rrtconnect", alloc<og::RRTConnect>()},
                {"rrtstar", alloc<og::RRTstar>()},
                {"informedrrtstar", alloc<og::InformedRRTstar>()},
                {"sorrtstar", alloc<og::SORRTstar>()},
                {"rrtsharp", alloc<og::RRTsharp>()},
                {"rrtxstatic", alloc<og::RRTXstatic>()},
                {"lazyrrt", alloc<og::LazyRRT>()},
                {"trrt", alloc<og::TRRT>()},
                {"bitrrt", alloc<og::BiTRRT>()},
                {"kpiece1", alloc<og::KPIECE1>()},
                {"bkpiece1", alloc<og::BKPIECE1>()},
                {"lbkpiece1", alloc<og::LBKPIECE1>()},
                {"est", alloc<og::EST>()},
                {"biest", alloc<og::BiEST>()},
                {"projest", alloc<og::ProjEST>()},
                {"sbl", alloc<og::SBL>()},
                {"stride", alloc<og::STRIDE>()},
                {"pdst", alloc<og::PDST>()},
                {"prm", alloc<og::PRM>()},
                {"prmstar", alloc<og::PRMstar>()},
                {"lazyprm", alloc<og::LazyPRM>()},
                {"lazyprmstar", alloc<og::LazyPRMstar>()},
                {"spars", alloc<og::SPARS>()},
                {"spars2", alloc<og::SPARStwo>()},
                {"fmt", alloc<og::FMT>()},
                {"bfmt", alloc<og::BFMT>()},
                {"bitstar", alloc<og::BITstar>()},
                {"abitstar", alloc<og::ABITstar>()},
                {"aitstar", alloc<og::AITstar>()},
                {"sst", alloc<og::SST>()},
            };
            return m;
        }

        const std::map<std::string, SpaceKind> &spaceKinds()
        {
            static const std::map<std::string, SpaceKind> m = {{"atlas", SpaceKind::Atlas},
                                                               {"projected", SpaceKind::Projected},
                                                               {"tangent-bundle", SpaceKind::TangentBundle},
                                                               {"pointwise", SpaceKind::Pointwise},
                                                               {"pointwise-naive", SpaceKind::PointwiseNaive}};
            return m;
        }

        template <class Map>
        std::string joinKeys(const Map &m)
        {
            std::string s;
            for (const auto &kv : m)
                s += (s.empty() ? "" : ", ") + kv.first;
            return s;
        }
    }  // namespace

    std::string toString(SpaceKind k)
    {
        for (const auto &kv : spaceKinds())
            if (kv.second == k)
                return kv.first;
        return "?";
    }

    bool isConstrained(SpaceKind k)
    {
        return k == SpaceKind::Atlas || k == SpaceKind::Projected || k == SpaceKind::TangentBundle;
    }

    bool hasAtlas(SpaceKind k)
    {
        return k == SpaceKind::Atlas || k == SpaceKind::TangentBundle;
    }

    bool PlannerSpec::continuation() const
    {
        return planner == "atlas-astar" || planner == "atlas-gbf";
    }

    bool PlannerSpec::lazyConfirmable() const
    {
        return !continuation() && space != SpaceKind::PointwiseNaive;
    }

    std::string PlannerSpec::parameterOwner() const
    {
        return continuation() ? "continuation" : planner;
    }

    PlannerSpec PlannerSpec::parse(const std::string &spec)
    {
        PlannerSpec p;
        p.text = spec;
        const auto colon = spec.find(':');
        p.planner = spec.substr(0, colon);
        const std::string space = colon == std::string::npos ? "atlas" : spec.substr(colon + 1);
        if (p.continuation())
        {
            if (space != "atlas")
                throw InputError("planner \"" + spec + "\": the continuation planner runs on the atlas space only");
        }
        else if (plannerAllocators().count(p.planner) == 0)
            throw InputError("unknown planner \"" + p.planner + "\" in \"" + spec +
                             "\": expected atlas-astar, atlas-gbf or one of " + joinKeys(plannerAllocators()) +
                             " followed by :space");
        const auto it = spaceKinds().find(space);
        if (it == spaceKinds().end())
            throw InputError("unknown space \"" + space + "\" in \"" + spec + "\": expected one of " +
                             joinKeys(spaceKinds()));
        p.space = it->second;
        return p;
    }

    const std::vector<std::string> &plannerNames()
    {
        static const std::vector<std::string> names = [] {
            std::vector<std::string> n{"atlas-astar", "atlas-gbf"};
            for (const auto &kv : plannerAllocators())
                n.push_back(kv.first);
            return n;
        }();
        return names;
    }

    const std::vector<std::string> &spaceNames()
    {
        static const std::vector<std::string> names = [] {
            std::vector<std::string> n;
            for (const auto &kv : spaceKinds())
                n.push_back(kv.first);
            return n;
        }();
        return names;
    }

    ob::PlannerPtr allocateOmplPlanner(const std::string &name, const ob::SpaceInformationPtr &si)
    {
        const auto it = plannerAllocators().find(name);
        if (it == plannerAllocators().end())
            throw InputError("unknown planner \"" + name + "\": expected one of " + joinKeys(plannerAllocators()));
        return it->second(si);
    }
}  // namespace cablenav::problem
