#include "cache/cache_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <vector>

#include "cache/atomic_file.h"
#include "core/error.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

// An NPY v1 file with `header` (padded as numpy does) and `data` after it.
void write_npy(const std::filesystem::path& path, std::string header, const std::string& data) {
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  out << std::string("\x93NUMPY\x01\x00", 8) << char(header.size() & 0xff)
      << char(header.size() >> 8) << header << data;
}

TEST(CacheReader, NpyShapeIsReadFromTheHeader) {
  test::TempDir dir;
  const float values[6] = {1, 2, 3, 4, 5, 6};
  write_npy(dir / "ok.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), }",
            std::string(reinterpret_cast<const char*>(values), sizeof values));
  const CacheData cache = read_cache(dir / "ok.npy");
  ASSERT_EQ(cache.points, 2);
  ASSERT_EQ(cache.frames.size(), 1u);
  EXPECT_EQ(cache.frames[0][1], glm::vec3(4, 5, 6));
}

TEST(CacheReader, NpyShapeWithEndlessDigitsIsAnInputError) {
  // std::regex overflowed the stack here (fuzz_cache_reader); numbers too long for 64 bits threw
  // std::out_of_range, an internal error.
  test::TempDir dir;
  for (const std::string& digits : {std::string(40000, '8'), std::string(30, '9')}) {
    write_npy(dir / "long.npy",
              "{'descr': '<f4', 'fortran_order': False, 'shape': (" + digits + ", 2, 3), }", "");
    EXPECT_THROW(read_cache(dir / "long.npy"), InputError) << digits.size();
  }
}

TEST(AtomicFile, StaleTemporaryNamesAreParsedSafely) {
  test::TempDir dir;
  // Not skinbake's, or with a pid no process can have: left alone, and no exception.
  for (const char* name : {".a.skinbake-99999999999999999999.tmp", ".a.skinbake-.tmp",
                           "a.skinbake-1.tmp", ".skinbake-1.tmp", ".a.skinbake-12x.tmp"})
    std::ofstream(dir / name) << "x";
  // A plausible pid that is not running (pid_max is at most 2^22).
  std::ofstream(dir / ".frame.png.skinbake-999999999.tmp") << "x";
  EXPECT_EQ(remove_stale_temporaries(dir.path()), 1);
  EXPECT_TRUE(std::filesystem::exists(dir / ".a.skinbake-99999999999999999999.tmp"));
  EXPECT_FALSE(std::filesystem::exists(dir / ".frame.png.skinbake-999999999.tmp"));
}

// A file past the write-behind step (8 MB, handed to writeback while it is written) in uneven
// pieces: nothing under the final name until commit(), then every byte in order.
TEST(AtomicFile, AFileLargerThanTheWriteBehindStepReadsBackWhole) {
  test::TempDir dir;
  const std::filesystem::path path = dir / "big.pc2";
  std::vector<unsigned char> bytes(20 * 1000 * 1000 + 7);
  for (size_t i = 0; i < bytes.size(); ++i)
    bytes[i] = static_cast<unsigned char>(i * 2654435761u >> 13);
  {
    AtomicFile file(path);
    for (size_t at = 0; at < bytes.size(); at += 1000003)
      file.write(bytes.data() + at, std::min<size_t>(1000003, bytes.size() - at));
    EXPECT_FALSE(std::filesystem::exists(path));
    file.commit();
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> read((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  EXPECT_TRUE(read == bytes) << read.size() << " bytes read of " << bytes.size();
}

TEST(AtomicFile, OnlyThisHostsStaleTemporariesAreRemoved) {
  test::TempDir dir;
  // A shard on another machine writing into the same shared folder: its pid is not ours to test.
  const std::filesystem::path other = dir / ".frame_0001.png.skinbake-render-node-7-999999999.tmp";
  const std::filesystem::path ours = temporary_name(dir / "frame_0002.png", 999999999);
  std::ofstream(other) << "x";
  std::ofstream(ours) << "x";
  EXPECT_EQ(remove_stale_temporaries(dir.path()), 1);
  EXPECT_TRUE(std::filesystem::exists(other));
  EXPECT_FALSE(std::filesystem::exists(ours));
}

}  // namespace
}  // namespace skinbake
