#include "ceilsim/core/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"

namespace ceilsim {
namespace {

namespace fs = std::filesystem;

fs::path Dir() {
  const fs::path d =
      fs::temp_directory_path() / ("ceilsim_atomic_test." + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t Entries(const fs::path& d) {
  return size_t(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

TEST(AtomicFileTest, CommitReplacesTheFileWhole) {
  const fs::path d = Dir() / "commit";
  fs::create_directories(d);
  const fs::path p = d / "metrics.json";
  std::ofstream(p) << "old";
  {
    AtomicFile f(p.string());
    f.stream() << "new content";
    // Before the commit the old file is untouched and the new bytes are elsewhere.
    EXPECT_EQ(Slurp(p), "old");
    EXPECT_TRUE(fs::exists(f.temp_path()));
    EXPECT_EQ(f.temp_path().rfind(p.string() + ".part-", 0), 0u) << f.temp_path();
    f.Commit();
  }
  EXPECT_EQ(Slurp(p), "new content");
  EXPECT_EQ(Entries(d), 1u);  // no temporary left
}

TEST(AtomicFileTest, AnUncommittedFileLeavesTheOldOneAndNoTemporary) {
  const fs::path d = Dir() / "abandon";
  fs::create_directories(d);
  const fs::path p = d / "map.ply";
  std::ofstream(p) << "old";
  try {
    AtomicFile f(p.string());
    f.stream() << "half";
    throw std::runtime_error("the writer failed half-way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Slurp(p), "old");
  EXPECT_EQ(Entries(d), 1u);
}

TEST(AtomicFileTest, UnwritableFolderNamesThePath) {
  const std::string p = (Dir() / "no_such_folder" / "x.txt").string();
  try {
    AtomicFile f(p);
    FAIL() << "opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p + ": cannot open for writing"), std::string::npos)
        << e.what();
  }
}

TEST(AtomicFileTest, WritersGoThroughIt) {
  // A writer that fails half-way (normals of the wrong count) leaves an old PLY as it was.
  const fs::path d = Dir() / "writers";
  fs::create_directories(d);
  PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}};
  WritePly((d / "a.ply").string(), cloud);
  const std::string before = Slurp(d / "a.ply");
  cloud.normals = {{0, 0, 1}};
  EXPECT_THROW(WritePly((d / "a.ply").string(), cloud), InputError);
  EXPECT_EQ(Slurp(d / "a.ply"), before);
  WriteTum((d / "t.txt").string(), {StampedPose{}});
  WriteFileAtomically((d / "m.json").string(), "{}\n");
  EXPECT_EQ(Slurp(d / "m.json"), "{}\n");
  EXPECT_EQ(Entries(d), 3u);
  EXPECT_EQ(ReadPly((d / "a.ply").string()).points.size(), 2u);
}

}  // namespace
}  // namespace ceilsim
