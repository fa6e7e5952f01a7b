// site_runner: which processes a site file asks for (planSite), and the
// supervisor on small shell children: restarts with doubling backoff,
// a child that ends by itself is done, stop leaves nothing behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <sys/wait.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/data_path.h"
#include "common/error.h"
#include "common/listen_address.h"
#include "site/site.h"
#include "site_runner/site_plan.h"
#include "site_runner/supervisor.h"
#include "testing/test_util.h"

namespace laflector::site_runner {
namespace {

using namespace std::chrono_literals;

std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// A bin folder with executable stand-ins for the apps.
std::string fakeBin(const std::string& dir, std::vector<std::string> apps) {
  const std::string bin = dir + "/bin";
  std::filesystem::create_directories(bin);
  for (const auto& a : apps) {
    writeFile(bin + "/laflector-" + a, "#!/bin/sh\nexit 0\n");
    std::filesystem::permissions(bin + "/laflector-" + a, std::filesystem::perms::owner_all);
  }
  return bin;
}

TEST(SitePlanTest, NodeForEachDriverTrackerReportAndWebWhenInstalled) {
  const std::string dir = testing::makeTempDir("site_plan");
  writeFile(dir + "/dev.ini", "[DEV]\ndriver = CHokuyoURG\n");
  const auto site = site::loadSite(writeFile(dir + "/s.yaml",
                                             "name: s\nsensors:\n"
                                             "  - name: a\n    driver_ini: dev.ini\n    driver_section: DEV\n"
                                             "  - name: b\n    driver_ini: drivers/sim.ini\n    driver_section: SIM\n"
                                             "  - name: c\n")); // no driver, no recording: no node
  SiteRunOptions o;
  o.bin_dir = fakeBin(dir, {"node", "tracker", "report"});
  o.lcm_url = "udpm://239.255.76.67:7111?ttl=0";
  auto plan = planSite(site, o);
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_EQ(plan[0].name, "node_a");
  EXPECT_EQ(shellLine(plan[0].argv), o.bin_dir + "/laflector-node --sensor a --driver-ini " + dir +
                                         "/dev.ini --driver-section DEV --lcm-url 'udpm://239.255.76.67:7111?ttl=0'");
  // A relative driver file not beside the site file is the shipped one.
  EXPECT_EQ(plan[1].argv[4], dataPath("drivers/sim.ini"));
  EXPECT_EQ(plan[2].name, "tracker");
  EXPECT_EQ(plan[2].argv, (std::vector<std::string>{o.bin_dir + "/laflector-tracker", "--site", dir + "/s.yaml",
                                                    "--live", "--lcm-url", o.lcm_url}));
  EXPECT_EQ(plan[3].name, "report");
  // The dashboard once laflector-web is there, loopback unless told otherwise.
  fakeBin(dir, {"web"});
  plan = planSite(site, o);
  ASSERT_EQ(plan.size(), 5u);
  EXPECT_EQ(plan[4].argv.back(), "127.0.0.1:8080");
  o.web_listen = "0.0.0.0:8080";
  EXPECT_THROW(planSite(site, o), ConfigError);  // reachable from the network without a token
  o.web_token = "0123456789abcdef";
  plan = planSite(site, o);
  EXPECT_EQ(plan[4].argv.back(), "0123456789abcdef");
  o.web = false;
  EXPECT_EQ(planSite(site, o).size(), 4u);
}

TEST(SitePlanTest, ClearErrors) {
  const std::string dir = testing::makeTempDir("site_plan_err");
  SiteRunOptions o;
  o.bin_dir = fakeBin(dir, {"node", "tracker", "report"});
  const auto none = site::loadSite(writeFile(dir + "/none.yaml", "sensors:\n  - name: a\n"));
  try {
    planSite(none, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no sensor has a driver"), std::string::npos) << e.what();
  }
  const auto nosec = site::loadSite(writeFile(dir + "/nosec.yaml", "sensors:\n  - name: a\n    driver_ini: x.ini\n"));
  EXPECT_THROW(planSite(nosec, o), ConfigError);
  EXPECT_THROW(nodeCommand(nosec, "zz", o), ConfigError);
  const auto ok = site::loadSite(writeFile(dir + "/ok.yaml", "sensors:\n  - name: a\n    driver_ini: x.ini\n    driver_section: X\n"));
  o.bin_dir = dir + "/nothing";
  try {
    planSite(ok, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("laflector-node is missing"), std::string::npos) << e.what();
  }
}

TEST(ListenAddressTest, LoopbackUnlessToldOtherwiseAndATokenOffIt) {
  EXPECT_EQ(parseListenAddress("8080", "x").text(), "127.0.0.1:8080");
  EXPECT_EQ(parseListenAddress(":8080", "x").text(), "127.0.0.1:8080");
  EXPECT_EQ(parseListenAddress("0.0.0.0:80", "x").host, "0.0.0.0");
  EXPECT_EQ(parseListenAddress("[::1]:80", "x").text(), "[::1]:80");
  EXPECT_THROW(parseListenAddress("host:port", "x"), ConfigError);
  EXPECT_THROW(parseListenAddress("::1:80", "x"), ConfigError);
  EXPECT_THROW(parseListenAddress("h:99999", "x"), ConfigError);
  for (const char* h : {"127.0.0.1", "127.1.2.3", "localhost", "::1"}) EXPECT_TRUE(isLoopbackHost(h)) << h;
  for (const char* h : {"0.0.0.0", "10.0.0.1", "::", "192.168.1.1", "example.com"}) EXPECT_FALSE(isLoopbackHost(h)) << h;
  EXPECT_NO_THROW(requireTokenOffLoopback(parseListenAddress("127.0.0.1:1", "x"), "", "x"));
  EXPECT_THROW(requireTokenOffLoopback(parseListenAddress("0.0.0.0:1", "x"), "", "x"), ConfigError);
  EXPECT_THROW(requireTokenOffLoopback(parseListenAddress("0.0.0.0:1", "x"), "short", "x"), ConfigError);
  EXPECT_THROW(requireTokenOffLoopback(parseListenAddress("0.0.0.0:1", "x"), "has space in it", "x"), ConfigError);
  EXPECT_NO_THROW(requireTokenOffLoopback(parseListenAddress("0.0.0.0:1", "x"), "0123456789abcdef", "x"));
}

// Running (a zombie waiting for a reaper that never comes does not count).
bool alive(pid_t pid) {
  if (pid <= 0) return false;
  const std::string stat = testing::readFile("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

TEST(SupervisorTest, RestartsWithDoublingBackoffEndsDoneChildrenStopsTheRest) {
  const std::string dir = testing::makeTempDir("supervisor");
  std::vector<ChildSpec> children = {
      {"crasher", {"/bin/sh", "-c", "sleep 0.05; exit 3"}},
      {"sleeper", {"/bin/sh", "-c", "exec sleep 30"}},
      {"oneshot", {"/bin/sh", "-c", "exit 0"}},
  };
  SupervisorOptions o;
  o.restart_initial_s = 0.1;
  o.restart_max_s = 0.4;
  o.status_interval_s = 0;
  o.log_dir = dir + "/logs";
  o.status_file = dir + "/status.json";
  std::ostringstream log;
  Supervisor sup(children, o, log);
  std::atomic<bool> stop{false};
  pid_t sleeper = -1;
  std::thread t([&] {
    std::this_thread::sleep_for(1500ms);
    for (const auto& s : sup.status())
      if (s.name == "sleeper") sleeper = s.pid;
    stop.store(true);
  });
  EXPECT_EQ(sup.run(stop), 0);
  t.join();
  const std::string text = log.str();
  // Deaths at ~0.05 s, then after waits of 0.1, 0.2, 0.4, 0.4 s (+0.05 s runs each): 4-5 restarts in 1.5 s.
  int restarts = 0;
  for (const auto& s : sup.status())
    if (s.name == "crasher") restarts = s.restarts;
  EXPECT_GE(restarts, 4) << text;
  EXPECT_LE(restarts, 6) << text;
  EXPECT_NE(text.find("crasher died (exit 3 after "), std::string::npos) << text;
  EXPECT_NE(text.find("restarting in 0.1 s (restart 1)"), std::string::npos) << text;
  EXPECT_NE(text.find("restarting in 0.2 s (restart 2)"), std::string::npos) << text;
  EXPECT_NE(text.find("restarting in 0.4 s (restart 3)"), std::string::npos) << text;
  EXPECT_NE(text.find("restarting in 0.4 s (restart 4)"), std::string::npos) << text;  // capped
  EXPECT_NE(text.find("oneshot ended (exit 0"), std::string::npos) << text;
  EXPECT_NE(text.find("laflector-site: stopped "), std::string::npos) << text;
  EXPECT_GT(sleeper, 0);
  EXPECT_FALSE(alive(sleeper));
  const std::string status = testing::readFile(o.status_file);
  EXPECT_NE(status.find("\"name\": \"crasher\""), std::string::npos) << status;
}

TEST(SupervisorTest, ChildrenDieWithAKilledSupervisor) {
  // A supervisor in a child process, SIGKILLed: PR_SET_PDEATHSIG takes its children along.
  const std::string dir = testing::makeTempDir("supervisor_kill");
  const std::string status_file = dir + "/status.json";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    SupervisorOptions o;
    o.status_file = status_file;
    o.status_interval_s = 0;
    std::ostringstream log;
    Supervisor sup({{"sleeper", {"/bin/sh", "-c", "exec sleep 30"}}}, o, log);
    std::atomic<bool> never{false};
    sup.run(never);
    _exit(0);
  }
  pid_t child = -1;
  for (int i = 0; i < 200 && child <= 0; ++i) {
    std::this_thread::sleep_for(10ms);
    const std::string s = testing::readFile(status_file);
    const auto p = s.find("\"pid\": ");
    if (p != std::string::npos) child = std::atoi(s.c_str() + p + 7);
  }
  ASSERT_GT(child, 0);
  EXPECT_TRUE(alive(child));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  bool gone = false;
  for (int i = 0; i < 200 && !gone; ++i) {
    std::this_thread::sleep_for(10ms);
    gone = !alive(child);
  }
  EXPECT_TRUE(gone) << "pid " << child << " outlived its supervisor";
}

}  // namespace
}  // namespace laflector::site_runner
