#include "cablenav/problem/RunWatchdog.h"

namespace cablenav::problem
{
    RunWatchdog::RunWatchdog(std::function<void(double)> onOverrun)
      : onOverrun_(std::move(onOverrun)), thread_([this] { loop(); })
    {
    }

    RunWatchdog::~RunWatchdog()
    {
        {
            std::lock_guard<std::mutex> lock(m_);
            quit_ = true;
        }
        cv_.notify_all();
        thread_.join();
    }

    void RunWatchdog::arm(double seconds)
    {
        {
            std::lock_guard<std::mutex> lock(m_);
            ++generation_;
            fired_ = false;
            armed_ = seconds > 0;
            start_ = std::chrono::steady_clock::now();
            if (armed_)
                deadline_ = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                         std::chrono::duration<double>(seconds));
        }
        cv_.notify_all();
    }

    bool RunWatchdog::disarm()
    {
        std::lock_guard<std::mutex> lock(m_);
        armed_ = false;
        ++generation_;
        return !fired_;
    }

    void RunWatchdog::loop()
    {
        std::unique_lock<std::mutex> lock(m_);
        while (!quit_)
        {
            if (!armed_)
            {
                cv_.wait(lock);
                continue;
            }
            const std::uint64_t gen = generation_;
            const auto deadline = deadline_;
            if (cv_.wait_until(lock, deadline, [&] { return quit_ || generation_ != gen; }))
                continue;  // disarmed, re-armed or quitting before the deadline
            fired_ = true;
            armed_ = false;
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
            lock.unlock();
            onOverrun_(elapsed);
            lock.lock();
        }
    }
}  // namespace cablenav::problem
