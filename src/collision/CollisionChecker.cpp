#include "cablenav/collision/CollisionChecker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>

#include "cablenav/Errors.h"
#include "cablenav/model/Pose.h"

namespace cablenav::collision
{
    namespace
    {
        using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;

        GeometryPtr makePrimitive(const Shape &s);

        /// the FCL geometry with its local bounding box and sphere (aabb_center, aabb_radius) computed
        GeometryPtr makeGeometry(const Shape &s)
        {
            GeometryPtr g = makePrimitive(s);
            g->computeLocalAABB();
            return g;
        }

        GeometryPtr makePrimitive(const Shape &s)
        {
            switch (s.kind)
            {
                case Shape::Kind::Box:
                    return std::make_shared<fcl::Boxd>(s.size[0], s.size[1], s.size[2]);
                case Shape::Kind::Sphere:
                    return std::make_shared<fcl::Sphered>(s.size[0]);
                case Shape::Kind::Cylinder:
                    return std::make_shared<fcl::Cylinderd>(s.size[0], s.size[1]);
                case Shape::Kind::Mesh:
                {
                    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
                    std::vector<fcl::Triangle> tris;
                    tris.reserve(s.mesh->triangles.size());
                    for (const auto &t : s.mesh->triangles)
                        tris.emplace_back(t[0], t[1], t[2]);
                    model->beginModel();
                    model->addSubModel(s.mesh->vertices, tris);
                    model->endModel();
                    model->computeLocalAABB();
                    return model;
                }
            }
            return nullptr;
        }

        /// body indices: 0 platform, 1..6 cables, 7.. obstacles
        constexpr int platformBody = 0;
        constexpr int firstObstacle = 1 + numCables;

        Pose poseDifference(const Pose &q0, const Pose &q1)
        {
            Pose d = q1 - q0;
            d[3] = model::wrapAngle(d[3]);
            d[5] = model::wrapAngle(d[5]);
            return d;
        }
    }  // namespace

    struct CollisionChecker::Impl
    {
        /// a checked pair; for cables, which ends are cut by the anchor exclusion
        struct Pair
        {
            int a, b;
            bool cutBaseA = false, cutPlatformA = false, cutBaseB = false, cutPlatformB = false;
            /// two cables whose shared anchor is one point: their cut pieces are rays from it, whose distance
            /// 2δ·sin(α/2) − 2r depends on the angle α between them only
            bool coincident = false;
        };

        std::vector<GeometryPtr> obstacleGeometry;
        std::vector<fcl::Transform3d> obstacleTransform;
        GeometryPtr platformGeometry;
        std::vector<Pair> pairs;
        std::array<double, numCables> anchorRadius{};  // |b_i|
        std::vector<std::string> bodyNames;

        /// per-pose scratch: world transform of the platform and cable end points
        struct Frame
        {
            fcl::Transform3d platform;
            std::array<Vec3, numCables> base, end;
        };
    };

    CollisionChecker::CollisionChecker(std::shared_ptr<const model::HexapodModel> model, SceneGeometry geometry)
      : model_(std::move(model)), geometry_(std::move(geometry)), impl_(std::make_unique<Impl>())
    {
        const double L = model_->characteristicLength();
        const double r = geometry_.cableRadius;
        if (!(r >= 0) || !std::isfinite(r))
            throw InputError("cable radius: expected a number >= 0, got " + std::to_string(r));
        const double lengthLo = model_->limits().lengthLo.minCoeff();
        if (geometry_.anchorExclusion >= 0)
            exclusion_ = geometry_.anchorExclusion;
        else
            exclusion_ = std::max(magic::anchorExclusionRadii * r,
                                  magic::anchorExclusionFraction * (lengthLo > 0 ? lengthLo : L));
        if (lengthLo > 0 && !(2 * exclusion_ < lengthLo))
            throw InputError("anchor exclusion: expected less than half the smallest lower cable length limit (" +
                             std::to_string(lengthLo) + "), got " + std::to_string(exclusion_));
        contactTol_ = (magic::contactTolerance + magic::distanceSafety) * L;
        safety_ = magic::distanceSafety * L;

        auto &im = *impl_;
        im.bodyNames.push_back("platform");
        for (int i = 0; i < numCables; ++i)
        {
            im.bodyNames.push_back("cable " + std::to_string(i + 1));
            im.anchorRadius[i] = model_->platform()[i].norm();
        }
        for (const auto &o : geometry_.obstacles)
        {
            im.bodyNames.push_back("obstacle " + o.name);
            im.obstacleGeometry.push_back(makeGeometry(o.shape));
            fcl::Transform3d tf = fcl::Transform3d::Identity();
            tf.linear() = o.shape.placement.linear();
            tf.translation() = o.shape.placement.translation();
            im.obstacleTransform.push_back(tf);
        }
        rho_ = 0;
        if (geometry_.platform)
        {
            im.platformGeometry = makeGeometry(*geometry_.platform);
            rho_ = geometry_.platform->maxDistanceFromOrigin();
        }
        for (int i = 0; i < numCables; ++i)
            rho_ = std::max(rho_, im.anchorRadius[i]);

        const int nObs = static_cast<int>(geometry_.obstacles.size());
        if (im.platformGeometry)
            for (int j = 0; j < nObs; ++j)
                im.pairs.push_back({platformBody, firstObstacle + j});
        for (int i = 0; i < numCables; ++i)
            for (int j = 0; j < nObs; ++j)
                im.pairs.push_back({1 + i, firstObstacle + j});
        if (geometry_.cableCable)
        {
            const double shared = 2 * r + magic::sharedAnchorTolerance * L;
            const auto &a = model_->base();
            const auto &b = model_->platform();
            for (int i = 0; i < numCables; ++i)
                for (int k = i + 1; k < numCables; ++k)
                {
                    const bool sb = (a[i] - a[k]).norm() < shared, sp = (b[i] - b[k]).norm() < shared;
                    if (sb && sp)
                        continue;  // the same cable twice: no interference can be defined
                    Impl::Pair p{1 + i, 1 + k};
                    p.cutBaseA = p.cutBaseB = sb;
                    p.cutPlatformA = p.cutPlatformB = sp;
                    const double same = magic::sharedAnchorTolerance * L;
                    p.coincident = (sb && (a[i] - a[k]).norm() <= same) || (sp && (b[i] - b[k]).norm() <= same);
                    im.pairs.push_back(p);
                }
        }
        if (geometry_.cablePlatform && im.platformGeometry)
            for (int i = 0; i < numCables; ++i)
            {
                Impl::Pair p{1 + i, platformBody};
                p.cutPlatformA = true;
                im.pairs.push_back(p);
            }
    }

    CollisionChecker::~CollisionChecker() = default;

    std::size_t CollisionChecker::pairCount() const
    {
        return impl_->pairs.size();
    }

    std::vector<std::string> CollisionChecker::pairNames() const
    {
        std::vector<std::string> out;
        for (const auto &p : impl_->pairs)
            out.push_back(impl_->bodyNames[p.a] + " | " + impl_->bodyNames[p.b]);
        return out;
    }

    void CollisionChecker::cableEnds(const Pose &q, int i, Vec3 &base, Vec3 &platform) const
    {
        const Mat3 R = model::rotation(model_->orientation(), q[3], q[4], q[5]);
        base = model_->base()[i];
        platform = q.head<3>() + R * model_->platform()[i];
    }

    double CollisionChecker::angularSpeedBound(model::Orientation o, double dphi, double dtheta, double dsigma)
    {
        if (o == model::Orientation::TiltTorsion)
            return std::abs(dphi) + std::abs(dtheta) + std::abs(dsigma - dphi);
        return std::abs(dphi) + std::abs(dtheta) + std::abs(dsigma);
    }

    namespace
    {
        /// FCL distance of one pair at a frame (raw, before the safety margin); +inf for an empty cable piece is
        /// never returned: an empty piece is reported as contact (-1) by the caller's check of \p empty.
        template <class Im, class Frame, class Pair>
        double pairDistance(const Im &im, const SceneGeometry &g, double exclusion, const Frame &f, const Pair &p,
                            bool &empty)
        {
            empty = false;
            struct Body
            {
                const fcl::CollisionGeometryd *geom;
                fcl::Transform3d tf;
            };
            fcl::Capsuled capA(g.cableRadius, 1.0), capB(g.cableRadius, 1.0);
            auto body = [&](int idx, bool cutBase, bool cutPlatform, fcl::Capsuled &cap) -> Body {
                if (idx == platformBody)
                    return {im.platformGeometry.get(), f.platform};
                if (idx >= firstObstacle)
                    return {im.obstacleGeometry[idx - firstObstacle].get(), im.obstacleTransform[idx - firstObstacle]};
                const int i = idx - 1;
                const Vec3 d = f.end[i] - f.base[i];
                const double len = d.norm();
                const double s0 = cutBase ? exclusion : 0.0, s1 = len - (cutPlatform ? exclusion : 0.0);
                if (!(s1 > s0) || !(len > 0))
                {
                    empty = true;
                    return {nullptr, fcl::Transform3d::Identity()};
                }
                const Vec3 u = d / len;
                cap.lz = s1 - s0;
                cap.computeLocalAABB();
                fcl::Transform3d tf = fcl::Transform3d::Identity();
                tf.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), u).toRotationMatrix();
                tf.translation() = f.base[i] + 0.5 * (s0 + s1) * u;
                return {&cap, tf};
            };
            const Body A = body(p.a, p.cutBaseA, p.cutPlatformA, capA);
            if (empty)
                return -1;
            const Body B = body(p.b, p.cutBaseB, p.cutPlatformB, capB);
            if (empty)
                return -1;
            fcl::DistanceRequestd req;
            fcl::DistanceResultd res;
            return fcl::distance(A.geom, A.tf, B.geom, B.tf, req, res);
        }
    }  // namespace

    namespace
    {
        double pointSegmentDistance(const Vec3 &x, const Vec3 &p0, const Vec3 &p1)
        {
            const Vec3 d = p1 - p0;
            const double dd = d.squaredNorm();
            const double t = dd > 0 ? std::clamp((x - p0).dot(d) / dd, 0.0, 1.0) : 0.0;
            return (x - (p0 + t * d)).norm();
        }

        /// The bodies at pose q: the platform's placement, each cable's base and platform end (base frame).
        template <class Frame>
        void setFrame(const model::HexapodModel &model, const SceneGeometry &g, const Pose &q, Frame &f)
        {
            const Mat3 R = model::rotation(model.orientation(), q[3], q[4], q[5]);
            f.platform = fcl::Transform3d::Identity();
            if (g.platform)
            {
                f.platform.linear() = R * g.platform->placement.linear();
                f.platform.translation() = q.head<3>() + R * g.platform->placement.translation();
            }
            for (int i = 0; i < numCables; ++i)
            {
                f.base[i] = model.base()[i];
                f.end[i] = q.head<3>() + R * model.platform()[i];
            }
        }

        /// A lower bound of a pair's distance from bounding spheres (FCL's local bounding sphere of the rigid
        /// bodies, aabb_center / aabb_radius) without a narrow-phase query; -inf for cable pairs.
        template <class Im, class Frame, class Pair>
        double pairLowerBound(const Im &im, const SceneGeometry &g, const Frame &f, const Pair &p)
        {
            auto sphere = [&](int idx, Vec3 &c, double &r) {
                if (idx == platformBody)
                {
                    c = f.platform * im.platformGeometry->aabb_center;
                    r = im.platformGeometry->aabb_radius;
                    return true;
                }
                if (idx >= firstObstacle)
                {
                    const auto &geom = *im.obstacleGeometry[idx - firstObstacle];
                    c = im.obstacleTransform[idx - firstObstacle] * geom.aabb_center;
                    r = geom.aabb_radius;
                    return true;
                }
                return false;
            };
            Vec3 ca, cb;
            double ra = 0, rb = 0;
            const bool sa = sphere(p.a, ca, ra), sb = sphere(p.b, cb, rb);
            if (sa && sb)
                return (ca - cb).norm() - ra - rb;
            if (sa || sb)
            {
                // the whole cable (a superset of its piece) against the sphere
                const int i = (sa ? p.b : p.a) - 1;
                return pointSegmentDistance(sa ? ca : cb, f.base[i], f.end[i]) - (sa ? ra : rb) - g.cableRadius;
            }
            return -std::numeric_limits<double>::infinity();
        }
    }  // namespace

    PoseCollision CollisionChecker::checkPose(const Pose &q, bool stopAtContact) const
    {
        const auto &im = *impl_;
        Impl::Frame f;
        setFrame(*model_, geometry_, q, f);
        PoseCollision r;
        r.distance = std::numeric_limits<double>::infinity();
        for (const auto &p : im.pairs)
        {
            if (stopAtContact && pairLowerBound(im, geometry_, f, p) > contactTol_)
                continue;  // cannot be in contact
            bool empty = false;
            const double d = pairDistance(im, geometry_, exclusion_, f, p, empty);
            ++r.queries;
            const bool contact = empty || d <= contactTol_;
            if (d < r.distance || (contact && !r.collides))
            {
                if (!r.collides || contact)
                {
                    r.distance = std::min(d, r.distance);
                    r.bodyA = im.bodyNames[p.a];
                    r.bodyB = im.bodyNames[p.b];
                }
            }
            if (contact)
            {
                r.collides = true;
                if (stopAtContact)
                    return r;
            }
        }
        return r;
    }

    std::vector<double> CollisionChecker::pairDistances(const Pose &q) const
    {
        const auto &im = *impl_;
        Impl::Frame f;
        setFrame(*model_, geometry_, q, f);
        std::vector<double> out;
        for (const auto &p : im.pairs)
        {
            bool empty = false;
            const double d = pairDistance(im, geometry_, exclusion_, f, p, empty);
            out.push_back(empty ? -1.0 : d);
        }
        return out;
    }

    MotionCollision CollisionChecker::checkPoses(const Pose &q0, const Pose &q1) const
    {
        const Pose dq = poseDifference(q0, q1);
        const double v = dq.head<3>().norm();
        const double w = angularSpeedBound(model_->orientation(), dq[3], dq[4], dq[5]);
        return checkCurve([&](double t) -> Pose { return q0 + t * dq; }, v, w);
    }

    MotionCollision CollisionChecker::checkCurve(const std::function<Pose(double)> &curve, double v, double w) const
    {
        const auto &im = *impl_;
        const std::size_t n = im.pairs.size();
        MotionCollision r;
        r.minDistance = std::numeric_limits<double>::infinity();
        if (n == 0)
            return r;
        if (!(v >= 0) || !(w >= 0) || !std::isfinite(v) || !std::isfinite(w))
            throw InputError("collision motion check: expected finite speed bounds >= 0");
        // how fast each pair's distance can shrink, per unit t: the sum of its bodies' point-speed bounds
        auto bodySpeed = [&](int idx, bool cut) {
            if (idx == platformBody)
                return v + rho_ * w;
            if (idx >= firstObstacle)
                return 0.0;
            return (cut ? 3.0 : 1.0) * (v + im.anchorRadius[idx - 1] * w);
        };
        std::vector<double> rate(n), lb(n, -std::numeric_limits<double>::infinity());
        // cable lengths bounded below over the whole motion (from its start)
        std::array<double, numCables> lengthMin{};
        {
            const Pose q0 = curve(0.0);
            const Mat3 R = model::rotation(model_->orientation(), q0[3], q0[4], q0[5]);
            for (int i = 0; i < numCables; ++i)
                lengthMin[i] = (q0.head<3>() + R * model_->platform()[i] - model_->base()[i]).norm() -
                               (v + im.anchorRadius[i] * w);
        }
        for (std::size_t k = 0; k < n; ++k)
        {
            const auto &p = im.pairs[k];
            rate[k] = bodySpeed(p.a, p.cutBaseA || p.cutPlatformA) + bodySpeed(p.b, p.cutBaseB || p.cutPlatformB);
            const int i = p.a - 1, j = p.b - 1;
            if (p.coincident && lengthMin[i] > 2 * exclusion_ && lengthMin[j] > 2 * exclusion_)
            {
                // d = 2δ sin(α/2) − 2r changes by at most δ |Δα|; the direction of a cable of length >= Lmin whose
                // moving end moves by B turns by at most asin(B / Lmin) <= (π/2) B / Lmin
                const double ci = v + im.anchorRadius[i] * w, cj = v + im.anchorRadius[j] * w;
                rate[k] = std::min(rate[k], exclusion_ * 0.5 * M_PI * (ci / lengthMin[i] + cj / lengthMin[j]));
            }
        }
        // every step keeps each pair at least this far apart (> 0, so that no contact is possible in the step).
        // After a recomputation lb = d - safety > contactTol - safety > margin. Steps towards a contact keep the
        // distance above margin + safety, which is below contactTol: the advancement reaches the contact
        // threshold in finitely many steps instead of converging to it (Zeno)
        const double margin = 0.5 * (contactTol_ - safety_);
        double t = 0;
        Impl::Frame f;
        while (true)
        {
            const Pose q = curve(t);
            ++r.steps;
            bool frameReady = false;
            double h = 1.0 - t;
            for (std::size_t k = 0; k < n; ++k)
            {
                // recompute where the carried lower bound might not last for the rest of the motion
                if (!(lb[k] - margin > rate[k] * (1.0 - t)))
                {
                    if (!frameReady)
                    {
                        setFrame(*model_, geometry_, q, f);
                        frameReady = true;
                    }
                    // a bounding-sphere bound that lasts for the rest of the motion spares the FCL query
                    const double cheap = pairLowerBound(im, geometry_, f, im.pairs[k]);
                    if (cheap - safety_ - margin > rate[k] * (1.0 - t))
                    {
                        lb[k] = cheap - safety_;
                        if (rate[k] > 0)
                            h = std::min(h, (lb[k] - margin) / rate[k]);
                        continue;
                    }
                    bool empty = false;
                    const double d = pairDistance(im, geometry_, exclusion_, f, im.pairs[k], empty);
                    ++r.queries;
                    r.minDistance = std::min(r.minDistance, empty ? -1.0 : d);
                    if (empty || d <= contactTol_)
                    {
                        r.valid = false;
                        r.at = t;
                        r.pose = q;
                        r.bodyA = im.bodyNames[im.pairs[k].a];
                        r.bodyB = im.bodyNames[im.pairs[k].b];
                        if (empty)
                            r.bodyB += " (cable shorter than its anchor exclusions)";
                        return r;
                    }
                    lb[k] = d - safety_;
                }
                if (rate[k] > 0)
                    h = std::min(h, (lb[k] - margin) / rate[k]);
            }
            if (t >= 1.0)
                break;
            for (std::size_t k = 0; k < n; ++k)
                lb[k] -= rate[k] * h;
            t = (h >= 1.0 - t) ? 1.0 : t + h;
            if (t >= 1.0)
                break;
            if (r.steps >= magic::maxAdvancementSteps)
            {
                r.valid = false;
                r.undecided = true;
                r.at = t;
                r.pose = curve(t);
                return r;
            }
        }
        return r;
    }

    std::string MotionCollision::describe() const
    {
        if (valid)
            return "";
        std::ostringstream s;
        if (undecided)
            s << "collision check undecided (step limit) at t = " << at;
        else
            s << bodyA << " and " << bodyB << " in contact at t = " << at;
        s << ", pose (" << pose.transpose() << ")";
        return s.str();
    }
}  // namespace cablenav::collision
