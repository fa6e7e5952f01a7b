#include "report/live.h"

#include <cmath>

#include <lcm/lcm-cpp.hpp>

#include "laflector_lcm/tracks_t.hpp"
#include "laflector_lcm/zone_counts_t.hpp"

namespace laflector::report {

bool trackedPeople(const laflector_lcm::tracks_t& msg, std::vector<TrackedPerson>& people,
                   std::vector<int64_t>* non_finite) {
  people.clear();
  if (msg.ntracks != static_cast<int32_t>(msg.tracks.size()) || msg.ntracks < 0) return false;
  for (const auto& tr : msg.tracks) {
    const bool occluded = tr.state == laflector_lcm::track_t::STATE_OCCLUDED;
    if (tr.state != laflector_lcm::track_t::STATE_CONFIRMED && !occluded) continue;
    if (!std::isfinite(tr.x) || !std::isfinite(tr.y)) {
      if (non_finite) non_finite->push_back(tr.id);
      continue;
    }
    people.push_back({tr.id, tr.x, tr.y, std::isfinite(tr.vx) ? tr.vx : 0.0, std::isfinite(tr.vy) ? tr.vy : 0.0,
                      tr.state, occluded});
  }
  return true;
}

struct LiveZoneCounts::Impl {
  lcm::LCM& lcm;
  const site::Site site;
  analytics::LiveCounter counter;
  std::string counts_channel;
  lcm::Subscription* sub = nullptr;
  int64_t messages = 0, published = 0;
  SkipCounter skips{"live TRACKS"};
  analytics::TrackSetBuilder samples;
  std::vector<analytics::LivePerson> people;
  std::vector<std::pair<double, double>> velocities;
  std::vector<TrackedPerson> tracked;
  std::vector<int64_t> non_finite;
  LiveZoneCounts::UpdateFn on_update;

  Impl(lcm::LCM& l, const site::Site& s, const analytics::AnalyticsOptions& o, std::string out)
      : lcm(l), site(s), counter(s, o), counts_channel(std::move(out)) {}

  void onTracks(const lcm::ReceiveBuffer*, const std::string& channel, const laflector_lcm::tracks_t* msg) {
    ++messages;
    non_finite.clear();
    if (!trackedPeople(*msg, tracked, &non_finite)) {
      skips.skip("bad tracks_t", channel + ": ntracks does not match the array");
      return;
    }
    for (const int64_t id : non_finite) skips.skip("non-finite track position", channel + ": track " + std::to_string(id));
    const double t_s = static_cast<double>(msg->utime) * 1e-6;
    people.clear();
    velocities.clear();
    for (const auto& tr : tracked) {
      people.push_back({tr.id, tr.x_m, tr.y_m, tr.occluded});
      analytics::TrackSample s;
      s.t_s = t_s;
      s.x_m = tr.x_m;
      s.y_m = tr.y_m;
      s.vx_mps = tr.vx_mps;
      s.vy_mps = tr.vy_mps;
      samples.add(tr.id, s);
      velocities.emplace_back(s.vx_mps, s.vy_mps);
    }
    const auto& c = counter.update(t_s, people);
    laflector_lcm::zone_counts_t out;
    out.utime = msg->utime;
    out.people_total = c.people_total;
    out.nzones = static_cast<int32_t>(site.zones.size());
    for (std::size_t z = 0; z < site.zones.size(); ++z) {
      out.zone.push_back(site.zones[z].name);
      out.count.push_back(c.zone_counts[z]);
    }
    out.nlines = static_cast<int32_t>(site.lines.size());
    for (std::size_t i = 0; i < site.lines.size(); ++i) {
      out.line.push_back(site.lines[i].name);
      out.entries.push_back(c.line_entries[i]);
      out.exits.push_back(c.line_exits[i]);
    }
    if (lcm.publish(counts_channel, &out) == 0) ++published;
    if (on_update) on_update(msg->utime, people, velocities, c);
  }
};

LiveZoneCounts::LiveZoneCounts(lcm::LCM& lcm, const site::Site& site, const analytics::AnalyticsOptions& options,
                               std::string tracks_channel, std::string counts_channel)
    : impl_(std::make_unique<Impl>(lcm, site, options, std::move(counts_channel))) {
  impl_->sub = lcm.subscribe(tracks_channel, &Impl::onTracks, impl_.get());
}

LiveZoneCounts::~LiveZoneCounts() {
  if (impl_->sub) impl_->lcm.unsubscribe(impl_->sub);
}

int64_t LiveZoneCounts::messages() const { return impl_->messages; }
int64_t LiveZoneCounts::published() const { return impl_->published; }
const analytics::LiveCounts& LiveZoneCounts::counts() const { return impl_->counter.counts(); }
void LiveZoneCounts::setOnUpdate(UpdateFn fn) { impl_->on_update = std::move(fn); }
const SkipCounter& LiveZoneCounts::skips() const { return impl_->skips; }
analytics::TrackSet LiveZoneCounts::tracks() {
  // build() consumes the rows: rebuild the builder from the result so a
  // later call still sees everything.
  analytics::TrackSet set = impl_->samples.build();
  for (const auto& t : set.tracks)
    for (const auto& s : t.samples) impl_->samples.add(t.id, s);
  set.has_velocity = true;
  return set;
}

}  // namespace laflector::report
