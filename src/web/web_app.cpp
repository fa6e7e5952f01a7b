#include "web/web_app.h"

#include <csignal>
#include <cstdio>

#include <lcm/lcm-cpp.hpp>

#include "common/error.h"
#include "common/time.h"
#include "laflector_lcm/sensor_status_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "site/site.h"
#include "web/assets.h"
#include "web/dashboard_state.h"
#include "web/web_server.h"

namespace laflector::web {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

struct Handlers {
  DashboardState& state;
  WebServer& server;
  int64_t last_sent_us = 0;

  void publish() {
    const int64_t now = wallUtime();
    server.broadcast(state.state(now).dump());
    if (state.takeHistoryChanged()) server.setDocument("/api/history", state.history().dump());
    last_sent_us = now;
  }
  void onTracks(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::tracks_t* msg) {
    if (state.onTracks(*msg, wallUtime())) publish();
  }
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::sensor_status_t* msg) {
    state.onStatus(*msg, wallUtime());
  }
};

}  // namespace

int runWebApp(const WebAppOptions& o) {
  const site::Site site = site::loadSite(o.site_path);
  DashboardOptions dopt;
  dopt.history_step_s = o.chart_step_s;
  if (!o.options_path.empty()) dopt.analytics = analytics::loadAnalyticsOptions(o.options_path);
  DashboardState state(site, dopt);
  WebServerOptions so;
  so.listen = o.listen;
  so.token = o.token;
  checkSecurity(so);  // before anything else is opened
  so.asset_dir = webAssetDir(o.asset_dir);
  const std::string plan = sitePlan(site).dump();

  lcm::LCM lcm(o.lcm_url);
  if (!lcm.good()) throw InputError("cannot open LCM URL '" + o.lcm_url + "'");
  WebServer server(so);
  server.setDocument("/api/site", plan);
  server.setDocument("/api/history", state.history().dump());
  Handlers h{state, server};
  h.publish();  // an empty state until the first TRACKS
  lcm.subscribe(o.tracks_channel, &Handlers::onTracks, &h);
  lcm.subscribe("STATUS_.*", &Handlers::onStatus, &h);

  // Handlers first: whoever reads the "serving" line below may stop us at once.
  g_stop = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);  // a browser gone mid-write is an error code, not the end
  const ListenAddress a = parseListen(o.listen);
  const std::string host = a.host.find(':') != std::string::npos ? "[" + a.host + "]" : a.host;
  std::fprintf(stderr, "laflector-web: serving http://%s:%u/%s for site %s, TRACKS from %s\n", host.c_str(),
               static_cast<unsigned>(server.port()), o.token.empty() ? "" : "?token=TOKEN", site.name.c_str(),
               o.lcm_url.empty() ? "LCM's default URL" : o.lcm_url.c_str());
  std::fflush(stderr);

  const int64_t start_us = wallUtime();
  while (!g_stop) {
    const int64_t now = wallUtime();
    if (o.duration_s > 0 && (now - start_us) * 1e-6 >= o.duration_s) break;
    if (now - h.last_sent_us >= 1000000) h.publish();  // sensor states stay current without TRACKS
    if (lcm.handleTimeout(100) < 0 && !g_stop) throw InputError("LCM receive failed on '" + o.lcm_url + "'");
  }
  const WebServerStats st = server.stats();
  std::fprintf(stderr,
               "laflector-web: %lld TRACKS messages shown, %lld restarts of the run; skipped: %s; "
               "%lld HTTP requests (%lld refused), %lld WebSocket frames sent, %lld dropped for slow clients\n",
               static_cast<long long>(state.accepted()), static_cast<long long>(state.restarts()),
               state.skips().summary().c_str(), static_cast<long long>(st.http_requests),
               static_cast<long long>(st.http_refused), static_cast<long long>(st.ws_frames_sent),
               static_cast<long long>(st.ws_frames_dropped));
  return 0;
}

}  // namespace laflector::web
