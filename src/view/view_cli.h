#pragma once
/// @file laflector-view's command line (kept here so the app's main stays thin).

#include <CLI/CLI.hpp>

#include "view/view.h"

namespace laflector::view {

/// Adds every laflector-view flag, bound to `job`.
void addViewFlags(CLI::App& app, RenderJob& job);

}  // namespace laflector::view
