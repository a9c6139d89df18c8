// argus monitor (common/introspect/monitor does the work).

#include <iostream>

#include "common/app/shutdown.hpp"
#include "common/core/error.hpp"
#include "common/dds/participant.hpp"
#include "common/introspect/monitor.hpp"
#include "services/argus/commands.hpp"

namespace argus::cli {

Command add_monitor(CLI::App& app) {
  struct Options {
    std::optional<uint32_t> domain;
    introspect::MonitorOptions monitor;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--domain", o->domain, "DDS domain (default: ARGUS_DOMAIN, else 0)")->check(CLI::Range(0, 232));
  app.add_option("--refresh", o->monitor.refresh_s, "Seconds between screens")->capture_default_str();
  app.add_flag("--once", o->monitor.once, "Listen --settle seconds, print one screen, exit (for scripts)");
  app.add_option("--settle", o->monitor.settle_s, "With --once: seconds to listen first")->capture_default_str();
  app.add_flag("--json", o->monitor.json, "With --once: the screen as JSON");
  app.footer("Example: argus monitor --domain 45\n"
             "Per topic: rate, MB/s, DDS write-to-receipt latency, samples this monitor missed (best effort),\n"
             "writers/readers; per service: its last system/status (STATE? = no heartbeat for 3 s). q quits.");
  return [o]() -> int {
    o->monitor.domain = dds::resolve_domain(o->domain, 0);
    if (o->monitor.json && !o->monitor.once) throw usage_error("--json needs --once");
    app::ShutdownSignal shutdown;
    return introspect::run_monitor(o->monitor, shutdown, std::cout);
  };
}

}  // namespace argus::cli
