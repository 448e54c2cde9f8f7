#include "core/ParallelFor.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include <sched.h>

namespace volfocus {

int availableCores() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& part) {
    const std::size_t wanted = static_cast<std::size_t>(threads > 0 ? threads : availableCores());
    const std::size_t used = std::min(wanted, count);
    if (used <= 1) {
        for (std::size_t i = 0; i < count; ++i) part(i);
        return;
    }
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
        for (std::size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) part(i);
    };
    std::vector<std::thread> helpers;
    helpers.reserve(used - 1);
    for (std::size_t t = 1; t < used; ++t) helpers.emplace_back(work);
    work();
    for (std::thread& helper : helpers) helper.join();
}

}  // namespace volfocus
