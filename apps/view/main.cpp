// laflector-view: a recording or live LCM traffic drawn over the site, to video/PNG or a window.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "view/view.h"
#include "view/view_cli.h"

int main(int argc, char** argv) {
  CLI::App app{"LaFlector viewer: sensors, points, moving points, tracks and counts over the site"};
  laflector::view::RenderJob j;
  laflector::view::addViewFlags(app, j);
  CLI11_PARSE(app, argc, argv);
  try {
    const auto r = laflector::view::runView(j);
    if (j.live)
      std::printf("%lld frames, %lld scans, %lld TRACKS, %lld messages (%s); %lld frames while the viewer's tracker "
                  "warmed up\n",
                  static_cast<long long>(r.frames), static_cast<long long>(r.scans),
                  static_cast<long long>(r.tracks_messages), static_cast<long long>(r.messages),
                  r.tracks_computed ? "viewer's tracker" : "TRACKS", static_cast<long long>(r.warmup_frames));
    else
      std::printf("%lld frames, %lld snapshots, %lld scans, %lld tracks (%s)\n", static_cast<long long>(r.frames),
                  static_cast<long long>(r.snapshots), static_cast<long long>(r.scans),
                  static_cast<long long>(r.tracks), r.tracks_computed ? "tracker" : "CSV");
    if (j.check_people)
      std::printf("people drawn %lld, without a return within 0.35 m or an occluder %lld (%lld drawn hidden); longest "
                  "%.2f s (track %lld from %.2f s)\n",
                  static_cast<long long>(r.people_drawn), static_cast<long long>(r.people_unexplained),
                  static_cast<long long>(r.people_unexplained_occluded),
                  r.longest_unexplained_s, static_cast<long long>(r.longest_unexplained_track),
                  r.longest_unexplained_from_s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "laflector-view: %s\n", e.what());
    return 1;
  }
}
