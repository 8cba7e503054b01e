#include "core/fixed_ring.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace rimu {
namespace {

template <class Ring>
std::vector<int> contents(const Ring& r) {
  std::vector<int> v;
  for (std::size_t i = 0; i < r.size(); ++i) v.push_back(r[i]);
  return v;
}

TEST(FixedRing, StartsEmptyWithItsCapacity) {
  const FixedRing<int, 3> a;
  EXPECT_EQ(a.capacity(), 3u);
  EXPECT_EQ(a.size(), 0u);
  EXPECT_TRUE(a.empty());
  EXPECT_FALSE(a.full());
  const FixedRing<int> b(5);
  EXPECT_EQ(b.capacity(), 5u);
  EXPECT_TRUE(b.empty());
}

TEST(FixedRing, KeepsOrderOldestFirst) {
  FixedRing<int, 4> r;
  for (int x : {1, 2, 3}) EXPECT_TRUE(r.push_back(x));
  EXPECT_EQ(contents(r), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(r.front(), 1);
  EXPECT_EQ(r.back(), 3);
  EXPECT_FALSE(r.full());
}

TEST(FixedRing, PushBackWhenFullDropsTheOldest) {
  FixedRing<int, 3> r;
  for (int x : {1, 2, 3}) EXPECT_TRUE(r.push_back(x));
  EXPECT_TRUE(r.full());
  EXPECT_FALSE(r.push_back(4));  // 1 goes
  EXPECT_EQ(contents(r), (std::vector<int>{2, 3, 4}));
  EXPECT_FALSE(r.push_back(5));
  EXPECT_FALSE(r.push_back(6));
  EXPECT_FALSE(r.push_back(7));  // wrapped around the storage more than once
  EXPECT_EQ(contents(r), (std::vector<int>{5, 6, 7}));
  EXPECT_EQ(r.size(), 3u);
}

TEST(FixedRing, TryPushBackRefusesWhenFull) {
  FixedRing<int> r(2);
  EXPECT_TRUE(r.try_push_back(1));
  EXPECT_TRUE(r.try_push_back(2));
  EXPECT_FALSE(r.try_push_back(3));
  EXPECT_EQ(contents(r), (std::vector<int>{1, 2}));
  r.pop_front();
  EXPECT_TRUE(r.try_push_back(3));
  EXPECT_EQ(contents(r), (std::vector<int>{2, 3}));
}

TEST(FixedRing, PopFrontAcrossTheWrap) {
  FixedRing<int, 3> r;
  for (int x = 1; x <= 5; ++x) r.push_back(x);  // storage now holds 4 5 3, oldest 3
  r.pop_front();
  EXPECT_EQ(contents(r), (std::vector<int>{4, 5}));
  r.pop_front();
  r.pop_front();
  EXPECT_TRUE(r.empty());
  r.push_back(9);
  EXPECT_EQ(r.front(), 9);
  EXPECT_EQ(r.back(), 9);
}

TEST(FixedRing, ElementsAreWritableInPlace) {
  FixedRing<int, 2> r;
  r.push_back(1);
  r.push_back(2);
  r.back() += 10;
  r.front() -= 1;
  r[1] *= 2;
  EXPECT_EQ(contents(r), (std::vector<int>{0, 24}));
}

TEST(FixedRing, ClearEmptiesAndTheRingIsReusable) {
  FixedRing<int> r(3);
  for (int x = 1; x <= 4; ++x) r.push_back(x);
  r.clear();
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(r.capacity(), 3u);
  r.push_back(7);
  r.push_back(8);
  EXPECT_EQ(contents(r), (std::vector<int>{7, 8}));
}

TEST(FixedRing, CapacityOneKeepsTheNewest) {
  FixedRing<int, 1> r;
  EXPECT_TRUE(r.push_back(1));
  EXPECT_FALSE(r.push_back(2));
  EXPECT_EQ(contents(r), (std::vector<int>{2}));
  EXPECT_FALSE(r.try_push_back(3));
  EXPECT_EQ(r.front(), 2);
}

TEST(FixedRing, CopiesAreIndependentValues) {
  FixedRing<int, 3> a;
  a.push_back(1);
  a.push_back(2);
  FixedRing<int, 3> b = a;
  b.push_back(3);
  b.push_back(4);
  EXPECT_EQ(contents(a), (std::vector<int>{1, 2}));
  EXPECT_EQ(contents(b), (std::vector<int>{2, 3, 4}));
}

}  // namespace
}  // namespace rimu
