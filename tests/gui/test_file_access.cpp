// Which files a served UI may name (app/gui/file_access.h): names resolved inside their folders,
// paths and escapes refused, the desktop unrestricted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "gui/file_access.h"

namespace ceilsim::gui {
namespace {

namespace fs = std::filesystem;

class FileAccessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ceilsim_file_access." + std::to_string(::getpid()) + "." +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "worlds");
    fs::create_directories(root_ / "scenarios");
    std::ofstream(root_ / "worlds" / "box.yaml") << "walls: box.png\n";
    std::ofstream(root_ / "worlds" / "depot.yaml") << "image: depot.pgm\n";
    std::ofstream(root_ / "worlds" / "notes.txt") << "not a world\n";
    std::ofstream(root_ / "secret.yaml") << "secret\n";
    fs::create_symlink(root_ / "secret.yaml", root_ / "worlds" / "escape.yaml");
    fs::create_symlink(root_ / "secret.yaml", root_ / "scenarios" / "link.yaml");
    files_.names_only = true;
    files_.worlds_dir = CanonicalFolder((root_ / "worlds").string(), "--worlds");
    files_.scenarios_dir = CanonicalFolder((root_ / "scenarios").string(), "--scenarios");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
  FileAccess files_;
};

TEST_F(FileAccessTest, WorldNamesResolveInsideTheFolder) {
  const std::string box = fs::canonical(root_ / "worlds" / "box.yaml").string();
  EXPECT_EQ(files_.World("box"), box);
  EXPECT_EQ(files_.World("box.yaml"), box);
  EXPECT_EQ(files_.World("default"), "default");
  // The symlink out of the folder is neither loaded nor offered.
  EXPECT_EQ(files_.WorldNames(), (std::vector<std::string>{"default", "box", "depot"}));
}

TEST_F(FileAccessTest, PathsEscapesAndUnknownNamesAreRefusedWithoutQuotingAFile) {
  for (const std::string& bad : std::vector<std::string>{
           "/etc/passwd", "../secret.yaml", "../secret", "worlds/box", "escape", "nosuch",
           ".hidden", "notes.txt", "notes", "", "a b", std::string(65, 'a')}) {
    try {
      files_.World(bad);
      ADD_FAILURE() << "'" << bad << "' accepted";
    } catch (const AccessDenied& e) {
      EXPECT_EQ(std::string(e.what()).find("secret\n"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("this server offers: default, box, depot"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST_F(FileAccessTest, ScenariosAreNamesInTheirFolder) {
  const std::string dir = files_.scenarios_dir;
  EXPECT_EQ(files_.Scenario("tuned", true), dir + "/tuned.yaml");
  EXPECT_EQ(files_.Scenario("tuned.yaml", true), dir + "/tuned.yaml");
  EXPECT_THROW(files_.Scenario("tuned", false), AccessDenied);  // not saved yet
  std::ofstream(dir + "/tuned.yaml") << "seed: 2\n";
  EXPECT_EQ(files_.Scenario("tuned", false), dir + "/tuned.yaml");
  EXPECT_THROW(files_.Scenario("../scenario", true), AccessDenied);
  EXPECT_THROW(files_.Scenario("/tmp/x", true), AccessDenied);
  EXPECT_THROW(files_.Scenario("link", true), AccessDenied);   // would write through a symlink
  EXPECT_THROW(files_.Scenario("link", false), AccessDenied);  // would read outside
  files_.scenarios_dir.clear();
  try {
    files_.Scenario("tuned", false);
    FAIL();
  } catch (const AccessDenied& e) {
    EXPECT_NE(std::string(e.what()).find("--scenarios DIR"), std::string::npos) << e.what();
  }
}

TEST_F(FileAccessTest, TheDesktopTakesAnyPath) {
  FileAccess desktop;
  EXPECT_EQ(desktop.World("/some/where/world.yaml"), "/some/where/world.yaml");
  EXPECT_EQ(desktop.Scenario("../s.yaml", true), "../s.yaml");
}

TEST(FileAccess, FoldersAreChecked) {
  EXPECT_THROW(CanonicalFolder("/no/such/folder", "--worlds"), InputError);
  EXPECT_THROW(CanonicalFolder("", "--worlds"), InputError);
  EXPECT_TRUE(IsPlainName("depot_2.yaml"));
  EXPECT_FALSE(IsPlainName("..yaml"));
  EXPECT_FALSE(IsPlainName("a/b"));
}

}  // namespace
}  // namespace ceilsim::gui
