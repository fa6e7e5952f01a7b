// laflector-site: `up SITE.yaml` runs a whole site (a node per sensor, the
// tracker, the analytics, the dashboard) and keeps it up; `plan` prints it;
// `exec-node` is what the systemd unit laflector-node@<sensor> runs.
#include "site_runner/site_app.h"

int main(int argc, char** argv) { return laflector::site_runner::runSiteApp(argc, argv); }
