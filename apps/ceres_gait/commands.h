// The subcommands of ceres_gait and the flags each one takes: the table
// behind `ceres_gait help COMMAND` (that command's flags with their
// defaults) and behind the refusal of a flag that does not belong to the
// command (exit 2, naming the flag).
#ifndef CERES_GAIT_APPS_CERES_GAIT_COMMANDS_H_
#define CERES_GAIT_APPS_CERES_GAIT_COMMANDS_H_

#include <set>
#include <string>
#include <vector>

namespace ceres_gait {
namespace cli {

struct Command {
  std::string name;                // solve, check, ...
  std::string synopsis;            // the usage lines after "ceres_gait "
  std::string summary;             // one line for the command list
  std::string details;             // a paragraph for `help COMMAND`
  std::vector<std::string> flags;  // the names of the flags it takes
};

// Every command, in the order of the usage text.
const std::vector<Command>& Commands();

// The command of that name, or null.
const Command* FindCommand(const std::string& name);

// The names of the flags of any command.
const std::set<std::string>& AllFlagNames();

// Empty when every flag in `set_flags` belongs to `command`; otherwise the
// one-line error naming the first that does not, and what to use instead
// where there is an equivalent.
std::string ForeignFlagError(const Command& command,
                             const std::set<std::string>& set_flags);

// The text of `ceres_gait help` / `--help`: commands, exit codes.
std::string GeneralHelp();
// The text of `ceres_gait help COMMAND` / `COMMAND --help`: its synopsis,
// details and flags with their defaults.
std::string CommandHelp(const Command& command);

}  // namespace cli
}  // namespace ceres_gait

#endif  // CERES_GAIT_APPS_CERES_GAIT_COMMANDS_H_
