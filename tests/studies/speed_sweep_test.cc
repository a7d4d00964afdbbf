// The biped speed sweep (ceres_gait/studies/speed_sweep.h) end to end on a
// small grid (N = 12, v = 0.4 and 0.5, both schemes): the candidates each point
// must have, the winner is the best usable candidate, every result
// directory was solved at its point's speed and scheme, sweep.json reads
// back to the same points, a rerun reuses every candidate, shards and
// --merge join to the same points, the merged sweep's shooting reference
// has an entry per speed and gait with its source's sequence. Also the sweep
// file's and the options' errors.
#include "ceres_gait/studies/speed_sweep.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "ceres_gait/studies/refine.h"
#include "ceres_gait/studies/speed_sweep_file.h"
#include "ceres_gait/studies/speed_sweep_reference.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/small_biped_problem.h"

namespace ceres_gait {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

SpeedSweepOptions SmallSweep(const fs::path& directory) {
  SpeedSweepOptions options;
  options.problem = SmallBipedSpec(12);
  options.speeds = {0.5, 0.4};  // unsorted on purpose
  options.restarts = 0;         // generic starts where the chains begin
  options.penalty_first_stage_starts = true;  // the opt-in starts too
  options.relaxed_warm_start = false;
  options.partial_trapezoid_starts = 1;
  options.jobs = 2;
  options.progress = false;
  options.output_dir = directory.string();
  return options;
}

std::set<std::string> Starts(const SpeedSweepPoint& point) {
  std::set<std::string> starts;
  for (const SweepCandidate& candidate : point.candidates) {
    starts.insert(candidate.start);
  }
  return starts;
}

void ExpectCandidatesAndBest(const fs::path& directory,
                             const SpeedSweepResult& result) {
  const std::vector<SpeedSweepPoint>& points = result.points;
  ASSERT_EQ(points.size(), 4u);
  // By scheme, then ascending speed.
  EXPECT_EQ(points[0].scheme, Scheme::kBackwardEuler);
  EXPECT_DOUBLE_EQ(points[0].speed, 0.4);
  EXPECT_DOUBLE_EQ(points[1].speed, 0.5);
  EXPECT_EQ(points[2].scheme, Scheme::kPartialTrapezoid);
  // The upward chain begins at 0.4 and continues to 0.5, the downward one
  // the other way round; both begin from a generic start, solved by the
  // interior point alone and with an augmented-Lagrangian stage 0. A neighbour
  // pass may add a start from the other speed's best solution (lower_<start> at
  // 0.5, upper_<start> at 0.4) when that was not the chain's own.
  const auto expect_starts = [](const SpeedSweepPoint& point,
                                std::set<std::string> chain,
                                const std::string& pass_prefix) {
    for (const std::string& start : Starts(point)) {
      if (chain.erase(start) == 0) {
        EXPECT_EQ(start.rfind(pass_prefix, 0), 0u) << start;
      }
    }
    EXPECT_TRUE(chain.empty()) << "missing: " << *chain.begin();
  };
  expect_starts(points[0], {"generic", "generic_al_first", "down"}, "upper_");
  expect_starts(points[1], {"generic", "generic_al_first", "up"}, "lower_");
  for (size_t i = 0; i < 2; ++i) {
    // The partial trapezoidal point starts from the best backward-Euler one.
    EXPECT_EQ(Starts(points[2 + i]),
              (std::set<std::string>{"from_" + points[i].start}));
  }
  for (const SpeedSweepPoint& point : points) {
    EXPECT_TRUE(point.usable) << ToString(point.scheme) << " " << point.speed
                              << ": " << point.message;
    EXPECT_GT(point.cost_of_transport, 0.0);
    EXPECT_LT(point.cost_of_transport, 1.0);
    EXPECT_NEAR(point.stride_length, point.speed * point.stride_time, 1e-5);
    for (const SweepCandidate& candidate : point.candidates) {
      if (candidate.usable) {
        EXPECT_LE(point.cost_of_transport, candidate.cost_of_transport);
      }
      // Every candidate was solved at the point's speed and scheme.
      const nlohmann::json written =
          ReadJson(directory / "sweep" / candidate.directory / "result.json");
      EXPECT_EQ(written["scheme"], ToString(point.scheme));
      EXPECT_DOUBLE_EQ(written["problem"]["half_stride"]["speed"].get<double>(),
                       point.speed);
      EXPECT_FALSE(candidate.reused);
    }
  }
}

void ExpectSweepFileReadsBack(const fs::path& directory,
                              const SpeedSweepResult& result) {
  SpeedSweepResult read;
  std::string error;
  ASSERT_TRUE(ReadSpeedSweepFile(
      (directory / "sweep" / "sweep.json").string(), &read, &error))
      << error;
  ASSERT_EQ(read.points.size(), result.points.size());
  for (size_t i = 0; i < read.points.size(); ++i) {
    EXPECT_EQ(read.points[i].scheme, result.points[i].scheme);
    EXPECT_EQ(read.points[i].speed, result.points[i].speed);
    EXPECT_EQ(read.points[i].cost_of_transport,
              result.points[i].cost_of_transport);
    EXPECT_EQ(read.points[i].label, result.points[i].label);
    EXPECT_EQ(read.points[i].directory, result.points[i].directory);
    EXPECT_EQ(read.points[i].candidates.size(),
              result.points[i].candidates.size());
  }
  EXPECT_EQ(read.transitions.size(), result.transitions.size());
}

void ExpectRerunReuses(const fs::path& directory,
                       const SpeedSweepResult& result) {
  SpeedSweepResult again;
  std::string error;
  ASSERT_TRUE(RunSpeedSweep(SmallSweep(directory / "sweep"), &again, &error))
      << error;
  ASSERT_EQ(again.points.size(), result.points.size());
  for (size_t i = 0; i < again.points.size(); ++i) {
    EXPECT_EQ(again.points[i].cost_of_transport,
              result.points[i].cost_of_transport);
    for (const SweepCandidate& candidate : again.points[i].candidates) {
      EXPECT_TRUE(candidate.reused) << candidate.directory;
    }
  }
}

// A finer sweep (N = 16) seeded by the small one: every speed and scheme
// has the start "seed", resampled from the coarse winner, usable, written,
// and no cheaper than the point's winner (its gait label may differ: at
// N = 12 the short double support of a walk can be no knot at all); a seed
// sweep that does not exist is an error naming seed_sweep.
void ExpectSeededFinerSweep(const fs::path& directory,
                            const SpeedSweepResult& coarse) {
  SpeedSweepOptions options = SmallSweep(directory / "seeded");
  options.problem = SmallBipedSpec(16);
  options.seed_sweep = (directory / "sweep").string();
  SpeedSweepResult result;
  std::string error;
  ASSERT_TRUE(RunSpeedSweep(options, &result, &error)) << error;
  ASSERT_EQ(result.points.size(), coarse.points.size());
  for (size_t p = 0; p < result.points.size(); ++p) {
    const SpeedSweepPoint& point = result.points[p];
    SCOPED_TRACE(std::string(ToString(point.scheme)) + " v " +
                 std::to_string(point.speed));
    EXPECT_EQ(point.knots, 16);
    const auto seed =
        std::find_if(point.candidates.begin(),
                     point.candidates.end(),
                     [](const SweepCandidate& c) { return c.start == "seed"; });
    ASSERT_NE(seed, point.candidates.end());
    EXPECT_TRUE(seed->usable);
    EXPECT_TRUE(
        fs::exists(directory / "seeded" / seed->directory / "result.json"));
    EXPECT_LE(point.cost_of_transport, seed->cost_of_transport);
  }
  options.seed_sweep = (directory / "no_such_sweep").string();
  options.output_dir = (directory / "unseeded").string();
  EXPECT_FALSE(RunSpeedSweep(options, &result, &error));
  EXPECT_NE(error.find("seed_sweep"), std::string::npos) << error;
}

void ExpectShardsMerge(const fs::path& directory,
                       const SpeedSweepResult& result) {
  // Both shards run in the sweep's directory, so that they reuse its
  // generic starts; each writes its own part file.
  std::string error;
  for (int shard = 1; shard <= 2; ++shard) {
    SpeedSweepOptions options = SmallSweep(directory / "sweep");
    options.shard_index = shard;
    options.shard_count = 2;
    SpeedSweepResult part;
    ASSERT_TRUE(RunSpeedSweep(options, &part, &error)) << error;
    // One speed per shard, both schemes.
    ASSERT_EQ(part.points.size(), 2u);
    EXPECT_DOUBLE_EQ(part.points[0].speed, shard == 1 ? 0.4 : 0.5);
  }
  EXPECT_TRUE(fs::exists(directory / "sweep" / "sweep_shard1of2.json"));
  EXPECT_TRUE(fs::exists(directory / "sweep" / "sweep_shard2of2.json"));
  const fs::path merged_dir = directory / "merged";
  SpeedSweepResult merged;
  ASSERT_TRUE(MergeSpeedSweeps(
      {(directory / "sweep").string()}, merged_dir.string(), &merged, &error))
      << error;
  ASSERT_EQ(merged.points.size(), result.points.size());
  for (size_t i = 0; i < merged.points.size(); ++i) {
    // A backward-Euler point of the full sweep is at least as good as a
    // shard's: the shard's candidates (the generic starts, reused from the
    // sweep's directory) are a subset of the full sweep's, which adds the
    // warm start from the neighbouring speed. A partial trapezoidal point is
    // started from its own speed's backward-Euler solution, which differs
    // between the two, so its candidates are not nested (with the dogleg
    // trust region the shard's was measured 0.4 % lower); it only has to be
    // usable.
    EXPECT_EQ(merged.points[i].scheme, result.points[i].scheme);
    EXPECT_DOUBLE_EQ(merged.points[i].speed, result.points[i].speed);
    if (result.points[i].scheme == Scheme::kBackwardEuler) {
      EXPECT_LE(result.points[i].cost_of_transport,
                merged.points[i].cost_of_transport);
    }
    EXPECT_TRUE(merged.points[i].usable);
    // Directories are relative to the merged sweep file.
    EXPECT_TRUE(
        fs::exists(merged_dir / merged.points[i].directory / "result.json"))
        << merged.points[i].directory;
  }
  EXPECT_TRUE(fs::exists(merged_dir / "sweep.json"));
}

// The shooting reference of the merged sweep, with a shooting grid far too
// coarse and short to converge (the choices are tested in
// speed_sweep_reference_test.cc; here, that every speed and gait gets its
// entry, that a refinement prescribes its source's contact sequence, and
// that a second run reads the refinements back instead of solving them).
void ExpectShootingReference(const fs::path& directory) {
  const fs::path merged_dir = directory / "merged";
  ShootingOptions shooting;
  shooting.intervals_per_phase = 2;
  shooting.substeps = 1;
  shooting.max_outer_iterations = 2;
  shooting.max_iterations_per_solve = 10;
  shooting.num_threads = 1;
  SpeedSweepResult refined;
  std::string error;
  ASSERT_TRUE(RefineSpeedSweep(
      merged_dir.string(), shooting, &refined, &error, /*progress=*/false))
      << error;
  // 2 speeds x walking, running, swap walking
  const size_t num_gaits = ReferenceGaits().size();
  ASSERT_EQ(num_gaits, 3u);
  const size_t num_references = 2 * num_gaits;
  ASSERT_EQ(refined.references.size(), num_references);
  int attempted = 0;
  for (size_t i = 0; i < refined.references.size(); ++i) {
    const SpeedSweepReference& reference = refined.references[i];
    EXPECT_DOUBLE_EQ(reference.speed, i < num_gaits ? 0.4 : 0.5);
    EXPECT_EQ(reference.gait, ReferenceGaits()[i % num_gaits]);
    if (reference.gait == "swap_walking") {
      // Its sequence is given: L, then R, from the walk's start.
      if (reference.refined.empty()) continue;
      ++attempted;
      EXPECT_EQ(reference.sequence_from, "L,R");
      EXPECT_EQ(
          reference.refined,
          StartToRefine(refined.points, reference.speed, "walking").directory);
      const nlohmann::json written =
          ReadJson(merged_dir / reference.directory / "result.json");
      EXPECT_EQ(written["collocation"]["sequence"], "L,R");
      ASSERT_EQ(written["phases"].size(), 2u);
      EXPECT_EQ(written["phases"][0]["contacts"], nlohmann::json::array({"L"}));
      EXPECT_EQ(written["phases"][1]["contacts"], nlohmann::json::array({"R"}));
      continue;
    }
    const int source = SequenceSource(refined.points, reference.gait);
    if (source < 0) {
      EXPECT_NE(reference.message.find(reference.gait), std::string::npos)
          << reference.message;
      continue;
    }
    ++attempted;
    const nlohmann::json written =
        ReadJson(merged_dir / reference.directory / "result.json");
    EXPECT_EQ(written["method"], "multiple_shooting");
    // The prescribed sequence is recorded: null for the point's own.
    const nlohmann::json& recorded = written["collocation"]["sequence"];
    if (reference.sequence_from == reference.refined) {
      EXPECT_TRUE(recorded.is_null()) << recorded;
    } else {
      ASSERT_TRUE(recorded.is_string()) << recorded;
      const std::string text = recorded.get<std::string>();
      EXPECT_EQ(text.substr(0, 1), "@");
      EXPECT_NE(text.find(reference.sequence_from), std::string::npos) << text;
    }
    // The contact sets of the prescribed sequence, by name (biped: L, R).
    CollocationResult start;
    std::vector<ShootingPhase> expected;
    ASSERT_TRUE(ReadCollocationResult(
        (merged_dir / reference.refined).string(), &start, &error))
        << error;
    ASSERT_TRUE(ParseContactSequence(
        start.spec,
        "@" + (merged_dir / reference.sequence_from).string(),
        shooting,
        &expected,
        &error))
        << error;
    ASSERT_EQ(written["phases"].size(), expected.size());
    for (size_t p = 0; p < expected.size(); ++p) {
      std::vector<std::string> names;
      if (expected[p].closed & 1u) names.push_back("L");
      if (expected[p].closed & 2u) names.push_back("R");
      EXPECT_EQ(
          written["phases"][p]["contacts"].get<std::vector<std::string>>(),
          names)
          << reference.directory << " phase " << p;
    }
  }
  std::printf("[ reference ] %d of %zu references had a sequence source\n",
              attempted,
              num_references);
  const nlohmann::json sweep = ReadJson(merged_dir / "sweep.json");
  EXPECT_EQ(sweep["reference"].size(), num_references);
  SpeedSweepResult again;
  ASSERT_TRUE(RefineSpeedSweep(
      merged_dir.string(), shooting, &again, &error, /*progress=*/false))
      << error;
  ASSERT_EQ(again.references.size(), num_references);
  for (size_t i = 0; i < num_references; ++i) {
    if (refined.references[i].refined.empty()) continue;
    EXPECT_TRUE(again.references[i].reused) << again.references[i].directory;
    EXPECT_EQ(again.references[i].usable, refined.references[i].usable);
    EXPECT_EQ(again.references[i].phases_at_lower_bound,
              refined.references[i].phases_at_lower_bound);
  }
  // A reused reference whose phase the solve left at the lower bound of its
  // duration says so (read from its result.json).
  bool marked_one = false;
  for (size_t i = 0; i < num_references && !marked_one; ++i) {
    if (refined.references[i].refined.empty()) continue;
    const fs::path file =
        merged_dir / refined.references[i].directory / "result.json";
    const nlohmann::json original = ReadJson(file);
    nlohmann::json collapsed = original;
    collapsed["phases"][0]["duration"] = shooting.min_phase_duration;
    const nlohmann::json contacts = collapsed["phases"][0]["contacts"];
    std::string name;
    for (const nlohmann::json& contact : contacts) {
      name += contact.get<std::string>();
    }
    std::ofstream(file) << collapsed.dump();
    SpeedSweepResult marked;
    ASSERT_TRUE(RefineSpeedSweep(
        merged_dir.string(), shooting, &marked, &error, /*progress=*/false))
        << error;
    EXPECT_TRUE(marked.references[i].reused);
    EXPECT_EQ(marked.references[i].phases_at_lower_bound,
              name.empty() ? "flight" : name);
    std::ofstream(file) << original.dump(1) << "\n";
    marked_one = true;
  }
  EXPECT_TRUE(marked_one);
  // A refinement that records another prescribed sequence, or another
  // iteration budget per inner solve, or none of the end-state contact rows
  // (written before they were the default: solved without them), or another
  // lower bound of a phase's duration, is solved again; the others are
  // reused. The four are solved two at a time, each
  // on one Ceres thread as in the first run, so each must come out as the
  // first run's serial solve did, to the last bit.
  std::vector<size_t> refined_indices;
  for (size_t i = 0; i < num_references; ++i) {
    if (!refined.references[i].refined.empty()) refined_indices.push_back(i);
  }
  ASSERT_GE(refined_indices.size(), 4u);
  const size_t other_sequence = refined_indices[0];
  const size_t other_budget = refined_indices[1];
  const size_t without_end_rows = refined_indices[2];
  const size_t other_bound = refined_indices[3];
  const auto file_of = [&](size_t i) {
    return merged_dir / refined.references[i].directory / "result.json";
  };
  nlohmann::json changed = ReadJson(file_of(other_sequence));
  changed["collocation"]["sequence"] = "@another/point";
  std::ofstream(file_of(other_sequence)) << changed.dump();
  changed = ReadJson(file_of(other_budget));
  changed["shooting"]["iterations_per_solve"] =
      shooting.max_iterations_per_solve + 1;
  std::ofstream(file_of(other_budget)) << changed.dump();
  changed = ReadJson(file_of(without_end_rows));
  ASSERT_EQ(changed["shooting"]["end_contact_constraints"], true);
  changed["shooting"].erase("end_contact_constraints");
  std::ofstream(file_of(without_end_rows)) << changed.dump();
  changed = ReadJson(file_of(other_bound));
  ASSERT_EQ(changed["shooting"]["min_phase_duration"],
            shooting.min_phase_duration);
  changed["shooting"]["min_phase_duration"] = 2.0 * shooting.min_phase_duration;
  std::ofstream(file_of(other_bound)) << changed.dump();
  SpeedSweepResult third;
  ASSERT_TRUE(RefineSpeedSweep(merged_dir.string(),
                               shooting,
                               &third,
                               &error,
                               /*progress=*/false,
                               /*jobs=*/2))
      << error;
  ASSERT_EQ(third.references.size(), num_references);
  for (size_t i : refined_indices) {
    const bool changed_here = i == other_sequence || i == other_budget ||
                              i == without_end_rows || i == other_bound;
    EXPECT_EQ(third.references[i].reused, !changed_here)
        << third.references[i].directory;
    EXPECT_EQ(third.references[i].speed, refined.references[i].speed);
    EXPECT_EQ(third.references[i].gait, refined.references[i].gait);
    EXPECT_EQ(third.references[i].usable, refined.references[i].usable)
        << third.references[i].directory;
    EXPECT_EQ(third.references[i].cost_of_transport,
              refined.references[i].cost_of_transport)
        << third.references[i].directory;
  }
  EXPECT_NE(ReadJson(file_of(other_sequence))["collocation"]["sequence"],
            "@another/point");
  EXPECT_EQ(ReadJson(file_of(other_budget))["shooting"]["iterations_per_solve"],
            shooting.max_iterations_per_solve);
  EXPECT_EQ(ReadJson(file_of(
                without_end_rows))["shooting"]["end_contact_constraints"],
            true);
  EXPECT_EQ(ReadJson(file_of(other_bound))["shooting"]["min_phase_duration"],
            shooting.min_phase_duration);

  // Finer grids: each reference saved on the first grid of the chain is
  // continued from its saved solution (not solved again), so its first grid
  // is the one read back; a second run reads the whole chain back. A grid
  // that is not a multiple of the one before is refused.
  // The merged sweep's references on 2 and then 4 intervals, one at a time.
  const auto refine_on_two_grids = [&](const ShootingOptions& options,
                                       SpeedSweepResult* refined_again) {
    return RefineSpeedSweep(merged_dir.string(),
                            options,
                            refined_again,
                            &error,
                            /*progress=*/false,
                            /*jobs=*/1,
                            /*finer_intervals=*/{4});
  };
  SpeedSweepResult chained;
  ASSERT_TRUE(refine_on_two_grids(shooting, &chained)) << error;
  ASSERT_EQ(chained.references.size(), num_references);
  for (size_t i : refined_indices) {
    const SpeedSweepReference& reference = chained.references[i];
    EXPECT_FALSE(reference.reused) << reference.directory;
    ASSERT_EQ(reference.grids.size(), 2u) << reference.directory;
    EXPECT_EQ(reference.grids[0].intervals_per_phase, 2);
    EXPECT_EQ(reference.grids[1].intervals_per_phase, 4);
    EXPECT_EQ(reference.grids[0].cost_of_transport,
              third.references[i].cost_of_transport)
        << reference.directory;
    EXPECT_EQ(reference.grids[1].cost_of_transport,
              reference.cost_of_transport);
    const nlohmann::json written = ReadJson(file_of(i));
    EXPECT_EQ(written["shooting"]["intervals_per_phase"], 4);
    EXPECT_EQ(written["shooting"]["grids"].size(), 2u);
  }
  const nlohmann::json chained_sweep = ReadJson(merged_dir / "sweep.json");
  EXPECT_EQ(chained_sweep["reference"][refined_indices[0]]["grids"].size(), 2u);
  const std::string table = SpeedSweepTable(chained);
  EXPECT_NE(table.find("grids of v "), std::string::npos) << table;
  SpeedSweepResult chained_again;
  ASSERT_TRUE(refine_on_two_grids(shooting, &chained_again)) << error;
  for (size_t i : refined_indices) {
    EXPECT_TRUE(chained_again.references[i].reused)
        << chained_again.references[i].directory;
    EXPECT_EQ(chained_again.references[i].cost_of_transport,
              chained.references[i].cost_of_transport);
    EXPECT_EQ(chained_again.references[i].grids.size(), 2u);
  }
  // Asked for the first grid only, the longer chain is read back, not
  // overwritten by the coarser solve.
  SpeedSweepResult coarse_again;
  ASSERT_TRUE(RefineSpeedSweep(
      merged_dir.string(), shooting, &coarse_again, &error, /*progress=*/false))
      << error;
  for (size_t i : refined_indices) {
    EXPECT_TRUE(coarse_again.references[i].reused);
    EXPECT_EQ(coarse_again.references[i].grids.size(), 2u);
    EXPECT_EQ(ReadJson(file_of(i))["shooting"]["grids"].size(), 2u);
  }
  SpeedSweepResult refused;
  EXPECT_FALSE(RefineSpeedSweep(merged_dir.string(),
                                shooting,
                                &refused,
                                &error,
                                /*progress=*/false,
                                /*jobs=*/1,
                                /*finer_intervals=*/{3}));
  EXPECT_NE(error.find("multiple"), std::string::npos) << error;

  // After a stop request no reference starts: the one marked interrupted (a
  // stop ended its solve) is left as it is, the others are read back. The
  // next run solves the interrupted one again, from the start, to the same
  // point as before.
  const size_t stopped = refined_indices[0];
  nlohmann::json marked = ReadJson(file_of(stopped));
  marked["interrupted"] = true;
  std::ofstream(file_of(stopped)) << marked.dump();
  std::atomic<bool> stop{true};
  ShootingOptions stopping = shooting;
  stopping.stop_requested = &stop;
  SpeedSweepResult not_started;
  ASSERT_TRUE(refine_on_two_grids(stopping, &not_started)) << error;
  for (size_t i : refined_indices) {
    EXPECT_EQ(not_started.references[i].reused, i != stopped);
  }
  EXPECT_EQ(not_started.references[stopped].message,
            "interrupted before it started");
  EXPECT_FALSE(not_started.references[stopped].usable);
  EXPECT_EQ(ReadJson(file_of(stopped))["interrupted"], true);
  SpeedSweepResult resolved;
  ASSERT_TRUE(refine_on_two_grids(shooting, &resolved)) << error;
  EXPECT_FALSE(resolved.references[stopped].reused);
  EXPECT_EQ(resolved.references[stopped].cost_of_transport,
            chained.references[stopped].cost_of_transport);
  EXPECT_FALSE(ReadJson(file_of(stopped)).contains("interrupted"));
  // A saved reference whose fields have the wrong JSON type is solved again
  // (nlohmann's type errors are not thrown out of the sweep).
  nlohmann::json mistyped = ReadJson(file_of(stopped));
  mistyped["interrupted"] = "no";
  mistyped["shooting"]["substeps"] = "eight";
  std::ofstream(file_of(stopped)) << mistyped.dump();
  SpeedSweepResult retyped;
  ASSERT_TRUE(refine_on_two_grids(shooting, &retyped)) << error;
  EXPECT_FALSE(retyped.references[stopped].reused);
  EXPECT_EQ(retyped.references[stopped].cost_of_transport,
            chained.references[stopped].cost_of_transport);
}

// One test (one process, one solve of the small sweep) for all the checks.
TEST(SpeedSweep, SmallSweepEndToEnd) {
  const fs::path directory =
      fs::temp_directory_path() /
      ("ceres_gait_speed_sweep_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  SpeedSweepResult result;
  std::string error;
  ASSERT_TRUE(RunSpeedSweep(SmallSweep(directory / "sweep"), &result, &error))
      << error;
  {
    SCOPED_TRACE("candidates and winners");
    ExpectCandidatesAndBest(directory, result);
  }
  {
    SCOPED_TRACE("sweep.json");
    ExpectSweepFileReadsBack(directory, result);
  }
  {
    SCOPED_TRACE("rerun");
    ExpectRerunReuses(directory, result);
  }
  {
    SCOPED_TRACE("shards and merge");
    ExpectShardsMerge(directory, result);
  }
  {
    SCOPED_TRACE("seeded finer sweep");
    ExpectSeededFinerSweep(directory, result);
  }
  {
    SCOPED_TRACE("shooting reference");
    ExpectShootingReference(directory);
  }
  fs::remove_all(directory);
}

// A full-stride problem sweeps too (the quadruped's kind): the biped at
// N = 12 as a full stride, backward Euler only. Every point's stride is the
// whole grid, so its length is v times its stride time (a half stride's
// would be counted twice), and a rerun reads each candidate back at its
// speed from full_stride.speed; an interrupted candidate is solved again,
// and a sweep asked to stop starts none.
TEST(SpeedSweep, FullStrideSweepsAndReadsBack) {
  const fs::path directory =
      fs::temp_directory_path() /
      ("ceres_gait_full_stride_sweep_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  SpeedSweepOptions options = SmallSweep(directory);
  options.problem.half_stride = false;
  options.problem.full_stride = true;
  options.schemes = {Scheme::kBackwardEuler};
  options.neighbour_passes = 0;
  options.penalty_first_stage_starts = false;
  SpeedSweepResult result;
  std::string error;
  ASSERT_TRUE(RunSpeedSweep(options, &result, &error)) << error;
  ASSERT_EQ(result.points.size(), 2u);
  for (const SpeedSweepPoint& point : result.points) {
    SCOPED_TRACE(point.speed);
    EXPECT_EQ(point.scheme, Scheme::kBackwardEuler);
    EXPECT_GT(point.stride_time, 0.0);
    EXPECT_NEAR(point.stride_length, point.speed * point.stride_time, 1e-3);
    const nlohmann::json written =
        ReadJson(directory / point.directory / "result.json");
    EXPECT_TRUE(written["problem"].contains("full_stride"));
    EXPECT_FALSE(written["problem"].contains("half_stride"));
  }
  SpeedSweepResult again;
  ASSERT_TRUE(RunSpeedSweep(options, &again, &error)) << error;
  ASSERT_EQ(again.points.size(), result.points.size());
  for (size_t i = 0; i < again.points.size(); ++i) {
    for (const SweepCandidate& candidate : again.points[i].candidates) {
      EXPECT_TRUE(candidate.reused) << candidate.directory;
    }
    EXPECT_EQ(again.points[i].cost_of_transport,
              result.points[i].cost_of_transport);
  }
  // A candidate written as interrupted is solved again, not reused.
  const fs::path interrupted =
      directory / result.points[0].directory / "result.json";
  nlohmann::json document = ReadJson(interrupted);
  document["termination"] = "INTERRUPTED";
  document["usable"] = false;
  std::ofstream(interrupted) << document.dump();
  SpeedSweepResult resumed;
  ASSERT_TRUE(RunSpeedSweep(options, &resumed, &error)) << error;
  for (const SweepCandidate& candidate : resumed.points[0].candidates) {
    EXPECT_EQ(candidate.reused,
              candidate.directory != result.points[0].directory)
        << candidate.directory;
  }
  EXPECT_EQ(resumed.points[0].cost_of_transport,
            result.points[0].cost_of_transport);
  EXPECT_NE(ReadJson(interrupted)["termination"], "INTERRUPTED");
  // Once a stop is requested no candidate starts: nothing is solved or
  // written, and the sweep still returns its (empty) points.
  const fs::path stopped_dir = directory / "stopped";
  std::atomic<bool> stop{true};
  options.output_dir = stopped_dir.string();
  options.problem.homotopy.stop_requested = &stop;
  SpeedSweepResult stopped;
  ASSERT_TRUE(RunSpeedSweep(options, &stopped, &error)) << error;
  EXPECT_TRUE(stopped.points.empty());
  EXPECT_FALSE(fs::exists(stopped_dir / "backward_euler"));
  fs::remove_all(directory);
}

TEST(SpeedSweepOptionsTest, BadOptionsAreOneLineErrorsNamingTheSetting) {
  SpeedSweepOptions options;
  std::string error;
  ASSERT_TRUE(LoadProblem("hopper_hop", &options.problem, &error)) << error;
  options.speeds = {0.3};
  options.output_dir =
      (fs::temp_directory_path() / "ceres_gait_must_not_exist").string();
  SpeedSweepResult result;
  EXPECT_FALSE(RunSpeedSweep(options, &result, &error));
  EXPECT_NE(error.find("half_stride"), std::string::npos) << error;
  EXPECT_NE(error.find("full_stride"), std::string::npos) << error;
  ASSERT_TRUE(LoadProblem("biped", &options.problem, &error)) << error;
  options.shard_index = 3;
  options.shard_count = 2;
  EXPECT_FALSE(RunSpeedSweep(options, &result, &error));
  EXPECT_NE(error.find("--shard"), std::string::npos) << error;
  options.shard_index = options.shard_count = 1;
  options.speeds = {0.3, -0.1};
  EXPECT_FALSE(RunSpeedSweep(options, &result, &error));
  EXPECT_NE(error.find("speed"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(options.output_dir));
}

TEST(SpeedSweepFileTest, MalformedFilesNameTheField) {
  const fs::path path =
      fs::temp_directory_path() /
      ("ceres_gait_bad_sweep_" + std::to_string(::getpid()) + ".json");
  const auto expect_error = [&](const std::string& text,
                                const std::string& field) {
    std::ofstream(path) << text;
    SpeedSweepResult result;
    std::string error;
    EXPECT_FALSE(ReadSpeedSweepFile(path.string(), &result, &error)) << text;
    EXPECT_NE(error.find(field), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  };
  expect_error("{", "JSON");
  expect_error(R"({"problem": "biped", "parameter": "apex_height",
                   "wall_time_s": 1, "points": []})",
               "parameter");
  expect_error(R"({"problem": "biped", "parameter": "speed",
                   "wall_time_s": 1, "points": [{"scheme": "rk4"}]})",
               "points[0].scheme");
  expect_error(R"({"problem": "biped", "parameter": "speed",
                   "wall_time_s": 1,
                   "points": [{"scheme": "backward_euler"}]})",
               "points[0].speed");
  fs::remove(path);
}

}  // namespace
}  // namespace ceres_gait
