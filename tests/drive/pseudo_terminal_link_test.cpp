// PseudoTerminal::create_link never removes what an emulator did not create (issue 9:
// `rb5-motor-emulator --link FILE` deleted an existing regular file at FILE).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "serial/pseudo_terminal.hpp"
#include "serial/serial_port.hpp"

namespace rb5 {
namespace {

namespace fs = std::filesystem;

class Folder {
 public:
  Folder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("rb5_pty_link_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string contents(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PseudoTerminalLink, ExistingFileFolderOrForeignLinkIsNeverReplaced) {
  const Folder dir;
  const std::string file = dir.path("notes.txt");
  std::ofstream(file) << "precious\n";
  PseudoTerminal pty;
  EXPECT_THROW(pty.create_link(file), SerialError);
  EXPECT_EQ(contents(file), "precious\n");
  EXPECT_FALSE(fs::is_symlink(file));

  const std::string folder = dir.path("folder");
  fs::create_directories(folder);
  EXPECT_THROW(pty.create_link(folder), SerialError);
  EXPECT_TRUE(fs::is_directory(folder));

  const std::string foreign = dir.path("foreign");
  fs::create_symlink(file, foreign);
  EXPECT_THROW(pty.create_link(foreign), SerialError);
  EXPECT_EQ(fs::read_symlink(foreign), file);
  EXPECT_TRUE(pty.link_path().empty());
  // No temporary names left behind either.
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path(""))) entries += e.exists() ? 1 : 0;
  EXPECT_EQ(entries, 3u);
}

TEST(PseudoTerminalLink, NewNameAndStalePtyLinkWork) {
  const Folder dir;
  const std::string link = dir.path("ttyRB5");
  {
    PseudoTerminal pty;
    pty.create_link(link);
    EXPECT_EQ(fs::read_symlink(link), pty.slave_path());
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));  // removed by the destructor
  // A link into /dev/pts/ left by a killed emulator is replaced.
  fs::create_symlink("/dev/pts/999999", link);
  PseudoTerminal pty;
  pty.create_link(link);
  EXPECT_EQ(fs::read_symlink(link), pty.slave_path());
}

}  // namespace
}  // namespace rb5
