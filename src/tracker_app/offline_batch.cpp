#include "tracker_app/offline_batch.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <ostream>
#include <thread>

#include "common/error.h"
#include "common/progress.h"

namespace laflector::tracker_app {

namespace fs = std::filesystem;

namespace {

bool isRecording(const fs::path& p) { return sensors::detectFormat(p.string()) != sensors::RecordingFormat::kUnknown; }

std::string withoutExtension(std::string s) {
  for (const char* ext : {".zip", ".gz", ".bag", ".lcmlog", ".rawlog", ".db3"}) {
    const std::string e = ext;
    if (s.size() > e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0) s.resize(s.size() - e.size());
  }
  return s;
}

}  // namespace

std::vector<std::string> expandInputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> out;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (!fs::exists(in, ec)) throw InputError(in + ": no such file or folder");
    if (!fs::is_directory(in, ec) || isRecording(in)) {
      out.push_back(in);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(in, ec))
      if (isRecording(e.path())) found.push_back(e.path().string());
    if (found.empty())
      throw InputError(in + ": a folder without recordings (ROS 1 bags, ROS 2 bag folders, MRPT rawlogs, LCM logs)");
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

std::vector<std::string> recordingNames(const std::vector<std::string>& recordings) {
  std::vector<fs::path> paths;
  for (const auto& r : recordings) paths.push_back(fs::weakly_canonical(fs::absolute(r)).lexically_normal());
  // The folder every recording lies in.
  fs::path common = paths.empty() ? fs::path() : paths.front().parent_path();
  for (const auto& p : paths) {
    const fs::path parent = p.parent_path();
    fs::path c;
    auto a = common.begin(), b = parent.begin();
    for (; a != common.end() && b != parent.end() && *a == *b; ++a, ++b) c /= *a;
    common = c;
  }
  std::vector<std::string> full, names;
  std::map<std::string, int> stripped;
  for (const auto& p : paths) {
    std::string rel = p.lexically_relative(common).generic_string();
    std::replace(rel.begin(), rel.end(), '/', '_');
    full.push_back(rel);
    ++stripped[withoutExtension(rel)];
  }
  // Without the extension, unless that makes two names one (scans.bag and
  // scans.lcmlog of one folder keep theirs).
  std::map<std::string, std::string> seen;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const std::string s = withoutExtension(full[i]);
    const std::string name = stripped[s] > 1 ? full[i] : s;
    const auto [it, fresh] = seen.emplace(name, recordings[i]);
    if (!fresh)
      throw ConfigError(recordings[i] + " and " + it->second + " would both write outputs named '" + name +
                        "' (the same recording twice?)");
    names.push_back(name);
  }
  return names;
}

std::string outputFor(const std::string& path, const std::string& name) {
  if (path.empty()) return path;
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "_" + name + p.extension().string())).string();
}

std::vector<BatchRow> runOfflineBatch(const OfflineOptions& o, const std::vector<std::string>& recordings,
                                      std::ostream& table) {
  if (!o.recalibrated_out.empty()) throw ConfigError("--recalibrated-out takes one recording (one --input)");
  const std::vector<std::string> names = recordingNames(recordings);
  const std::size_t n = recordings.size();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::size_t workers = std::min<std::size_t>(n, static_cast<std::size_t>(o.threads > 0 ? o.threads : cores));
  std::vector<BatchRow> rows(n);
  std::vector<std::atomic<int>> done_permille(n);
  for (auto& d : done_permille) d = 0;
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < n;) {
      BatchRow& row = rows[i];
      row.input = recordings[i];
      row.name = names[i];
      OfflineOptions one = o;
      one.input = recordings[i];
      one.tracks_csv = outputFor(o.tracks_csv, names[i]);
      one.summary_json = outputFor(o.summary_json, names[i]);
      one.tracks_lcmlog = outputFor(o.tracks_lcmlog, names[i]);
      one.tracks_png = outputFor(o.tracks_png, names[i]);
      one.threads = 1;  // the recordings are the parallel work
      one.keep_track_rows = false;  // every recording's result is held to the end: not its rows
      one.quiet = true;
      one.progress = false;
      one.on_progress = [&done_permille, i](double f) {
        done_permille[i] = static_cast<int>(std::clamp(f, 0.0, 1.0) * 1000);
      };
      try {
        row.result = runOfflineFile(one);
        row.ok = true;
      } catch (const std::exception& e) {
        row.error = e.what();
      }
      done_permille[i] = 1000;
      ++finished;
    }
  };
  {
    Progress progress("laflector-tracker (" + std::to_string(n) + " recordings)", static_cast<int64_t>(n) * 1000,
                      o.progress && !o.quiet);
    std::vector<std::thread> pool;
    for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(work);
    while (finished < n) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      int64_t sum = 0;
      for (const auto& d : done_permille) sum += d;
      progress.update(sum);
    }
    for (auto& t : pool) t.join();
    progress.finish();
  }
  table << "| recording | scans | tracks | max at once | duration s | wall s | scans/s | result |\n"
        << "|---|---|---|---|---|---|---|---|\n";
  int failed = 0;
  for (const BatchRow& r : rows) {
    char line[256];
    if (r.ok) {
      std::snprintf(line, sizeof line, "| %lld | %lld | %lld | %.1f | %.2f | %.0f | ", static_cast<long long>(r.result.scans),
                    static_cast<long long>(r.result.unique_tracks), static_cast<long long>(r.result.max_concurrent),
                    r.result.duration_s, r.result.wall_s, r.result.wall_s > 0 ? r.result.scans / r.result.wall_s : 0.0);
      table << "| " << r.name << " " << line << "ok: " << outputFor(o.tracks_csv, r.name) << " |\n";
    } else {
      ++failed;
      table << "| " << r.name << " | | | | | | | failed: " << r.error << " |\n";
    }
  }
  table << n - static_cast<std::size_t>(failed) << " of " << n << " recordings tracked, " << workers << " at once\n";
  table.flush();
  return rows;
}

}  // namespace laflector::tracker_app
