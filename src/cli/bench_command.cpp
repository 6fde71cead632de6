// pathdeform bench (placeholder until the benchmark lands).
#include "commands.hpp"

namespace pathdeform::cli {

Subcommand addBenchCommand(CLI::App& app) {
  Subcommand sub;
  sub.command = app.add_subcommand("bench", "Benchmarks (not yet implemented)");
  sub.run = [] { throw std::runtime_error("bench: not yet implemented"); return 3; };
  return sub;
}

}  // namespace pathdeform::cli
