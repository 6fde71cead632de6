#pragma once
/// Subcommands defined outside main.cpp. Each adds itself to the app and returns the function
/// that runs it once parsed; main.cpp maps exceptions to exit codes.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <stdexcept>

namespace pathdeform::cli {

/// Bad input that is not in a scenario file (an unusable --out, an inconsistent option):
/// exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The lock file of an output folder (docs/scenario.md, "Command line").
inline constexpr const char* kLockFileName = ".pathdeform.lock";

/// Throws InputError when `out` cannot name an output folder (empty, not valid UTF-8).
void checkOutputName(const std::string& out);
/// Checks the name, creates `out` (and its parents) and locks it for this process: an flock
/// on `out/.pathdeform.lock`, held until the process ends. Throws InputError when it cannot,
/// or when another run holds the lock.
std::filesystem::path makeOutputDirectory(const std::string& out);
/// Writes text to `file` through a temporary file in the same directory, so that a reader
/// never sees a half-written file. Throws std::runtime_error when it cannot.
void writeAtomically(const std::filesystem::path& file, const std::string& text);

struct Subcommand {
  CLI::App* command = nullptr;
  std::function<int()> run;  ///< returns the exit code
};

/// `pathdeform bench [--quick] [--out DIR]`
Subcommand addBenchCommand(CLI::App& app);
/// `pathdeform campaign --model unicycle|trailer|car|all --count N --seed S --out DIR`
Subcommand addCampaignCommand(CLI::App& app);
/// `pathdeform barn WORLDS_DIR --out DIR`
Subcommand addBarnCommand(CLI::App& app);
/// `pathdeform plan-bench --maps DIR --model M --pairs N --out DIR`
Subcommand addPlanBenchCommand(CLI::App& app);

}  // namespace pathdeform::cli
