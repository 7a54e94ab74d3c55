#include <gtest/gtest.h>

#include <fstream>

#include "fcplan/core/error.hpp"
#include "fcplan/io/output_dir.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(StagedDir, FailedRunLeavesPreviousOutputIntact) {
  const auto root = test::temp_dir("staged");
  const auto out = root / "plan";
  {
    io::StagedDir d(out);
    io::write_text_file(d.path("a.txt"), "first");
    io::write_text_file(d.path("report.json"), "{}");
    d.commit();
  }
  EXPECT_EQ(slurp(out / "a.txt"), "first");
  {
    io::StagedDir d(out);
    io::write_text_file(d.path("a.txt"), "half-written");
    // no commit: the run "failed"
  }
  EXPECT_EQ(slurp(out / "a.txt"), "first");
  for (const auto& e : fs::directory_iterator(root)) EXPECT_EQ(e.path().filename(), "plan");
  {
    io::StagedDir d(out);
    io::write_text_file(d.path("b.txt"), "second");
    d.commit();
  }
  EXPECT_FALSE(fs::exists(out / "a.txt"));
  EXPECT_EQ(slurp(out / "b.txt"), "second");
}

// Replacing deletes the old folder, so a folder that fcplan did not write (no report.json), or one
// that holds an input of the run, is refused, before the run's work and again on commit, and is
// left as it was. An empty folder and an fcplan output folder are replaced.
TEST(StagedDir, RefusesToReplaceAFolderItDidNotWriteOrThatHoldsAnInput) {
  const auto root = test::temp_dir("staged_refuse");
  const auto user = root / "userdata";
  fs::create_directories(user / "sub");
  io::write_text_file(user / "scan.pcd", "points");
  io::write_text_file(user / "sub" / "notes.txt", "precious");
  for (const fs::path& target : {user, fs::path(user.string() + "/"), user / "sub"}) {
    try {
      io::StagedDir d(target);
      ADD_FAILURE() << target << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not an fcplan output folder"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("choose another --out"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(slurp(user / "scan.pcd"), "points");
  EXPECT_EQ(slurp(user / "sub" / "notes.txt"), "precious");

  // An fcplan folder that holds the run's input: refused too, the input named.
  const auto plan = root / "plan";
  fs::create_directories(plan);
  io::write_text_file(plan / "report.json", "{}");
  io::write_text_file(plan / "scan.pcd", "points");
  try {
    io::StagedDir d(plan, {plan / "scan.pcd"});
    ADD_FAILURE() << "a folder holding the input was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scan.pcd: lies inside the output folder"), std::string::npos) << e.what();
  }
  // Named by a relative path and through "..": the same file.
  const fs::path cwd = fs::current_path();
  fs::current_path(root);
  EXPECT_THROW(io::StagedDir(fs::path("plan"), {fs::path("plan/../plan/scan.pcd")}), InputError);
  fs::current_path(cwd);
  EXPECT_EQ(slurp(plan / "scan.pcd"), "points");

  // A folder that became unreplaceable during the run is refused on commit, and kept.
  const auto later = root / "later";
  {
    io::StagedDir d(later);
    io::write_text_file(d.path("report.json"), "{}");
    fs::create_directories(later);
    io::write_text_file(later / "mine.txt", "mine");
    EXPECT_THROW(d.commit(), InputError);
  }
  EXPECT_EQ(slurp(later / "mine.txt"), "mine");

  // check(): the same refusals before any work, and no temporary folder left behind.
  EXPECT_THROW(io::StagedDir::check(user), InputError);
  EXPECT_THROW(io::StagedDir::check(plan, {plan / "scan.pcd"}), InputError);
  io::StagedDir::check(root / "new");
  for (const auto& e : fs::directory_iterator(root))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  // The current folder, or one that holds it, can never be replaced.
  fs::current_path(plan);
  EXPECT_THROW(io::StagedDir::check("."), InputError);
  EXPECT_THROW(io::StagedDir::check(".."), InputError);
  EXPECT_THROW(io::StagedDir(fs::path(plan.string() + "/")), InputError);
  fs::current_path(cwd);

  // Accepted: an empty folder, an fcplan folder whose input lies elsewhere.
  const auto empty = root / "empty";
  fs::create_directories(empty);
  {
    io::StagedDir d(empty, {user / "scan.pcd"});
    io::write_text_file(d.path("report.json"), "{}");
    d.commit();
  }
  {
    io::StagedDir d(empty, {user / "scan.pcd"});
    io::write_text_file(d.path("report.json"), "{\"second\": 1}");
    d.commit();
  }
  EXPECT_EQ(slurp(empty / "report.json"), "{\"second\": 1}");
}

}  // namespace
}  // namespace fcplan
