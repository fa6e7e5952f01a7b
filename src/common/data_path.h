#pragma once
/// @file Where LaFlector's shipped data is: driver .ini files, detector models,
/// default options, built-in simulator worlds, the LCM types jar, the web page.
///
/// One rule for every app (the only place that knows the source tree):
///  1. LAFLECTOR_SHARE_DIR, when set: a folder with the installed layout.
///  2. An app in the build tree (its executable under the build folder, as
///     build/bin/ apps, tests and benchmarks are) reads the source tree:
///     maps/ (web/ for the web page, scripts/ for scripts, the build's share/
///     for the jar).
///  3. Any other executable is installed: <its folder>/../share/laflector (the
///     relative path from the install's bin to its data folder, compiled in),
///     never the source tree, so an installed app works from any directory
///     and does not depend on the checkout it was built from.
///
/// The installed layout (cmake --install, the .deb) is share/laflector/:
///   drivers/*.ini  models/*  sim_*/world.yaml  *.yaml (default options)
///   laflector_lcm_types.jar  web/  scripts/

#include <string>

namespace laflector {

struct DataRoot {
  enum class Kind { kEnvironment, kBuildTree, kInstalled };
  Kind kind = Kind::kInstalled;
  std::string dir;  ///< the folder data paths are under (kBuildTree: the source tree's maps/)
};

/// The data root of this process (rule above; computed once).
const DataRoot& dataRoot();

/// The path of shipped data file `relative` (installed-layout name, e.g.
/// "models/trees_legs.yml.gz", "drivers/sim.ini", "sim_lab/world.yaml",
/// "web/index.html"). The file need not exist: whoever opens it reports the
/// missing path.
std::string dataPath(const std::string& relative);

/// `relative` in the source tree for developer tools (tests/data/...), "" unless
/// this is a build-tree app.
std::string sourceTreePath(const std::string& relative);

/// Throws ConfigError unless this is a build-tree app: `what` (e.g. "writing
/// the shipped model") changes the source tree and an installed app must not
/// write into its data folder.
void requireBuildTree(const std::string& what);

/// "installed (/usr/share/laflector)", "build tree (/src/maps)" or
/// "LAFLECTOR_SHARE_DIR (/x)", for messages.
std::string describeDataRoot();

/// Absolute path of the running executable ("" when unknown).
std::string executablePath();

}  // namespace laflector
