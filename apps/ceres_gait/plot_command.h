// `ceres_gait plot DIR`: draws the figures of a result, sweep or comparison
// directory by running the matching plotting script under scripts/:
//   DIR/sweep.json of a speed sweep     plot_sweep.py DIR (Figs. 6-9, GIFs)
//   DIR/sweep.json of an apex sweep     plot_active_hopper.py sweep DIR
//   DIR/comparison.json                 plot_passive_hopper.py DIR
//   DIR/result.json of the quadruped    plot_quadruped.py gait DIR DIR and
//                                       plot_quadruped.py animate
//                                       DIR/animation.gif DIR
//   DIR/result.json of the biped        plot_biped.py gait DIR DIR and
//   (half or full stride)               plot_biped.py animate
//                                       DIR/animation.gif DIR
//   DIR/result.json otherwise           plot_active_hopper.py trajectories
//                                       DIR/trajectory DIR
// The scripts are found in $CERES_GAIT_SCRIPTS_DIR, else in the installed
// share/ceres_gait/scripts beside the binary's bin/ (as `cmake --install`
// and the Debian package lay them out), else in the source tree's scripts/
// (compiled in, for the binary in the build tree); the interpreter is
// $CERES_GAIT_PYTHON, else /usr/bin/python3 (Debian's, which has matplotlib
// from scripts/setup.sh).
#ifndef CERES_GAIT_APPS_CERES_GAIT_PLOT_COMMAND_H_
#define CERES_GAIT_APPS_CERES_GAIT_PLOT_COMMAND_H_

#include <string>
#include <vector>

namespace ceres_gait {
namespace cli {

// The directory holding the plotting and report scripts (see above).
std::string ScriptsDirectory();

// The Python interpreter that runs them (see above).
std::string PythonInterpreter();

// The argument vector (interpreter first) that plots `directory`. False
// with a one-line *error when the directory holds nothing to plot.
bool PlotCommandFor(const std::string& directory,
                    std::vector<std::string>* command,
                    std::string* error);

// Runs `command` and waits; its exit status (127 when it cannot start).
int RunCommand(const std::vector<std::string>& command);

}  // namespace cli
}  // namespace ceres_gait

#endif  // CERES_GAIT_APPS_CERES_GAIT_PLOT_COMMAND_H_
