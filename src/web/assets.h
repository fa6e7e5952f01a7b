#pragma once
/// @file Where laflector-web finds its page (index.html, dashboard.js,
/// dashboard.css): the one place that decides it, so an install can point it
/// at PREFIX/share/laflector/web.

#include <string>

namespace laflector::web {

/// The first of: `explicit_dir` (--assets); $LAFLECTOR_WEB_DIR;
/// PREFIX/share/laflector/web when the running program is PREFIX/bin/<app>;
/// the source tree's web/ (a build-tree run). Throws ConfigError when the
/// folder chosen has no index.html, naming it.
std::string webAssetDir(const std::string& explicit_dir = "");

}  // namespace laflector::web
