// core/ParallelFor.h: every part runs exactly once, for any count and any
// number of threads, and the work is really spread over several threads.
#include "core/ParallelFor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

using namespace volfocus;

namespace {

struct SpreadCase {
    const char* name;
    std::size_t count;
    int threads;
};

void PrintTo(const SpreadCase& c, std::ostream* out) { *out << c.name; }

class ParallelForTest : public ::testing::TestWithParam<SpreadCase> {};

TEST_P(ParallelForTest, EveryPartRunsExactlyOnce) {
    const SpreadCase& c = GetParam();
    std::vector<std::atomic<int>> runs(c.count);
    parallelFor(c.count, c.threads, [&](std::size_t i) { runs[i].fetch_add(1); });
    for (std::size_t i = 0; i < c.count; ++i) EXPECT_EQ(runs[i].load(), 1) << i;
}

INSTANTIATE_TEST_SUITE_P(Counts, ParallelForTest,
                         ::testing::Values(SpreadCase{"none", 0, 4}, SpreadCase{"one", 1, 4},
                                           SpreadCase{"fewerThanThreads", 3, 8}, SpreadCase{"oneThread", 100, 1},
                                           SpreadCase{"manyOnFour", 1000, 4}, SpreadCase{"allCores", 257, 0}),
                         [](const auto& c) { return std::string(c.param.name); });

// Four parts that each wait until all four have started: all four see the
// others only if four threads run them at once (on fewer, a part gives up
// after a minute and the test fails instead of hanging).
TEST(ParallelForThreadsTest, PartsRunOnAsManyThreadsAsAskedAtOnce) {
    std::atomic<int> started{0};
    std::atomic<int> sawAll{0};
    std::mutex guard;
    std::set<std::thread::id> ids;
    parallelFor(4, 4, [&](std::size_t) {
        {
            const std::lock_guard<std::mutex> lock(guard);
            ids.insert(std::this_thread::get_id());
        }
        started.fetch_add(1);
        const auto giveUp = std::chrono::steady_clock::now() + std::chrono::minutes(1);
        while (started.load() < 4 && std::chrono::steady_clock::now() < giveUp) std::this_thread::yield();
        if (started.load() == 4) sawAll.fetch_add(1);
    });
    EXPECT_EQ(ids.size(), 4u);
    EXPECT_EQ(sawAll.load(), 4);
}

TEST(ParallelForThreadsTest, AvailableCoresIsAtLeastOne) { EXPECT_GE(availableCores(), 1); }

}  // namespace
