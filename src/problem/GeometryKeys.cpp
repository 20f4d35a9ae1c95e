#include "cablenav/problem/GeometryKeys.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "cablenav/Errors.h"

namespace cablenav::problem
{
    namespace
    {
        const char *const obstaclePrefix = "obstacle.";

        const char *const obstacleForms =
            "box CX CY CZ SX SY SZ [RX RY RZ] | sphere CX CY CZ R | cylinder CX CY CZ R H [RX RY RZ] | mesh PATH "
            "[SCALE]";
        const char *const platformForms = "box SX SY SZ | sphere R | cylinder R H | mesh PATH [SCALE]";

        std::vector<std::string> words(const std::string &text)
        {
            std::istringstream in(text);
            std::vector<std::string> w;
            std::string s;
            while (in >> s)
                w.push_back(s);
            return w;
        }

        double number(const std::string &tok, const std::string &file, const std::string &key, const std::string &text,
                      const std::string &form)
        {
            errno = 0;
            char *end = nullptr;
            const double v = std::strtod(tok.c_str(), &end);
            if (end == tok.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
                throw ProblemFileError(file, key, "expected \"" + form + "\", got \"" + text + "\" (\"" + tok +
                                                      "\" is not a finite number)");
            return v;
        }

        std::string folderOf(const std::string &file)
        {
            const auto slash = file.find_last_of('/');
            return slash == std::string::npos ? std::string() : file.substr(0, slash + 1);
        }

        /// \p placed: an obstacle (centre and rotation in the key) rather than the platform (sizes only)
        collision::Shape parseShape(const std::string &text, const std::string &file, const std::string &key,
                                    bool placed)
        {
            using Kind = collision::Shape::Kind;
            const auto w = words(text);
            const std::string forms = placed ? obstacleForms : platformForms;
            if (w.empty())
                throw ProblemFileError(file, key, "expected " + forms + ", got \"\"");
            collision::Shape s;
            const std::string &kind = w[0];
            if (kind == "mesh")
            {
                const std::string form = "mesh PATH [SCALE]";
                if (w.size() != 2 && w.size() != 3)
                    throw ProblemFileError(file, key, "expected \"" + form + "\", got \"" + text + "\"");
                const double scale = w.size() == 3 ? number(w[2], file, key, text, form) : 1.0;
                if (!(scale > 0))
                    throw ProblemFileError(file, key, "expected a positive SCALE in \"" + form + "\", got \"" + text + "\"");
                const std::string path = (!w[1].empty() && w[1].front() == '/') ? w[1] : folderOf(file) + w[1];
                try
                {
                    s.mesh = std::make_shared<collision::TriangleMesh>(collision::TriangleMesh::load(path, scale));
                }
                catch (const InputError &e)
                {
                    throw ProblemFileError(file, key, "expected a readable mesh file (PATH relative to the problem file): " +
                                                          std::string(e.what()));
                }
                s.kind = Kind::Mesh;
                return s;
            }
            struct Form
            {
                const char *name;
                Kind kind;
                std::size_t sizes;  // size numbers
                bool rotation;      // optional XYZ rotation (obstacles)
                const char *obstacleForm, *platformForm;
            };
            static const Form table[] = {
                {"box", Kind::Box, 3, true, "box CX CY CZ SX SY SZ [RX RY RZ]", "box SX SY SZ"},
                {"sphere", Kind::Sphere, 1, false, "sphere CX CY CZ R", "sphere R"},
                {"cylinder", Kind::Cylinder, 2, true, "cylinder CX CY CZ R H [RX RY RZ]", "cylinder R H"},
            };
            for (const Form &f : table)
            {
                if (kind != f.name)
                    continue;
                const std::string form = placed ? f.obstacleForm : f.platformForm;
                const std::size_t base = (placed ? 3 : 0) + f.sizes;
                const std::size_t given = w.size() - 1;
                if (given != base && !(placed && f.rotation && given == base + 3))
                    throw ProblemFileError(file, key, "expected \"" + form + "\" (" + std::to_string(base) +
                                                          (placed && f.rotation ? " or " + std::to_string(base + 3) : std::string()) +
                                                          " numbers after \"" + kind + "\"), got \"" + text + "\"");
                std::vector<double> v;
                for (std::size_t k = 1; k < w.size(); ++k)
                    v.push_back(number(w[k], file, key, text, form));
                s.kind = f.kind;
                const std::size_t off = placed ? 3 : 0;
                for (std::size_t k = 0; k < f.sizes; ++k)
                {
                    if (!(v[off + k] > 0))
                        throw ProblemFileError(file, key, "expected positive sizes in \"" + form + "\", got \"" + text + "\"");
                    s.size[static_cast<int>(k)] = v[off + k];
                }
                if (placed)
                {
                    s.placement.translation() = Vec3(v[0], v[1], v[2]);
                    if (given == base + 3)
                        s.placement.linear() = collision::Shape::xyzRotation(v[base], v[base + 1], v[base + 2]);
                }
                return s;
            }
            throw ProblemFileError(file, key, "expected one of " + forms + ", got \"" + text + "\" (unknown shape \"" +
                                                  kind + "\")");
        }

        bool flag(const std::string &text, const std::string &file, const std::string &key)
        {
            if (text == "true")
                return true;
            if (text == "false")
                return false;
            throw ProblemFileError(file, key, "expected true | false, got \"" + text + "\"");
        }

        double nonNegative(const std::string &text, const std::string &file, const std::string &key)
        {
            const auto w = words(text);
            if (w.size() != 1)
                throw ProblemFileError(file, key, "expected 1 number >= 0, got \"" + text + "\"");
            const double v = number(w[0], file, key, text, "1 number >= 0");
            if (!(v >= 0))
                throw ProblemFileError(file, key, "expected 1 number >= 0, got \"" + text + "\"");
            return v;
        }
    }  // namespace

    bool isGeometryKey(const std::string &key)
    {
        if (key.rfind(obstaclePrefix, 0) == 0)
            return key.size() > std::string(obstaclePrefix).size();
        return key == "platform.shape" || key == "platform.offset" || key == "cable.radius" ||
               key == "collision.cables" || key == "collision.cable_platform" || key == "collision.anchor_exclusion";
    }

    std::shared_ptr<const collision::SceneGeometry> parseGeometry(const std::map<std::string, std::string> &keys,
                                                                  const std::string &file)
    {
        bool any = false;
        for (const auto &kv : keys)
            any = any || isGeometryKey(kv.first);
        if (!any)
            return nullptr;
        auto g = std::make_shared<collision::SceneGeometry>();
        auto get = [&](const std::string &k) -> const std::string * {
            auto it = keys.find(k);
            return it == keys.end() ? nullptr : &it->second;
        };
        for (const auto &[k, v] : keys)
            if (k.rfind(obstaclePrefix, 0) == 0 && isGeometryKey(k))
                g->obstacles.push_back({k.substr(std::string(obstaclePrefix).size()), parseShape(v, file, k, true)});
        if (const auto *v = get("platform.shape"))
            g->platform = parseShape(*v, file, "platform.shape", false);
        if (const auto *v = get("platform.offset"))
        {
            if (!g->platform)
                throw ProblemFileError(file, "platform.offset", "expected together with platform.shape");
            const std::string form = "X Y Z [RX RY RZ]";
            const auto w = words(*v);
            if (w.size() != 3 && w.size() != 6)
                throw ProblemFileError(file, "platform.offset", "expected \"" + form + "\" (3 or 6 numbers), got \"" + *v + "\"");
            std::vector<double> n;
            for (const auto &t : w)
                n.push_back(number(t, file, "platform.offset", *v, form));
            g->platform->placement.translation() = Vec3(n[0], n[1], n[2]);
            if (n.size() == 6)
                g->platform->placement.linear() = collision::Shape::xyzRotation(n[3], n[4], n[5]);
        }
        if (const auto *v = get("cable.radius"))
            g->cableRadius = nonNegative(*v, file, "cable.radius");
        if (const auto *v = get("collision.cables"))
            g->cableCable = flag(*v, file, "collision.cables");
        if (const auto *v = get("collision.cable_platform"))
            g->cablePlatform = flag(*v, file, "collision.cable_platform");
        if (const auto *v = get("collision.anchor_exclusion"))
            g->anchorExclusion = nonNegative(*v, file, "collision.anchor_exclusion");
        return g;
    }
}  // namespace cablenav::problem
