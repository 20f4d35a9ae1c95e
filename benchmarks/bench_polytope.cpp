// Micro-benchmark of the chart polytope: Henderson's continuation on a flat k-dimensional manifold (R^k itself,
// so every chart's tangent space is R^k), which gives the polytope exactly the planner's workload (a new chart is
// clipped by every chart within r_i + r_j and clips them back; a chart is expanded at its open vertex of largest
// norm), run with the current Polytope and with the reference implementation (the one before its storage was
// pooled, tests/cpp/ReferencePolytope.*) in the same process. Prints per implementation the CPU time spent in clip(),
// in microseconds per chart and per clip, and the polytope memory per chart; checks that both built the same atlas.
//
//   bench_polytope [k=6] [charts=300] [repeats=3] [only=pooled|reference]   (only: for profiling one of them)
//
// Not part of `make test` (timings only).

#include "cablenav/planning/Polytope.h"

#include "../tests/cpp/ReferencePolytope.h"

#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <malloc.h>
#include <memory>
#include <string>
#include <vector>

namespace
{
    /// CPU time of this thread (the machine is shared: wall-clock time would count other processes)
    double cpuSeconds()
    {
        timespec ts;
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    }

    template <class P>
    struct Chart
    {
        Eigen::VectorXd x;
        double r;
        std::unique_ptr<P> poly;
    };

    struct Result
    {
        double clipSeconds = 0.0;
        std::size_t clips = 0, charts = 0, vertices = 0, memory = 0, memoryCompact = 0;
        double heapBytes = 0.0, heapBytesCompact = 0.0;  ///< malloc'd bytes of the whole atlas (glibc mallinfo2)
        std::vector<double> centres;  ///< all chart centres, to compare the atlases
    };

    /// bytes malloc'd by the process (small blocks in the arenas and large mmap'd ones)
    double heapInUse()
    {
        const struct mallinfo2 m = mallinfo2();
        return static_cast<double>(m.uordblks) + static_cast<double>(m.hblkhd);
    }

    template <class P>
    std::size_t memoryOf(const P &p)
    {
        if constexpr (std::is_same_v<P, cablenav::planning::Polytope>)
            return p.memoryBytes();
        else
            return 0;
    }

    template <class P>
    void compactIt(P &p)
    {
        if constexpr (std::is_same_v<P, cablenav::planning::Polytope>)
            p.compact();
    }

    template <class P>
    Result run(unsigned int k, std::size_t maxCharts)
    {
        const double heap0 = heapInUse();
        const double r = 1.0, box = 1.1;
        std::vector<Chart<P>> charts;
        Result res;
        auto clip = [&](P &p, const Eigen::VectorXd &a, double b, int id) {
            const double t0 = cpuSeconds();
            p.clip(a, b, id);
            res.clipSeconds += cpuSeconds() - t0;
            ++res.clips;
        };
        auto add = [&](const Eigen::VectorXd &x) {
            charts.push_back({x, r, std::make_unique<P>(k, box * r)});
            const int j = static_cast<int>(charts.size()) - 1;
            for (int i = 0; i < j; ++i)
            {
                const Eigen::VectorXd d = charts[i].x - x;
                if (d.norm() >= charts[i].r + r)
                    continue;
                clip(*charts[j].poly, d, 0.5 * d.squaredNorm(), i);
                const Eigen::VectorXd e = -d;
                clip(*charts[i].poly, e, 0.5 * e.squaredNorm(), j);
            }
        };
        add(Eigen::VectorXd::Zero(k));
        // breadth-first over the charts: expand a chart until it is closed, then the next one
        for (std::size_t c = 0; c < charts.size() && charts.size() < maxCharts; ++c)
        {
            std::size_t v = 0;
            while (charts.size() < maxCharts && charts[c].poly->findOpenVertex(charts[c].r, v))
            {
                const Eigen::VectorXd s = charts[c].poly->vertex(v);
                add(charts[c].x + (charts[c].r / s.norm()) * s);
                if (charts[c].poly->isVertex(v) && !charts[c].poly->isUsed(v) &&
                    charts[c].poly->vertex(v).norm() > charts[c].r)
                    charts[c].poly->markUsed(v);
            }
        }
        res.charts = charts.size();
        for (const auto &ch : charts)
        {
            res.vertices += ch.poly->numVertices();
            res.memory += memoryOf(*ch.poly);
            res.centres.insert(res.centres.end(), ch.x.data(), ch.x.data() + k);
        }
        res.heapBytes = heapInUse() - heap0;
        for (auto &ch : charts)
        {
            compactIt(*ch.poly);
            res.memoryCompact += memoryOf(*ch.poly);
        }
        res.heapBytesCompact = heapInUse() - heap0;
        return res;
    }
}  // namespace

int main(int argc, char **argv)
{
    const unsigned int k = argc > 1 ? static_cast<unsigned int>(std::atoi(argv[1])) : 6;
    const std::size_t maxCharts = argc > 2 ? static_cast<std::size_t>(std::atol(argv[2])) : 300;
    const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
    const std::string only = argc > 4 ? argv[4] : "";
    if (!only.empty() && only != "pooled" && only != "reference")
    {
        std::fprintf(stderr, "bench_polytope: only: expected pooled or reference\n");
        return 2;
    }
    if (!only.empty())
    {
        const Result r = only == "pooled" ? run<cablenav::planning::Polytope>(k, maxCharts)
                                          : run<cablenav::reference::ReferencePolytope>(k, maxCharts);
        std::printf("%s: %zu charts, clip() %.3f s, %.1f us per chart\n", only.c_str(), r.charts, r.clipSeconds,
                    1e6 * r.clipSeconds / double(r.charts));
        return 0;
    }
    if (k < 1 || k > 8 || maxCharts < 1 || repeats < 1)
    {
        std::fprintf(stderr, "bench_polytope: expected k in 1..8, charts >= 1, repeats >= 1\n");
        return 2;
    }
    double best[2] = {1e300, 1e300};
    Result last[2];
    for (int rep = 0; rep < repeats; ++rep)
    {
        // alternate the order so that neither implementation always runs on a warm machine
        for (int w = 0; w < 2; ++w)
        {
            const int which = (rep % 2 == 0) ? w : 1 - w;
            Result r = which == 0 ? run<cablenav::planning::Polytope>(k, maxCharts)
                                  : run<cablenav::reference::ReferencePolytope>(k, maxCharts);
            best[which] = std::min(best[which], r.clipSeconds);
            last[which] = std::move(r);
        }
    }
    const bool same = last[0].centres == last[1].centres && last[0].clips == last[1].clips;
    std::printf("k = %u, %zu charts, %zu clips, %.0f live vertices per chart at the end; same atlas: %s\n", k,
                last[0].charts, last[0].clips, double(last[0].vertices) / double(last[0].charts), same ? "yes" : "NO");
    const char *names[2] = {"Polytope (pooled)", "ReferencePolytope"};
    for (int w = 0; w < 2; ++w)
        std::printf("%-20s clip() %8.3f s (best of %d): %9.1f us per chart, %7.2f us per clip\n", names[w], best[w],
                    repeats, 1e6 * best[w] / double(last[w].charts), 1e6 * best[w] / double(last[w].clips));
    std::printf("ratio reference / pooled: %.2fx\n", best[1] / best[0]);
    const double n = static_cast<double>(last[0].charts);
    std::printf("heap in use per chart (whole atlas, mallinfo2): pooled %.1f KB (%.1f KB after compact()), "
                "reference %.1f KB\n",
                last[0].heapBytes / 1024.0 / n, last[0].heapBytesCompact / 1024.0 / n, last[1].heapBytes / 1024.0 / n);
    std::printf("pooled Polytope::memoryBytes(): %.1f KB per chart, %.1f KB after compact()\n",
                double(last[0].memory) / 1024.0 / n, double(last[0].memoryCompact) / 1024.0 / n);
    return same ? 0 : 1;
}
