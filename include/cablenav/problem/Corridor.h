#pragma once

#include <limits>
#include <string>
#include <vector>

#include "cablenav/model/DetJCertificate.h"
#include "cablenav/problem/PathVerifier.h"
#include "cablenav/problem/PlanningContext.h"

namespace cablenav::problem
{
    namespace magic
    {
        /// widest corridor: bisection stops when the bracket is narrower than this (N)
        constexpr double corridorTolerance = 2.5e-4;
        /// widest corridor: at most this many searches in all
        constexpr unsigned int corridorMaxSearches = 12;
        /// widest corridor: time limit of each search (s)
        constexpr double corridorTimeLimit = 60.0;
    }  // namespace magic

    /// \brief Options of widestCorridor.
    struct CorridorOptions
    {
        std::string planner = "atlas-astar";  ///< a complete search: atlas-astar or atlas-gbf
        double tolerance = magic::corridorTolerance;      ///< N: stop when clearance_without - clearance_with < this
        unsigned int maxSearches = magic::corridorMaxSearches;  ///< searches in all (the first probe included)
        double timeLimit = magic::corridorTimeLimit;      ///< s per search; a TIMEOUT ends the bisection
        ParamMap params;  ///< space / planner parameters of every search (as for plan)
    };

    /// \brief One search of the bisection.
    struct CorridorSearch
    {
        double clearance = 0;   ///< clearance.tension of this search (N)
        std::string outcome;    ///< "path" (solved and verified), "no path" (a proof), "undecided" (e.g. a timeout)
        std::string status;     ///< the planner's status ("Exact solution", "Infeasible", "Timeout", ...)
        std::string message;    ///< the planner's message, or why no search was needed
        double time = 0;        ///< s
        std::size_t charts = 0;
    };

    /// \brief The bracket [clearanceWithPath, clearanceWithoutPath] of the widest corridor.
    struct CorridorResult
    {
        /// largest clearance (N) with which a path was found and verified; NaN if none was
        double clearanceWithPath = std::numeric_limits<double>::quiet_NaN();
        /// smallest clearance (N) proven to admit no path (search exhaustion, the det J certificate, or a start or
        /// goal whose own tension margin is below it); NaN if none was
        double clearanceWithoutPath = std::numeric_limits<double>::quiet_NaN();
        /// what proves the upper end: "det J certificate" (no path at any clearance), "endpoint margin" (start or
        /// goal has less), "exhaustion" (the complete search's Infeasible: a proof at its chart resolution only —
        /// a corridor narrower than the charts can be missed)
        std::string withoutProof;
        std::string withoutReason;   ///< the proof's statement, with its values
        std::string stopReason;      ///< why the bisection ended (tolerance, search limit, a timeout, a proof ...)
        std::vector<CorridorSearch> searches;
        double time = 0;             ///< s, all searches and checks
        std::vector<Pose> path;      ///< a path at clearanceWithPath (densified poses), empty if none
        PathVerification verification;  ///< of path (sampled: "verified", not certified)
        model::DetJCertificate::Enclosure detJStart, detJGoal;  ///< det J enclosures of the query
        bool atlasReused = false;    ///< always false: see widestCorridor
    };

    /// \brief The widest corridor of guarantees.md: the largest tension clearance c* with which a path from the
    /// problem's start to its goal exists, bracketed by bisection with a complete search (atlas-astar or
    /// atlas-gbf, whose exhaustion is an Infeasible proof at its resolution).
    ///
    /// First the det J sign certificate: when it applies no clearance has a path (clearanceWithoutPath = 0). The
    /// initial upper end is the smallest tension margin of start and goal (no pose of a path can have more); the
    /// first probe is the problem's own clearance, then bisection. A search that neither finds a verified path
    /// nor proves Infeasible (TIMEOUT, a path the verifier rejects) is neither bound: it is recorded and ends the
    /// bisection. The atlas is not reused between searches: the clearance c sets the barrier scale K = 1/c of the
    /// navigation constraint's equations (NavigationConstraint), so each clearance is a different manifold in
    /// ambient coordinates and the charts of one are not charts of another. Throws InputError on bad options.
    CorridorResult widestCorridor(const Problem &problem, const CorridorOptions &options = {});
}  // namespace cablenav::problem
