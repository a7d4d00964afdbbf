// The choices of the speed sweep's shooting reference
// (ceres_gait/studies/speed_sweep_reference.h) on a hand-made set of points:
// which point's sequence stands for walking and for running, which candidate or
// point is refined at a speed for a gait, the wrong-gait penalty and the
// energetic errors (each worked out by hand here), the table's reference rows,
// and the sweep file's round trip of the references.
#include "ceres_gait/studies/speed_sweep_reference.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ceres_gait/studies/speed_sweep_file.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

SpeedSweepPoint Point(Scheme scheme,
                      double speed,
                      const std::string& label,
                      double cot,
                      bool usable = true) {
  SpeedSweepPoint point;
  point.scheme = scheme;
  point.speed = speed;
  point.label = label;
  point.cost_of_transport = cot;
  point.usable = usable;
  point.directory = std::string(ToString(scheme)) + "/v" +
                    std::to_string(speed) + "/" + label;
  return point;
}

constexpr Scheme kBE = Scheme::kBackwardEuler;
constexpr Scheme kPT = Scheme::kPartialTrapezoid;

// Speeds 0.2 ... 1.0: walking at the low end, running at the high end, a
// skip between; the lowest walking point of PT is not usable.
std::vector<SpeedSweepPoint> Points() {
  return {Point(kBE, 0.2, "walking", 0.060),
          Point(kBE, 0.6, "skipping", 0.150),
          Point(kBE, 1.0, "running", 0.250),
          Point(kPT, 0.2, "walking", 0.030, false),
          Point(kPT, 0.4, "walking", 0.040),
          Point(kPT, 0.6, "skipping", 0.120),
          Point(kPT, 1.0, "running", 0.200),
          Point(kBE, 0.8, "running", 0.300, false)};
}

TEST(SpeedSweepReferenceTest, SequenceSourcesAndStartPoints) {
  const std::vector<SpeedSweepPoint> points = Points();
  // Walking: the lowest usable walking point (BE 0.2: PT 0.2 is not usable).
  EXPECT_EQ(SequenceSource(points, "walking"), 0);
  // Running: the highest speed, where PT is preferred to BE.
  EXPECT_EQ(SequenceSource(points, "running"), 6);
  EXPECT_EQ(SequenceSource(points, "hopping"), -1);
  // Without candidates of the gait, the point refined is PT's where usable,
  // else BE's, else none.
  EXPECT_EQ(StartToRefine(points, 0.2, "running").directory,
            points[0].directory);
  EXPECT_EQ(StartToRefine(points, 0.6, "walking").directory,
            points[5].directory);
  EXPECT_EQ(StartToRefine(points, 0.6, "walking").label, "skipping");
  EXPECT_TRUE(StartToRefine(points, 0.8, "running").directory.empty());
  EXPECT_TRUE(StartToRefine(points, 0.7, "walking").directory.empty());
}

SweepCandidate Candidate(const std::string& directory,
                         const std::string& label,
                         double cot,
                         bool usable = true) {
  SweepCandidate candidate;
  candidate.directory = directory;
  candidate.label = label;
  candidate.cost_of_transport = cot;
  candidate.usable = usable;
  return candidate;
}

TEST(SpeedSweepReferenceTest, StartFromACandidateOfThePrescribedGait) {
  std::vector<SpeedSweepPoint> points = Points();
  // v = 0.6: a skip won both schemes; BE also found runs.
  points[1].candidates = {Candidate("be/down", "running", 0.30),
                          Candidate("be/down_relaxed", "running", 0.25),
                          Candidate("be/up", "running", 0.10, false),
                          Candidate("be/generic", "skipping", 0.15)};
  points[5].candidates = {Candidate("pt/from_generic", "skipping", 0.12)};
  // The usable run of lowest COT (the lower one is not usable).
  const RefinementStart run = StartToRefine(points, 0.6, "running");
  EXPECT_EQ(run.directory, "be/down_relaxed");
  EXPECT_EQ(run.label, "running");
  // v = 1.0: a PT run is preferred to a cheaper BE one.
  points[2].candidates = {Candidate("be/generic", "running", 0.19)};
  points[6].candidates = {Candidate("pt/from_generic", "running", 0.21)};
  EXPECT_EQ(StartToRefine(points, 1.0, "running").directory, "pt/from_generic");
}

SpeedSweepReference Reference(double speed,
                              const std::string& gait,
                              double cot,
                              bool usable = true) {
  SpeedSweepReference reference;
  reference.speed = speed;
  reference.gait = gait;
  reference.cost_of_transport = cot;
  reference.usable = usable;
  reference.refined = "r";
  reference.sequence_from = "s";
  reference.directory = "shooting_" + gait + "/v" + std::to_string(speed);
  return reference;
}

SpeedSweepResult Compared() {
  SpeedSweepResult result;
  result.problem = "biped";
  result.points = Points();
  result.references = {Reference(0.2, "walking", 0.025),
                       Reference(0.2, "running", 0.050),
                       Reference(1.0, "walking", 0.400),
                       Reference(1.0, "running", 0.160),
                       Reference(0.6, "walking", 0.1, false),
                       Reference(0.6, "running", 0.110)};
  CompareWithReferences(&result);
  return result;
}

TEST(SpeedSweepReferenceTest, PenaltiesAndEnergeticErrors) {
  const SpeedSweepResult result = Compared();
  const std::vector<SpeedSweepReference>& r = result.references;
  EXPECT_DOUBLE_EQ(r[0].penalty, 1.0);
  EXPECT_DOUBLE_EQ(r[1].penalty, 2.0);         // 0.050 / 0.025
  EXPECT_DOUBLE_EQ(r[2].penalty, 0.4 / 0.16);  // walking at 1.0: 2.5
  EXPECT_DOUBLE_EQ(r[3].penalty, 1.0);
  EXPECT_TRUE(std::isnan(r[4].penalty));  // not usable
  // The only usable gait at 0.6: no other gait to compare with.
  EXPECT_TRUE(std::isnan(r[5].penalty));
  const std::vector<SpeedSweepPoint>& p = result.points;
  EXPECT_DOUBLE_EQ(p[0].energetic_error, (0.060 - 0.025) / 0.025);
  EXPECT_TRUE(std::isnan(p[1].energetic_error));  // skipping: no reference
  EXPECT_DOUBLE_EQ(p[2].energetic_error, (0.250 - 0.160) / 0.160);
  EXPECT_TRUE(std::isnan(p[3].energetic_error));  // not usable
  EXPECT_TRUE(std::isnan(p[4].energetic_error));  // no reference at 0.4
  EXPECT_DOUBLE_EQ(p[6].energetic_error, (0.200 - 0.160) / 0.160);
  EXPECT_TRUE(std::isnan(p[7].energetic_error));
}

TEST(SpeedSweepReferenceTest, TableAndSweepFileRoundTrip) {
  SpeedSweepResult result = Compared();
  result.references[2].phases_at_lower_bound = "LR";  // the walk at 1.0
  const std::string table = SpeedSweepTable(result);
  EXPECT_NE(table.find("multiple_shooting"), std::string::npos) << table;
  EXPECT_NE(table.find("(LR at the lower bound of a phase's duration)"),
            std::string::npos)
      << table;
  // BE 0.25/0.16 - 1 = 56.25 %, PT 0.20/0.16 - 1 = 25 %: the ratio 0.44.
  EXPECT_NE(table.find("energetic error PT / BE at v = 1.000 (running): 0.44"),
            std::string::npos)
      << table;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("ceres_gait_reference_sweep_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << SpeedSweepJson(result);
  SpeedSweepResult read;
  std::string error;
  ASSERT_TRUE(ReadSpeedSweepFile(path.string(), &read, &error)) << error;
  std::filesystem::remove(path);
  ASSERT_EQ(read.references.size(), result.references.size());
  for (size_t i = 0; i < read.references.size(); ++i) {
    const SpeedSweepReference& a = read.references[i];
    const SpeedSweepReference& b = result.references[i];
    EXPECT_EQ(a.speed, b.speed);
    EXPECT_EQ(a.gait, b.gait);
    EXPECT_EQ(a.usable, b.usable);
    EXPECT_EQ(a.directory, b.directory);
    EXPECT_EQ(a.sequence_from, b.sequence_from);
    EXPECT_EQ(a.phases_at_lower_bound, b.phases_at_lower_bound);
    EXPECT_EQ(std::isnan(a.penalty), std::isnan(b.penalty));
    if (!std::isnan(b.penalty)) {
      EXPECT_DOUBLE_EQ(a.penalty, b.penalty);
    }
  }
  for (size_t i = 0; i < read.points.size(); ++i) {
    const double a = read.points[i].energetic_error;
    const double b = result.points[i].energetic_error;
    EXPECT_EQ(std::isnan(a), std::isnan(b)) << i;
    if (!std::isnan(b)) {
      EXPECT_DOUBLE_EQ(a, b);
    }
  }
}

}  // namespace
}  // namespace ceres_gait
