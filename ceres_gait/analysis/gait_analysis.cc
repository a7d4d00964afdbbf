#include "ceres_gait/analysis/gait_analysis.h"

#include <algorithm>

#include "ceres_gait/analysis/quadruped_gait_label.h"
#include "glog/logging.h"

namespace ceres_gait {

int CountHumps(const std::vector<double>& forces, double relative_prominence) {
  // Pad with zero force on both sides: a stance starts and ends unloaded.
  std::vector<double> f;
  f.reserve(forces.size() + 2);
  f.push_back(0.0);
  f.insert(f.end(), forces.begin(), forces.end());
  f.push_back(0.0);
  const double peak = *std::max_element(f.begin(), f.end());
  if (!(peak > 0.0)) return 0;
  const int n = static_cast<int>(f.size());
  int humps = 0;
  for (int i = 1; i + 1 < n; ++i) {
    // A plateau counts once, at its first sample.
    if (!(f[i] > f[i - 1])) continue;
    int j = i;
    while (j + 1 < n && f[j + 1] == f[i]) ++j;
    if (j + 1 >= n || !(f[j + 1] < f[i])) continue;
    // Topographic prominence: the higher of the lowest points on each side
    // before the force rises above this peak again (or the stance ends). Of
    // two equal peaks the later one is the higher (the search to the right
    // stops at an equal peak, the search to the left does not), so that an
    // exactly symmetric double hump counts twice only if its valley is deep.
    double left_min = f[i];
    for (int a = i - 1; a >= 0 && f[a] <= f[i]; --a) {
      left_min = std::min(left_min, f[a]);
    }
    double right_min = f[i];
    for (int b = j + 1; b < n && f[b] < f[i]; ++b) {
      right_min = std::min(right_min, f[b]);
    }
    const double prominence = f[i] - std::max(left_min, right_min);
    if (prominence >= relative_prominence * peak) ++humps;
    i = j;
  }
  return humps;
}

GaitAnalysis AnalyseGait(const std::vector<std::vector<double>>& normal_forces,
                         double time_step,
                         const std::vector<int>& mirror,
                         bool cyclic,
                         const GaitAnalysisOptions& options) {
  GaitAnalysis analysis;
  const int num_contacts = static_cast<int>(normal_forces.size());
  if (num_contacts == 0 || normal_forces[0].empty()) return analysis;
  CHECK(mirror.empty() || static_cast<int>(mirror.size()) == num_contacts)
      << "a half stride's mirror names a partner for every contact";
  // The full stride's forces: the half stride, then its mirror.
  std::vector<std::vector<double>> forces = normal_forces;
  for (int c = 0; c < static_cast<int>(mirror.size()); ++c) {
    CHECK(mirror[c] >= 0 && mirror[c] < num_contacts);
    forces[c].insert(forces[c].end(),
                     normal_forces[mirror[c]].begin(),
                     normal_forces[mirror[c]].end());
  }
  const int num_intervals = static_cast<int>(forces[0].size());
  analysis.stride_time = num_intervals * time_step;
  analysis.in_contact.assign(num_contacts,
                             std::vector<bool>(num_intervals, false));
  for (int c = 0; c < num_contacts; ++c) {
    CHECK_EQ(static_cast<int>(forces[c].size()), num_intervals);
    for (int j = 0; j < num_intervals; ++j) {
      analysis.in_contact[c][j] =
          forces[c][j] > options.contact_force_threshold;
    }
  }
  int all = 0, none = 0, any_contact = 0;
  analysis.duty_factors.assign(num_contacts, 0.0);
  for (int j = 0; j < num_intervals; ++j) {
    int count = 0;
    for (int c = 0; c < num_contacts; ++c) {
      if (analysis.in_contact[c][j]) {
        ++count;
        analysis.duty_factors[c] += 1.0 / num_intervals;
      }
    }
    all += count == num_contacts;
    none += count == 0;
    any_contact += count > 0;
  }
  analysis.double_support_fraction =
      num_contacts > 1 ? static_cast<double>(all) / num_intervals : 0.0;
  analysis.flight_fraction = static_cast<double>(none) / num_intervals;

  // Stances: maximal runs of contact, wrapping around on a cyclic grid.
  for (int c = 0; c < num_contacts; ++c) {
    const std::vector<bool>& on = analysis.in_contact[c];
    if (std::all_of(on.begin(), on.end(), [](bool b) { return b; })) {
      Stance stance{c, 0.0, analysis.stride_time, 0.0, 0};
      stance.peak_force = *std::max_element(forces[c].begin(), forces[c].end());
      // A foot that never lifts: count humps over the whole stride.
      stance.humps = CountHumps(forces[c], options.hump_prominence);
      analysis.stances.push_back(stance);
      continue;
    }
    // Start scanning just after a non-contact interval.
    int first = 0;
    if (cyclic) {
      while (on[first]) ++first;
    }
    for (int step = 0; step < num_intervals;) {
      const int j = (first + step) % num_intervals;
      if (!on[j]) {
        ++step;
        continue;
      }
      std::vector<double> run;
      const int start = j;
      while (step < num_intervals && on[(first + step) % num_intervals]) {
        run.push_back(forces[c][(first + step) % num_intervals]);
        ++step;
      }
      Stance stance;
      stance.contact = c;
      stance.start_time = start * time_step;
      stance.duration = run.size() * time_step;
      stance.peak_force = *std::max_element(run.begin(), run.end());
      stance.humps = CountHumps(run, options.hump_prominence);
      analysis.stances.push_back(stance);
    }
  }
  for (const Stance& stance : analysis.stances) {
    analysis.max_humps = std::max(analysis.max_humps, stance.humps);
  }
  std::vector<const Stance*> by_start;
  for (const Stance& stance : analysis.stances) by_start.push_back(&stance);
  std::stable_sort(
      by_start.begin(), by_start.end(), [](const Stance* a, const Stance* b) {
        return a->start_time < b->start_time;
      });
  for (const Stance* stance : by_start) {
    analysis.footfall_order.push_back(stance->contact);
  }
  const int num_footfalls = static_cast<int>(analysis.footfall_order.size());
  for (int i = 0; num_contacts > 1 && num_footfalls > 1 && i < num_footfalls;
       ++i) {
    const int next = (i + 1) % num_footfalls;
    if (!cyclic && next == 0) break;
    if (analysis.footfall_order[i] == analysis.footfall_order[next]) {
      analysis.alternating = false;
    }
  }

  if (num_contacts == 4 && !analysis.stances.empty()) {
    analysis.label = QuadrupedGaitLabel(analysis);
  } else if (analysis.stances.empty() || any_contact == 0 || num_contacts > 2) {
    analysis.label = "other";
  } else if (none == 0 && all == num_intervals) {
    analysis.label = "standing";
  } else if (none > 0) {
    if (num_contacts == 1 || all >= 0.5 * any_contact) {
      analysis.label = "hopping";
    } else if (!analysis.alternating) {
      analysis.label = "skipping";
    } else {
      analysis.label = all == 0 ? "running" : "other";
    }
  } else if (analysis.max_humps >= 2 || analysis.double_support_fraction >
                                            options.elastic_double_support) {
    analysis.label = "walking";
  } else {
    analysis.label = "elastic_walking";
  }
  return analysis;
}

GaitAnalysis AnalyseGait(const GaitProblem& problem,
                         const GaitAnalysisOptions& options) {
  const Trajectory& trajectory = problem.trajectory();
  std::vector<std::vector<double>> forces(problem.num_contacts());
  for (int c = 0; c < problem.num_contacts(); ++c) {
    for (int k = 1; k < trajectory.num_knots(); ++k) {
      forces[c].push_back(trajectory.lambda(k)[problem.normal_force_index(c)]);
    }
  }
  return AnalyseGait(forces,
                     trajectory.h_value(),
                     problem.MirroredContacts(),
                     problem.cyclic(),
                     options);
}

}  // namespace ceres_gait
