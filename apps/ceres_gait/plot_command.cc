// `ceres_gait plot`: which script draws a result directory (a speed or apex
// sweep, a gait atlas, a comparison, a gait of a legged model, the hopper's
// trajectories), where the scripts and the interpreter are, and running them.
#include "apps/ceres_gait/plot_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "nlohmann/json.hpp"

#ifndef CERES_GAIT_SCRIPTS_DIR
#define CERES_GAIT_SCRIPTS_DIR "scripts"
#endif
// The installed scripts relative to the installed binary's directory.
#ifndef CERES_GAIT_INSTALLED_SCRIPTS_DIR
#define CERES_GAIT_INSTALLED_SCRIPTS_DIR "../share/ceres_gait/scripts"
#endif

namespace ceres_gait {
namespace cli {
namespace {

std::string Environment(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : fallback;
}

// The parsed JSON file, or false when it does not exist or is malformed.
bool ReadJson(const std::string& path,
              nlohmann::json* document,
              bool* exists,
              std::string* error) {
  std::ifstream file(path);
  *exists = static_cast<bool>(file);
  if (!*exists) return false;
  std::stringstream text;
  text << file.rdbuf();
  try {
    *document = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& parse_error) {
    *error = path + ": JSON: " + parse_error.what();
    return false;
  }
  return true;
}

// The gait script (stick figures, forces, an animation) that draws a
// legged model's result; "" for a model without one (the hopper: its
// trajectories). The one place `plot` reads a model's name.
std::string GaitScriptOf(const nlohmann::json& result) {
  static const std::map<std::string, std::string> kGaitScripts = {
      {"planar_biped", "plot_biped.py"},
      {"planar_quadruped", "plot_quadruped.py"},
  };
  if (!result.is_object()) return "";
  const nlohmann::json model = result.value("model", nlohmann::json());
  if (!model.is_object() || !model.contains("name") ||
      !model["name"].is_string()) {
    return "";
  }
  const auto found = kGaitScripts.find(model["name"].get<std::string>());
  return found == kGaitScripts.end() ? "" : found->second;
}

}  // namespace

std::string ScriptsDirectory() {
  const char* value = std::getenv("CERES_GAIT_SCRIPTS_DIR");
  if (value != nullptr && *value != '\0') return value;
  std::error_code error;
  const std::filesystem::path binary =
      std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed =
        binary.parent_path() / CERES_GAIT_INSTALLED_SCRIPTS_DIR;
    if (std::filesystem::is_regular_file(installed / "result_files.py",
                                         error)) {
      return installed.lexically_normal().string();
    }
  }
  return CERES_GAIT_SCRIPTS_DIR;
}

std::string PythonInterpreter() {
  return Environment("CERES_GAIT_PYTHON", "/usr/bin/python3");
}

bool PlotCommandFor(const std::string& directory,
                    std::vector<std::string>* command,
                    std::string* error) {
  const std::string scripts = ScriptsDirectory();
  const std::string python = PythonInterpreter();
  nlohmann::json document;
  bool exists = false;
  error->clear();
  if (ReadJson(directory + "/sweep.json", &document, &exists, error)) {
    if (document.value("parameter", "") == "speed") {
      *command = {python, scripts + "/plot_sweep.py", directory};
    } else {
      *command = {
          python, scripts + "/plot_active_hopper.py", "sweep", directory};
    }
    return true;
  }
  if (exists) return false;
  std::ifstream atlas(directory + "/atlas.json");
  if (atlas) {
    *command = {python, scripts + "/plot_atlas.py", directory};
    return true;
  }
  std::ifstream comparison(directory + "/comparison.json");
  if (comparison) {
    *command = {python, scripts + "/plot_passive_hopper.py", directory};
    return true;
  }
  if (ReadJson(directory + "/result.json", &document, &exists, error)) {
    const std::string gait_script = GaitScriptOf(document);
    if (!gait_script.empty()) {
      // Two runs of the gait script: a shell runs them in turn and fails
      // with the first.
      *command = {"/bin/sh",
                  "-c",
                  "\"$0\" \"$1\"/$3 gait \"$2\" \"$2\" && "
                  "\"$0\" \"$1\"/$3 animate \"$2\"/animation.gif \"$2\"",
                  python,
                  scripts,
                  directory,
                  gait_script};
    } else {
      *command = {python,
                  scripts + "/plot_active_hopper.py",
                  "trajectories",
                  directory + "/trajectory",
                  directory};
    }
    return true;
  }
  if (!exists) {
    *error = "plot: " + directory +
             " holds no sweep.json, atlas.json, comparison.json or result.json";
  }
  return false;
}

int RunCommand(const std::vector<std::string>& command) {
  std::vector<char*> arguments;
  for (const std::string& argument : command) {
    arguments.push_back(const_cast<char*>(argument.c_str()));
  }
  arguments.push_back(nullptr);
  const pid_t child = fork();
  if (child < 0) return 127;
  if (child == 0) {
    execv(arguments[0], arguments.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(child, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace cli
}  // namespace ceres_gait
