// pathdeform campaign (placeholder until the campaignmark lands).
#include "commands.hpp"

namespace pathdeform::cli {

Subcommand addCampaignCommand(CLI::App& app) {
  Subcommand sub;
  sub.command = app.add_subcommand("campaign", "Randomized campaigns (not yet implemented)");
  sub.run = [] { throw std::runtime_error("campaign: not yet implemented"); return 3; };
  return sub;
}

}  // namespace pathdeform::cli
