#pragma once
/// @file Where laflector-web finds its page (index.html, dashboard.js,
/// dashboard.css): the one place that decides it, so an install can point it
/// at PREFIX/share/laflector/web.

#include <string>

namespace laflector::web {

/// The first of: `explicit_dir` (--assets); $LAFLECTOR_WEB_DIR; the shipped
/// dataPath("web") (the source tree's web/ for a build-tree run,
/// PREFIX/share/laflector/web for an installed PREFIX/bin/<app>). Throws ConfigError when the
/// folder chosen has no index.html, naming it.
std::string webAssetDir(const std::string& explicit_dir = "");

}  // namespace laflector::web
