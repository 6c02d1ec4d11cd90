// The one parallel loop of octbench's CPU work (host only): an index range
// shared out in chunks, in order, among a fixed number of threads started
// for the call, the calling thread being thread 0. The octree build (leaf
// slices), the CPU renderer (rows), `verify` (rays) and the resampler
// (slices) all run on it.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace oct {

// `requested` threads, or every hardware thread for 0 or less (at least 1).
inline int threadCount(int requested) {
    return requested > 0 ? requested : int(std::max(1u, std::thread::hardware_concurrency()));
}

// Calls body(thread, begin, end) for the consecutive chunks [begin, end) of
// [0, count), `chunk` indices each (the last one may be shorter), taken in
// order from a shared counter by min(threads, number of chunks) threads;
// `thread` is in [0, threads), so per-thread state can be indexed by it.
// The first exception a body throws stops the other threads after their
// current chunk and is rethrown here once all have stopped.
template <typename F>
void parallelChunks(int threads, int64_t count, int64_t chunk, F&& body) {
    if (count <= 0) return;
    chunk = std::max<int64_t>(chunk, 1);
    const int n = int(std::min<int64_t>(std::max(threads, 1), (count + chunk - 1) / chunk));
    std::atomic<int64_t> next{0};
    std::exception_ptr error;
    std::mutex errorMutex;
    auto work = [&](int t) {
        try {
            for (int64_t begin; (begin = next.fetch_add(chunk)) < count;) body(t, begin, std::min(count, begin + chunk));
        } catch (...) {
            std::lock_guard<std::mutex> lock(errorMutex);
            if (!error) error = std::current_exception();
            next = count;
        }
    };
    std::vector<std::thread> pool;
    try {
        for (int t = 1; t < n; ++t) pool.emplace_back(work, t);
    } catch (...) {  // no thread to be had: stop the started ones, then report it
        next = count;
        for (std::thread& t : pool) t.join();
        throw;
    }
    work(0);
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace oct
