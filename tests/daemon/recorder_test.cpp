// The recorder: size rotation, max_files, names in recording order, every byte written
// once through the thread and flushed on stop.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "daemon/record/record_file_name.hpp"
#include "daemon/record/recorder.hpp"
#include "daemon/record/rotating_file.hpp"

namespace rimu::record {
namespace {

namespace fs = std::filesystem;

struct TmpDir {
  fs::path path;
  TmpDir() {
    std::string t = (fs::temp_directory_path() / "rimu-rec-XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TmpDir() { fs::remove_all(path); }
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string concatenated(const fs::path& dir) {
  std::string all;
  for (const fs::path& p : list_record_files(dir)) all += slurp(p);
  return all;
}

std::vector<std::uint8_t> bytes(std::size_t n, std::uint8_t seed = 0) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + i * 7);
  return v;
}

TEST(RecordFileName, UtcStampAndSequence) {
  EXPECT_EQ(record_file_name(42, 0), "rimu-00000042-19700101T000000Z.xbus");
  EXPECT_EQ(record_file_seq("rimu-00000042-19700101T000000Z.xbus"), 42u);
  EXPECT_FALSE(record_file_seq("rimu-0000004x-19700101T000000Z.xbus"));
  EXPECT_FALSE(record_file_seq("notes.txt"));
  EXPECT_FALSE(record_file_seq("rimu-00000042-19700101T000000Z.xbus.tmp"));
}

TEST(RotatingFile, RotatesBySizeAndKeepsEveryByteInOrder) {
  TmpDir d;
  RotatingFileOptions o;
  o.directory = d.path / "rec";  // created on the first write
  o.rotate_bytes = 1000;
  std::time_t clock = 1700000000;
  o.utc_now = [&] { return clock++; };
  std::string expected;
  {
    RotatingFile f(o);
    for (int i = 0; i < 30; ++i) {
      const auto b = bytes(333, static_cast<std::uint8_t>(i));
      ASSERT_TRUE(f.write(b));
      expected.append(b.begin(), b.end());
    }
    EXPECT_EQ(f.files_opened(), 10u);  // three 333-byte pieces per 1000-byte file
  }
  const auto files = list_record_files(o.directory);
  ASSERT_EQ(files.size(), 10u);
  for (const fs::path& p : files) EXPECT_LE(fs::file_size(p), 1000u);
  EXPECT_TRUE(concatenated(o.directory) == expected) << "the files do not hold the bytes written, in order";
  EXPECT_EQ(files.front().filename().string(), "rimu-00000001-20231114T221320Z.xbus");
}

TEST(RotatingFile, MaxFilesRemovesTheOldest) {
  TmpDir d;
  fs::create_directories(d.path);
  { std::ofstream(d.path / "keep-me.txt") << "not a recording"; }
  RotatingFileOptions o;
  o.directory = d.path;
  o.rotate_bytes = 100;
  o.max_files = 3;
  RotatingFile f(o);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(f.write(bytes(100)));
  const auto files = list_record_files(d.path);
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(record_file_seq(files.front().filename().string()), 8u);
  EXPECT_TRUE(fs::exists(d.path / "keep-me.txt"));
}

TEST(RotatingFile, SequenceContinuesAfterExistingFiles) {
  TmpDir d;
  RotatingFileOptions o;
  o.directory = d.path;
  {
    RotatingFile f(o);
    f.write(bytes(10));
  }
  {
    RotatingFile f(o);
    f.write(bytes(10));
  }
  const auto files = list_record_files(d.path);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(record_file_seq(files[1].filename().string()), 2u);
}

TEST(RotatingFile, AnUnwritableDirectoryIsAnErrorNotACrash) {
  RotatingFileOptions o;
  o.directory = "/proc/rimu-cannot-be-here";
  RotatingFile f(o);
  EXPECT_FALSE(f.write(bytes(10)));
  EXPECT_FALSE(f.last_error().empty());
}

TEST(Recorder, EveryByteThroughTheThreadAndFlushedOnStop) {
  TmpDir d;
  pipeline::PipelineStats stats;
  RotatingFileOptions o;
  o.directory = d.path;
  o.rotate_bytes = 10000;
  std::string expected;
  {
    Recorder r(o, 1024, stats);  // room for every chunk: no drop whatever the timing
    for (int i = 0; i < 200; ++i) {
      const auto b = bytes(1 + static_cast<std::size_t>(i) * 13 % 3000, static_cast<std::uint8_t>(i));
      r.write(b);
      if (i % 3 == 0) r.flush();
      expected.append(b.begin(), b.end());
    }
    r.stop();
    EXPECT_EQ(r.bytes_written(), expected.size());
  }
  EXPECT_EQ(pipeline::PipelineStats::get(stats.record_drops), 0u);
  const std::string got = concatenated(d.path);
  EXPECT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected) << "the files do not hold the bytes written, in order";
}

TEST(Recorder, AFullQueueDropsAndCounts) {
  TmpDir d;
  pipeline::PipelineStats stats;
  RotatingFileOptions o;
  o.directory = d.path;
  Recorder r(o, 2, stats);
  for (int i = 0; i < 2000; ++i) r.write(bytes(RecordChunk::capacity));
  r.stop();
  const auto drops = pipeline::PipelineStats::get(stats.record_drops);
  EXPECT_GT(drops, 0u);
  EXPECT_EQ(r.bytes_written() + drops * RecordChunk::capacity, 2000u * RecordChunk::capacity);
}

}  // namespace
}  // namespace rimu::record
