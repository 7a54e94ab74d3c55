// unseen.csv end to end: `fcplan plan` lists every evaluation point no viewpoint sees with its
// reason, in the input frame, and the list agrees with report.json's counts.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fcplan/io/plan_files.hpp"
#include "fcplan/pipeline/unseen_reasons.hpp"
#include "fcplan/scenes/synthetic.hpp"
#include "test_support.hpp"

namespace fcplan {
namespace {

namespace fs = std::filesystem;

TEST(UnseenCsv, ListsEachUnseenPointWithItsReasonAsTheReportCounts) {
  const fs::path dir = test::temp_dir("unseen-csv");
  // Moved from the origin (the file is in this frame), and covered to 90 % so that points stay unseen.
  std::vector<Vec3> cloud;
  std::ofstream out(dir / "c.xyz");
  out.precision(12);
  for (const Vec3& p : scenes::cylinder().points) {
    cloud.push_back(p + Vec3(1000.0, -500.0, 0.0));
    out << cloud.back().x() << ' ' << cloud.back().y() << ' ' << cloud.back().z() << '\n';
  }
  out.close();
  const test::CliRun r = test::run_cli("plan " + (dir / "c.xyz").string() + " --out " + (dir / "plan").string() +
                                       " --no-trajectory --no-view --set viewpoints.coverage_target=0.9");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "plan" / "report.json");
  const auto unseen = nlohmann::json::parse(in).at("unseen");
  const auto rows = io::read_unseen_csv((dir / "plan" / "unseen.csv").string());
  ASSERT_GT(unseen.at("total").get<std::size_t>(), 0u);
  ASSERT_EQ(rows.size(), unseen.at("total").get<std::size_t>());  // under 20,000: every one classified
  std::vector<std::size_t> count(kUnseenCauses, 0);
  for (const io::UnseenRow& row : rows) {
    ASSERT_LT(row.point, cloud.size());
    EXPECT_LT((row.position - cloud[row.point]).norm(), 1e-5) << "point " << row.point;
    ++count[static_cast<std::size_t>(row.reason)];
  }
  for (int c = 0; c < kUnseenCauses; ++c) {
    const char* name = unseen_cause_name(static_cast<UnseenCause>(c));
    EXPECT_EQ(count[static_cast<std::size_t>(c)], unseen.at(name).get<std::size_t>()) << name;
  }
}

}  // namespace
}  // namespace fcplan
