#pragma once
// What the command line's subcommands share: number ranges that refuse NaN,
// seeds, --set overrides, and the network commands' options.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "marssim/app/commands.hpp"
#include "marssim/core/text_fields.hpp"

namespace marssim::app::cli {

/// A number option's value: finite and within [lo, hi] ((lo, hi] when
/// `lo_open`), the same ranges the scene files use. CLI11's own Range lets NaN
/// through and parses "inf".
inline CLI::Validator Bounded(double lo, double hi, bool lo_open = false) {
  std::ostringstream d;
  d << (lo_open ? "in (" : "in [") << lo << ", " << hi << "]";
  const std::string range = d.str();
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const bool inside = lo_open ? v > lo : v >= lo;
        if (text.empty() || *end != '\0' || !std::isfinite(v) || !inside || v > hi) {
          return "'" + text + "': expected a number " + range;
        }
        return "";
      },
      range);
}

/// A seed: an integer in [0, 2^63 − 1], as in scene files (CLI11 would wrap
/// "-1" to 2^64 − 1 and clamp 2^64).
template <class Target>
CLI::Option* AddSeed(CLI::App* app, Target& target, const std::string& help) {
  return app
      ->add_option_function<std::string>(
          "--seed",
          [&target](const std::string& text) { target = marssim::core::ParseSeed(text, "--seed"); },
          help)
      ->type_name("INT in [0, 2^63-1]");
}

/// `--set KEY=VALUE`, repeatable: scene values overridden before the strict loader reads them.
inline CLI::Option* AddOverrides(CLI::App* app, std::vector<marssim::core::YamlOverride>& target) {
  return app
      ->add_option_function<std::vector<std::string>>(
          "--set",
          [&target](const std::vector<std::string>& texts) {
            for (const std::string& t : texts) target.push_back(marssim::core::ParseOverride(t));
          },
          "Override a scene value, e.g. --set vehicles[0].lasers[0].turret_period_s=2 (repeatable)")
      ->type_name("KEY=VALUE")
      ->take_all()
      ->allow_extra_args(false);
}

/// --force, of every command that writes a run folder (outputs.hpp, PrepareRunFolder).
inline void AddForce(CLI::App* app, bool& force) {
  app->add_flag("--force", force, "Replace an earlier run's outputs in a non-empty --out (removes only what marssim writes)");
}

/// The scene, --set, --out, --seed and --force of a command that runs a scene (run, serve).
inline void AddSceneRun(CLI::App* app, RunCommandOptions& o, const std::string& out_help) {
  app->add_option("scene", o.scene, "Scene file (docs/scene-format.md)")->required();
  AddOverrides(app, o.overrides);
  app->add_option("--out", o.out, out_help)->required();
  AddSeed(app, o.seed, "Override the scene's seed");
  AddForce(app, o.force);
}

/// `marssim serve`, `marssim replay` and `marssim bridge` (cli_network.cpp).
void AddServe(CLI::App& app, ServeOptions& options);
void AddReplay(CLI::App& app, ReplayOptions& options);
void AddBridge(CLI::App& app, BridgeOptions& options);

}  // namespace marssim::app::cli
