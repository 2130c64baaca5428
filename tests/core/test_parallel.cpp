#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "basin/core/parallel.hpp"

namespace basin {
namespace {

TEST(ParallelFor, EveryIndexOnceWhateverTheThreadCount) {
  for (std::size_t threads : {0u, 1u, 2u, 3u, 8u}) {
    std::vector<std::atomic<int>> hits(257);
    parallel_for(hits.size(), threads, [&](std::size_t i) { ++hits[i]; });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1) << threads;
  }
  parallel_for(0, 4, [](std::size_t) { FAIL(); });
}

TEST(ParallelFor, AllJobsRunAndTheLowestIndexErrorIsRethrown) {
  std::vector<std::atomic<int>> hits(50);
  try {
    parallel_for(hits.size(), 4, [&](std::size_t i) {
      ++hits[i];
      if (i == 7 || i == 31) throw std::runtime_error("job " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "job 7");
  }
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
}

}  // namespace
}  // namespace basin
