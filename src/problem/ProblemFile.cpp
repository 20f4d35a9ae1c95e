#include "cablenav/problem/ProblemFile.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <boost/program_options.hpp>

#include "cablenav/Errors.h"
#include "cablenav/model/Pose.h"
#include "cablenav/problem/GeometryKeys.h"
#include "cablenav/problem/TextCheck.h"

namespace po = boost::program_options;

namespace cablenav::problem
{
    std::string toString(MotionType m)
    {
        switch (m)
        {
            case MotionType::Free:
                return "free";
            case MotionType::Slice:
                return "slice";
            case MotionType::Sphere:
                return "sphere";
        }
        return "?";
    }

    unsigned int Problem::motionDimension() const
    {
        switch (motion)
        {
            case MotionType::Free:
                return 6;
            case MotionType::Slice:
                return 6 - static_cast<unsigned int>(std::count(fixed.begin(), fixed.end(), true));
            case MotionType::Sphere:
                return sphere.torsionFree ? 3 : 2;
        }
        return 6;
    }

    const std::vector<std::string> &problemKeys()
    {
        static const std::vector<std::string> keys = [] {
            std::vector<std::string> k{"name",           "units",           "orientation",     "limits.length",
                                       "limits.tension", "load.wrench",     "load.point",      "load.shape",
                                       "contact.wrench", "contact.shape",   "start",           "goal",
                                       "start.lambda",   "goal.lambda",     "motion",          "slice.fixed",
                                       "sphere.center",  "sphere.radius",   "sphere.torsion",  "cost",
                                       "manifold",       "clearance.tension", "clearance.length"};
            for (int i = 1; i <= 6; ++i)
            {
                k.push_back("robot.a" + std::to_string(i));
                k.push_back("robot.b" + std::to_string(i));
                k.push_back("limits.length." + std::to_string(i));
                k.push_back("limits.tension." + std::to_string(i));
            }
            return k;
        }();
        return keys;
    }

    std::vector<double> parseNumbers(const std::string &text, const std::string &file, const std::string &key,
                                     const std::vector<std::size_t> &counts)
    {
        std::vector<double> values;
        std::istringstream in(text);
        std::string tok;
        auto expected = [&] {
            std::ostringstream s;
            for (std::size_t i = 0; i < counts.size(); ++i)
                s << (i == 0 ? "" : (i + 1 == counts.size() ? " or " : ", ")) << counts[i];
            s << (counts.size() == 1 && counts[0] == 1 ? " number" : " numbers");
            return s.str();
        };
        while (in >> tok)
        {
            errno = 0;
            char *end = nullptr;
            const double v = std::strtod(tok.c_str(), &end);
            if (end == tok.c_str() || end != tok.c_str() + tok.size() || errno == ERANGE || !std::isfinite(v))
                throw ProblemFileError(file, key, "expected " + expected() + ", got \"" + text + "\" (\"" + tok +
                                                      "\" is not a finite number)");
            values.push_back(v);
        }
        if (std::find(counts.begin(), counts.end(), values.size()) == counts.end())
            throw ProblemFileError(file, key, "expected " + expected() + ", got \"" + text + "\"");
        return values;
    }

    namespace
    {
        std::string trim(const std::string &s)
        {
            const auto b = s.find_first_not_of(" \t\r\n");
            if (b == std::string::npos)
                return "";
            const auto e = s.find_last_not_of(" \t\r\n");
            return s.substr(b, e - b + 1);
        }

        /// strip ';' and '#' comments, check the line syntax ourselves (boost's errors carry no line
        /// number), and hand boost::program_options the cleaned text.
        std::string cleanText(std::istream &in, const std::string &file)
        {
            std::ostringstream out;
            std::string line;
            int lineNo = 0;
            while (std::getline(in, line))
            {
                ++lineNo;
                if (!isValidUtf8(line))
                    throw ProblemFileError(file, "", "line " + std::to_string(lineNo) +
                                                         ": not UTF-8 text (expected an INI file: [section] and "
                                                         "\"key = value\" lines)");
                const auto c = line.find_first_of(";#");
                if (c != std::string::npos)
                    line = line.substr(0, c);
                line = trim(line);
                if (line.empty())
                    continue;
                if (line.front() == '[')
                {
                    if (line.back() != ']' || line.size() < 3)
                        throw ProblemFileError(file, "", "line " + std::to_string(lineNo) +
                                                             ": expected a section header like [problem], got \"" +
                                                             line + "\"");
                }
                else
                {
                    const auto eq = line.find('=');
                    if (eq == std::string::npos || trim(line.substr(0, eq)).empty())
                        throw ProblemFileError(file, "", "line " + std::to_string(lineNo) +
                                                             ": expected \"key = value\", got \"" + line + "\"");
                }
                out << line << '\n';
            }
            return out.str();
        }

        class Reader
        {
        public:
            Reader(std::map<std::string, std::string> keys, std::string file)
              : keys_(std::move(keys)), file_(std::move(file))
            {
            }
            bool has(const std::string &k) const
            {
                return keys_.count(k) != 0;
            }
            const std::string &str(const std::string &k) const
            {
                auto it = keys_.find(k);
                if (it == keys_.end())
                    throw ProblemFileError(file_, k, "missing key (expected in section [problem])");
                return it->second;
            }
            std::string str(const std::string &k, const std::string &def) const
            {
                return has(k) ? str(k) : def;
            }
            std::vector<double> nums(const std::string &k, const std::vector<std::size_t> &counts) const
            {
                return parseNumbers(str(k), file_, k, counts);
            }
            double num(const std::string &k) const
            {
                return nums(k, {1})[0];
            }
            Vec3 vec3(const std::string &k) const
            {
                const auto v = nums(k, {3});
                return Vec3(v[0], v[1], v[2]);
            }
            Pose pose(const std::string &k) const
            {
                const auto v = nums(k, {6});
                Pose q;
                for (int j = 0; j < 6; ++j)
                    q[j] = v[j];
                if (q[4] < 0 && q[4] > -1e-9)
                    q[4] = 0;  // rounding of a decimal 0
                if (q[4] > M_PI && q[4] < M_PI + 1e-9)
                    q[4] = M_PI;
                if (q[4] < 0 || q[4] > M_PI)
                    throw ProblemFileError(file_, k, "expected theta (5th number) in [0, pi], got " +
                                                         std::to_string(q[4]));
                return q;
            }
            Mat6 shape(const std::string &k) const
            {
                const auto v = nums(k, {1, 6, 36});
                Mat6 E = Mat6::Zero();
                if (v.size() == 1)
                    E.diagonal().setConstant(v[0]);
                else if (v.size() == 6)
                    for (int i = 0; i < 6; ++i)
                        E(i, i) = v[i];
                else
                    for (int i = 0; i < 36; ++i)
                        E(i / 6, i % 6) = v[i];
                if (!model::isSymmetricPositiveDefinite(E))
                    throw ProblemFileError(file_, k,
                                           "expected a symmetric positive-definite shape (1 number s > 0 for s*I, 6 "
                                           "positive diagonal entries, or 36 numbers row-major), got \"" +
                                               str(k) + "\"");
                return E;
            }
            template <class T>
            T choice(const std::string &k, const std::string &def, const std::vector<std::pair<std::string, T>> &opts) const
            {
                const std::string v = str(k, def);
                std::string list;
                for (const auto &o : opts)
                {
                    if (o.first == v)
                        return o.second;
                    list += (list.empty() ? "" : " | ") + o.first;
                }
                throw ProblemFileError(file_, k, "expected one of " + list + ", got \"" + v + "\"");
            }
            const std::string &file() const
            {
                return file_;
            }

        private:
            std::map<std::string, std::string> keys_;
            std::string file_;
        };

        void limitsFor(const Reader &r, const std::string &base, Vec6 &lo, Vec6 &hi)
        {
            const auto all = r.nums(base, {2});
            for (int i = 0; i < 6; ++i)
            {
                const std::string k = base + "." + std::to_string(i + 1);
                const auto v = r.has(k) ? r.nums(k, {2}) : all;
                const std::string why = model::limitIntervalError(v[0], v[1], true);
                if (!why.empty())
                    throw ProblemFileError(r.file(), r.has(k) ? k : base,
                                           why + ", got \"" + r.str(r.has(k) ? k : base) + "\"");
                lo[i] = v[0];
                hi[i] = v[1];
            }
        }
    }  // namespace

    std::vector<std::pair<std::string, std::string>> readIni(std::istream &in, const std::string &file)
    {
        const std::string text = cleanText(in, file);
        std::istringstream clean(text);
        po::parsed_options parsed(nullptr);
        try
        {
            po::options_description none;
            parsed = po::parse_config_file(clean, none, true);
        }
        catch (const std::exception &e)
        {
            throw ProblemFileError(file, "", std::string("cannot parse: ") + e.what());
        }
        std::vector<std::pair<std::string, std::string>> out;
        for (const auto &o : parsed.options)
            out.emplace_back(o.string_key, o.value.empty() ? std::string() : trim(o.value.front()));
        return out;
    }

    Problem parseProblem(std::istream &in, const std::string &file)
    {
        const auto entries = readIni(in, file);
        Problem pb;
        pb.file = file;
        std::map<std::string, std::string> keys;
        const std::set<std::string> known(problemKeys().begin(), problemKeys().end());
        for (const auto &[fullKey, v] : entries)
        {
            std::string k = fullKey;
            std::string section;
            const bool inProblem = k.rfind("problem.", 0) == 0;
            if (inProblem)
                k = k.substr(8);
            else if (known.count(k) == 0 && !isGeometryKey(k) && k.find('.') != std::string::npos)
                section = k.substr(0, k.find('.'));
            if (section.empty())
            {
                if (known.count(k) == 0 && !isGeometryKey(k))
                    throw ProblemFileError(file, k, "unknown key in [problem] (see the README for the key list)");
                if (keys.count(k))
                    throw ProblemFileError(file, k, "given twice");
                keys[k] = v;
            }
            else
            {
                if (pb.sections.count(fullKey))
                    throw ProblemFileError(file, fullKey, "given twice");
                pb.sections[fullKey] = v;
                pb.sectionList.emplace_back(fullKey, v);
            }
        }
        if (keys.empty())
            throw ProblemFileError(file, "", "no [problem] section (expected robot.a1 ... goal keys)");
        pb.keys = keys;
        Reader r(keys, file);

        pb.name = r.str("name", file);
        pb.units = r.choice<std::string>("units", "mm", {{"mm", "mm"}, {"m", "m"}});
        const auto orientation = r.choice<model::Orientation>(
            "orientation", "tilt-torsion",
            {{"tilt-torsion", model::Orientation::TiltTorsion}, {"zyz", model::Orientation::ZYZ}});

        std::array<Vec3, 6> a, b;
        for (int i = 0; i < 6; ++i)
        {
            a[i] = r.vec3("robot.a" + std::to_string(i + 1));
            b[i] = r.vec3("robot.b" + std::to_string(i + 1));
        }
        model::CableLimits limits;
        limitsFor(r, "limits.length", limits.lengthLo, limits.lengthHi);
        limitsFor(r, "limits.tension", limits.tensionLo, limits.tensionHi);

        model::WrenchEllipsoid load;
        const auto w = r.nums("load.wrench", {6});
        for (int i = 0; i < 6; ++i)
            load.center[i] = w[i];
        load.shape = r.shape("load.shape");
        const Vec3 g = r.has("load.point") ? r.vec3("load.point") : Vec3::Zero();
        std::optional<model::WrenchEllipsoid> contact;
        if (r.has("contact.wrench") || r.has("contact.shape"))
        {
            model::WrenchEllipsoid c;
            const auto cw = r.nums("contact.wrench", {6});
            for (int i = 0; i < 6; ++i)
                c.center[i] = cw[i];
            c.shape = r.shape("contact.shape");
            contact = c;
        }
        try
        {
            pb.model = std::make_shared<model::HexapodModel>(a, b, limits, orientation, load, g, contact);
        }
        catch (const InputError &e)
        {
            throw ProblemFileError(file, "", e.what());
        }

        pb.motion = r.choice<MotionType>("motion", "free",
                                         {{"free", MotionType::Free},
                                          {"slice", MotionType::Slice},
                                          {"sphere", MotionType::Sphere}});
        pb.cost = r.choice<CostType>(
            "cost", pb.motion == MotionType::Sphere ? "great-circle" : "so3",
            {{"so3", CostType::SO3}, {"euclidean", CostType::Euclidean}, {"great-circle", CostType::GreatCircle}});
        if (pb.motion == MotionType::Slice)
        {
            std::istringstream s(r.str("slice.fixed"));
            std::string name;
            while (s >> name)
            {
                const int j = model::poseCoordinateIndex(name);
                if (j < 0)
                    throw ProblemFileError(file, "slice.fixed",
                                           "expected pose coordinate names among x y z phi theta sigma, got \"" +
                                               name + "\"");
                pb.fixed[j] = true;
            }
            if (pb.motionDimension() == 0 || pb.motionDimension() == 6)
                throw ProblemFileError(file, "slice.fixed",
                                       "expected 1 to 5 fixed coordinates among x y z phi theta sigma, got \"" +
                                           r.str("slice.fixed") + "\"");
        }
        if (pb.motion == MotionType::Sphere)
        {
            pb.sphere.center = r.vec3("sphere.center");
            pb.sphere.radius = r.num("sphere.radius");
            if (!(pb.sphere.radius > 0))
                throw ProblemFileError(file, "sphere.radius", "expected a positive radius, got \"" +
                                                                  r.str("sphere.radius") + "\"");
            pb.sphere.torsionFree =
                r.choice<bool>("sphere.torsion", "fixed", {{"fixed", false}, {"free", true}});
        }
        else if (pb.cost == CostType::GreatCircle)
            throw ProblemFileError(file, "cost", "great-circle needs motion = sphere");

        auto endpoint = [&](const std::string &k) {
            const std::string lk = k + ".lambda";
            if (r.has(lk))
            {
                if (pb.motion != MotionType::Sphere)
                    throw ProblemFileError(file, lk, "only meaningful with motion = sphere");
                if (r.has(k))
                    throw ProblemFileError(file, k, "give either " + k + " or " + lk + ", not both");
                const auto l = r.nums(lk, {2, 3});
                if (l.size() == 3 && !pb.sphere.torsionFree)
                    throw ProblemFileError(file, lk, "expected 2 numbers (alpha1 alpha2) with sphere.torsion = fixed");
                return pb.sphere.canonicalPose(l[0], l[1], l.size() == 3 ? l[2] : 0.0);
            }
            if (!r.has(k))
                throw ProblemFileError(file, k,
                                       "missing key (expected 6 numbers x y z phi theta sigma" +
                                           std::string(pb.motion == MotionType::Sphere ? ", or " + lk + " = a1 a2" : "") +
                                           ")");
            return r.pose(k);
        };
        pb.start = endpoint("start");
        pb.goal = endpoint("goal");

        if (r.has("manifold"))
            pb.manifold = r.choice<std::string>("manifold", "", {{"full", "full"}, {"reduced", "reduced"}});
        for (const char *k : {"clearance.tension", "clearance.length"})
            if (r.has(k))
            {
                const double v = r.num(k);
                if (v < 0)
                    throw ProblemFileError(file, k, "expected a number >= 0, got \"" + r.str(k) + "\"");
                (std::string(k) == "clearance.tension" ? pb.clearanceTension : pb.clearanceLength) = v;
            }
        pb.geometry = parseGeometry(keys, file);
        if (pb.geometry)
        {
            try
            {
                pb.collision = std::make_shared<collision::CollisionChecker>(pb.model, *pb.geometry);
            }
            catch (const InputError &e)
            {
                const std::string m = e.what();  // "what: expected ..."
                throw ProblemFileError(file, keys.count("collision.anchor_exclusion") ? "collision.anchor_exclusion" : "cable.radius",
                                       m.substr(m.find(": ") == std::string::npos ? 0 : m.find(": ") + 2));
            }
        }
        return pb;
    }

    Problem loadBenchmarkConfig(const std::string &path)
    {
        std::ifstream in(path);
        if (!in || std::filesystem::is_directory(path))
            throw ProblemFileError(path, "", "cannot open the file (expected a readable benchmark configuration)");
        const auto entries = readIni(in, path);
        std::string problemRef;
        bool hasProblemKeys = false;
        for (const auto &[k, v] : entries)
        {
            if (k == "benchmark.problem")
                problemRef = v;
            else if (k.rfind("problem.", 0) == 0 || k.find('.') == std::string::npos)
                hasProblemKeys = true;
        }
        if (problemRef.empty())
            return loadProblem(path);
        if (hasProblemKeys)
            throw ProblemFileError(path, "benchmark.problem", "give either a [problem] section or benchmark.problem, not both");
        // the problem file, relative to the configuration's folder
        std::string ref = problemRef;
        if (!ref.empty() && ref.front() != '/')
        {
            const auto slash = path.find_last_of('/');
            if (slash != std::string::npos)
                ref = path.substr(0, slash + 1) + ref;
        }
        std::ifstream pin(ref);
        if (!pin || std::filesystem::is_directory(ref))
            throw ProblemFileError(path, "benchmark.problem", "cannot open the problem file \"" + ref + "\"");
        Problem pb = parseProblem(pin, ref);
        pb.configFile = path;
        for (const auto &[k, v] : entries)
        {
            pb.sections[k] = v;
            pb.sectionList.emplace_back(k, v);
        }
        return pb;
    }

    Problem loadProblem(const std::string &path)
    {
        std::ifstream in(path);
        if (!in || std::filesystem::is_directory(path))
            throw ProblemFileError(path, "", "cannot open the file (expected a readable problem file)");
        return parseProblem(in, path);
    }
}  // namespace cablenav::problem
