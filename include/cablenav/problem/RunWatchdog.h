#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

namespace cablenav::problem
{
    /// \brief A thread that calls a function when a guarded section overruns its deadline.
    ///
    /// The benchmark arms it when a run starts and disarms it when the run ends. If a run is still going when its
    /// deadline passes, the watchdog calls \p onOverrun(elapsed seconds) once, on its own thread. Some of OMPL's
    /// planners do not return when their time is up; BIT*'s informed sampler once ran 13 minutes past a 20 s
    /// limit. The benchmark's callback records the run as abandoned and ends the process (runBenchmark). The
    /// callback runs while the guarded code is still running: it must not touch that code's state.
    class RunWatchdog
    {
    public:
        explicit RunWatchdog(std::function<void(double)> onOverrun);
        ~RunWatchdog();
        RunWatchdog(const RunWatchdog &) = delete;
        RunWatchdog &operator=(const RunWatchdog &) = delete;

        /// \brief Start guarding: \p onOverrun fires if disarm() has not been called within \p seconds from now
        /// (\p seconds <= 0: never). Re-arming replaces the previous deadline.
        void arm(double seconds);
        /// \brief Stop guarding. Returns false if the callback fired for this arming. The caller must then
        /// assume the callback has done its work, or is doing it, on the watchdog's thread.
        bool disarm();

    private:
        void loop();

        std::function<void(double)> onOverrun_;
        std::mutex m_;
        std::condition_variable cv_;
        bool armed_ = false, fired_ = false, quit_ = false;
        std::uint64_t generation_ = 0;
        std::chrono::steady_clock::time_point start_, deadline_;
        std::thread thread_;
    };
}  // namespace cablenav::problem
