// sample, pdf, eval and sample_batch allocate nothing once a file is open (operator new is
// replaced for this test binary and counts calls).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "brdfbake/random.h"
#include "test_support.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The nothrow forms too (libstdc++'s temporary buffers take them): counted, and freed by
// the same free() as the rest, so that no allocation is freed by a function it did not come from.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace brdfbake::test {
namespace {

TEST(SampleAllocation, SamplingCallsNeverAllocate) {
  TempDir dir;
  const std::string path = bake_json(dir, library_json(catalogue_entries(), R"({"slices": 20})"));
  auto nearest = open_library(path, SliceChoice::nearest), blend = open_library(path, SliceChoice::blend);
  auto one_evaluation = open_library(path, SliceChoice::blend, SliceSampler::one_evaluation);
  const Library* libraries[] = {nearest.get(), blend.get(), one_evaluation.get()};
  std::vector<BsdfSample> batch(256);
  detail::Pcg32 rng(5);
  const long before = g_allocations.load();
  double sink = 0;
  for (std::size_t i = 0; i < 3 * nearest->size(); ++i) {
    const Material& m = libraries[i % 3]->material(i / 3);
    for (int k = 0; k < 2000; ++k) {
      const Vec3 wo = incident(rng.next_double() * 89.9, rng.next_double() * 360);
      const BsdfSample a = m.sample(wo, float(rng.next_double()), float(rng.next_double()));
      const BsdfSample b = m.sample(wo, UniformSource(rng));
      sink += a.pdf + b.pdf + m.pdf(wo, a.wi) + m.eval(wo, b.wi).r;
    }
    sink += double(m.sample_batch(incident(40), 3, batch.data(), batch.size()));
  }
  const long after = g_allocations.load();
  EXPECT_GT(sink, 0);
  EXPECT_EQ(after - before, 0) << "allocations while sampling";
  // The counter works: opening allocates.
  Library other;
  std::string error;
  const long open_before = g_allocations.load();
  other.open(dir.path("out.brdfbake"), &error);
  EXPECT_GT(g_allocations.load(), open_before);
}

}  // namespace
}  // namespace brdfbake::test
