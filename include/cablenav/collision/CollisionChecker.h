#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cablenav/collision/SceneGeometry.h"
#include "cablenav/model/HexapodModel.h"
#include "cablenav/model/Types.h"

namespace cablenav::collision
{
    namespace magic
    {
        /// default anchor exclusion, as a multiple of the cable radius ...
        constexpr double anchorExclusionRadii = 4.0;
        /// ... and at least this fraction of the smallest lower cable length limit (of the characteristic
        /// length when the limits start at 0)
        constexpr double anchorExclusionFraction = 0.02;
        /// two anchors closer than 2 r + this fraction of the characteristic length are one (shared) anchor
        constexpr double sharedAnchorTolerance = 1e-9;
        /// a distance below this fraction of the characteristic length counts as contact (it ends the
        /// conservative advancement, which otherwise takes ever smaller steps towards a grazing contact)
        constexpr double contactTolerance = 1e-7;
        /// subtracted from every FCL distance (fraction of the characteristic length) before it is used as a
        /// lower bound: FCL's GJK stops at an absolute tolerance of 1e-6 and may overestimate by that much
        constexpr double distanceSafety = 1e-6;
        /// conservative advancement gives up (the motion counts as not proven collision-free) after this many
        /// steps on one motion
        constexpr std::size_t maxAdvancementSteps = 100000;
    }  // namespace magic

    /// \brief The closest pair of bodies at a pose (or the colliding one).
    struct PoseCollision
    {
        bool collides = false;
        double distance = 0;     ///< smallest distance between two checked bodies (length unit); <= 0 in contact
        std::string bodyA, bodyB;  ///< the pair of that distance ("platform", "cable 3", "obstacle NAME")
        std::size_t queries = 0;   ///< FCL distance queries
    };

    /// \brief Result of checking a motion by conservative advancement.
    struct MotionCollision
    {
        bool valid = true;         ///< proven collision-free over the whole motion
        bool undecided = false;    ///< not valid because the step limit was reached (no contact found)
        double at = -1;            ///< motion parameter t ∈ [0, 1] of the contact (-1 if none)
        Pose pose = Pose::Zero();  ///< pose of the contact
        std::string bodyA, bodyB;  ///< bodies in contact
        double minDistance = 0;    ///< smallest distance found at the poses evaluated (length unit)
        std::size_t steps = 0;     ///< poses evaluated
        std::size_t queries = 0;   ///< FCL distance queries

        /// \brief "cable 2 and obstacle wall at t = 0.3, pose (...)", or "".
        std::string describe() const;
    };

    /// \brief Every geometry query of cablenav, with FCL: platform against obstacles, each cable (a capsule of
    /// radius r, or a segment for r = 0) against obstacles, cable against cable (pieces away from a shared
    /// anchor), cable against the platform (away from its own anchor).
    ///
    /// Motions are proven collision-free by conservative advancement: at a pose, the FCL distance d of each pair
    /// of bodies; over a step of h in the motion parameter, no point of the platform moves more than
    /// h (v + ρ ω) and no point of cable i more than h (v + |b_i| ω) (v, ω bounds of the speed of the platform
    /// origin and of the angular speed); a cable piece cut at an exclusion moves at most 3 times its
    /// platform end's bound. A pair whose distance exceeds the sum of its bodies' bounds cannot touch within
    /// the step. Steps are the largest these bounds allow; distances are lower bounds carried between steps and
    /// recomputed only where they limit the step.
    class CollisionChecker
    {
    public:
        /// \throws InputError if the anchor exclusion does not leave a piece of every cable at its lower length
        /// limit.
        CollisionChecker(std::shared_ptr<const model::HexapodModel> model, SceneGeometry geometry);
        ~CollisionChecker();
        CollisionChecker(const CollisionChecker &) = delete;
        CollisionChecker &operator=(const CollisionChecker &) = delete;

        const SceneGeometry &geometry() const
        {
            return geometry_;
        }
        const model::HexapodModel &model() const
        {
            return *model_;
        }
        /// \brief The anchor exclusion in use (length unit).
        double anchorExclusion() const
        {
            return exclusion_;
        }
        /// \brief ρ: largest distance of a point of the platform body from the platform origin (anchors included).
        double platformRadius() const
        {
            return rho_;
        }
        /// \brief Distance below which two bodies count as in contact (length unit).
        double contactTolerance() const
        {
            return contactTol_;
        }
        /// \brief Number of checked pairs of bodies.
        std::size_t pairCount() const;
        /// \brief Names of the checked pairs, "A | B".
        std::vector<std::string> pairNames() const;

        /// \brief Distances of every checked pair at a pose; the closest (or a colliding) pair is returned.
        /// \p stopAtContact: return at the first contact.
        PoseCollision checkPose(const Pose &q, bool stopAtContact = true) const;

        /// \brief Distance of every checked pair at q (same order as pairNames()), length unit.
        std::vector<double> pairDistances(const Pose &q) const;

        /// \brief The straight pose segment q0 → q1 (φ, σ the short way round) by conservative advancement.
        MotionCollision checkPoses(const Pose &q0, const Pose &q1) const;

        /// \brief A curve t ↦ q(t), t ∈ [0, 1], whose origin moves at most \p positionSpeed (length unit per unit
        /// t) and whose rotation turns at most \p angularSpeed (rad per unit t).
        MotionCollision checkCurve(const std::function<Pose(double)> &curve, double positionSpeed,
                                   double angularSpeed) const;

        /// \brief Bound of the angular speed |ω| of the platform for angle rates (φ', θ', σ') (rad per unit):
        /// tilt-torsion |φ'| + |θ'| + |σ' − φ'|, ZYZ |φ'| + |θ'| + |σ'| (ω is the sum of the three elementary
        /// rotations' rates about unit axes).
        static double angularSpeedBound(model::Orientation o, double dphi, double dtheta, double dsigma);

        /// \brief World-frame end points of cable i at pose q (base anchor, platform anchor).
        void cableEnds(const Pose &q, int i, Vec3 &base, Vec3 &platform) const;

    private:
        struct Impl;
        std::shared_ptr<const model::HexapodModel> model_;
        SceneGeometry geometry_;
        double exclusion_ = 0;
        double rho_ = 0;
        double contactTol_ = 0;
        double safety_ = 0;
        std::unique_ptr<Impl> impl_;
    };
}  // namespace cablenav::collision
