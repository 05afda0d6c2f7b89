// Many instances of one character on several threads (product.md: one asset shared by a crowd,
// each instance evaluated on any thread): every thread gets the frames one thread gets. Runtime
// only (the package is the committed format sample, no build needed), so scripts/test.sh also
// runs it under ThreadSanitizer cheaply; the same check on a freshly built project is
// BuiltCharacter.InstancesOnTwoThreadsMatchOneThread (character_test).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <latch>
#include <thread>
#include <vector>

#include "standee/runtime/character.h"
#include "standee/runtime/package.h"
#include "standee/standee.h"
#include "test_support.h"

namespace standee {
namespace {

constexpr int kThreads = 4;

std::filesystem::path samplePackage() { return test::sourceDir() / "tests" / "formats" / "package" / "v2.stdpkg"; }

// FNV-1a over the draw data of every frame of an orbit.
struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t size) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
};

std::uint64_t orbitHash(const CharacterAsset& asset, double start) {
  CharacterInstance instance(asset);
  Hash hash;
  for (double a = start; a < start + 3 * 360.0; a += 1.3) {  // three turns
    for (const PartState& p : instance.evaluate({a, 3.0}).parts) {
      hash.add(&p.t, sizeof p.t);
      for (const TransitionVertex& v : p.frame->vertices) {
        for (float f : {v.x, v.y, v.u0, v.v0, v.u1, v.v1, v.m}) hash.add(&f, sizeof f);
      }
      hash.add(p.frame->indices.data(), p.frame->indices.size() * sizeof(std::uint32_t));
    }
  }
  return hash.h;
}

TEST(InstanceThreads, InstancesOfOneAssetOnFourThreadsMatchOneThread) {
  auto asset = loadCharacter(samplePackage());
  ASSERT_TRUE(asset.ok()) << asset.error().message();
  const std::uint64_t expected[2] = {orbitHash(*asset, 0.0), orbitHash(*asset, 91.7)};
  ASSERT_NE(expected[0], expected[1]);
  std::uint64_t results[kThreads] = {};
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] { results[i] = orbitHash(*asset, i % 2 ? 91.7 : 0.0); });
  for (auto& t : threads) t.join();
  for (int i = 0; i < kThreads; ++i) EXPECT_EQ(results[i], expected[i % 2]) << "thread " << i;
}

// Through the C ABI, as an engine uses it: one character, an instance per thread, the last
// error per thread, the atlas pages composed on first use by whichever thread asks.
std::uint64_t cOrbitHash(const StandeeCharacter* character) {
  StandeeInstance* instance = nullptr;
  if (standee_instance_create(character, &instance) != STANDEE_OK) return 0;
  Hash hash;
  StandeeImage page{};
  if (standee_character_atlas_page(character, 0, &page) == STANDEE_OK)
    hash.add(page.rgba, static_cast<std::size_t>(page.width) * 4);  // the first row
  for (float a = 0; a < 3 * 360; a += 1.3f) {
    standee_instance_set_angles(instance, a, 2.0f);
    standee_instance_update(instance);
    int32_t count = 0;
    standee_instance_part_count(instance, &count);
    for (int32_t i = 0; i < count; ++i) {
      StandeePart part{};
      standee_instance_part(instance, i, &part);
      hash.add(&part.t, sizeof part.t);
      hash.add(part.vertices, sizeof(StandeeVertex) * static_cast<std::size_t>(part.vertex_count));
    }
  }
  // An error on this thread is this thread's only.
  int32_t unused = 0;
  if (standee_instance_part_count(nullptr, &unused) == STANDEE_OK || std::strlen(standee_last_error()) == 0) return 0;
  standee_instance_release(instance);
  return hash.h;
}

TEST(InstanceThreads, CAbiInstancesOnFourThreadsMatchOneThread) {
  StandeeCharacter* character = nullptr;
  ASSERT_EQ(standee_character_load_file(samplePackage().c_str(), &character), STANDEE_OK) << standee_last_error();
  std::uint64_t results[kThreads] = {};
  std::vector<std::thread> threads;
  std::latch start(kThreads);
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      start.arrive_and_wait();
      results[i] = cOrbitHash(character);
    });
  }
  for (auto& t : threads) t.join();
  const std::uint64_t expected = cOrbitHash(character);
  EXPECT_NE(expected, 0u);
  for (int i = 0; i < kThreads; ++i) EXPECT_EQ(results[i], expected) << "thread " << i;
  standee_character_release(character);
}

}  // namespace
}  // namespace standee
