// `ceilsim serve`: the UI rendered off-screen and served to web browsers (docs/web.md).
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "ceilsim/core/error.h"
#include "cli/verb.h"
#include "web/access_token.h"
#include "web/frame_hub.h"
#include "web/probe_session.h"
#include "web/render_loop.h"
#include "web/web_server.h"
#if CEILSIM_WEB_HAS_SIM_UI
#include "ceilsim/sim/scenario.h"
#include "web/sim_session.h"
#endif

namespace ceilsim::cli {
namespace {

struct ServeArgs {
  std::string scenario, host = "127.0.0.1", token, ui = "sim", size = "1280x800", worlds, scenarios;
  bool no_token = false;
  int port = 8080, viewers = 4, client_connections = 64;
  double header_timeout = 4.0;  // s
};

bool IsLoopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

int RunServe(const ServeArgs& a) {
  using namespace ceilsim::web;
  if (a.port < 0 || a.port > 65535) throw InputError("--port: " + std::to_string(a.port) + " is not a port (0..65535)");
  if (a.viewers < 1 || a.viewers > 64) throw InputError("--viewers: " + std::to_string(a.viewers) + " is not in 1..64");
  if (!a.token.empty()) ValidateToken(a.token);
  if (!a.token.empty() && a.no_token)
    throw InputError("--token and --no-token: give one of them, not both");
  if (!(a.header_timeout >= 0.1 && a.header_timeout <= 600.0))
    throw InputError("--header-timeout: " + std::to_string(a.header_timeout) +
                     " s is not in 0.1..600 s");
  if (a.client_connections < 2 || a.client_connections > 512)
    throw InputError("--client-connections: " + std::to_string(a.client_connections) +
                     " is not in 2..512");
  if (a.ui != "sim" && a.ui != "probe") throw InputError("--ui: '" + a.ui + "' is not sim or probe");
  if (a.ui == "probe" && !a.scenario.empty()) throw InputError("--scenario: the probe UI has no simulation");
  RenderLoopOptions lo;
  ParseSize(a.size, "--size", &lo.width, &lo.height);

  RenderLoop::SessionFactory factory;
  if (a.ui == "probe") {
    factory = [] { return std::make_unique<ProbeSession>(); };
  } else {
#if CEILSIM_WEB_HAS_SIM_UI
    // Read the scenario here, so that a bad file fails (exit 2) before anything starts.
    const Scenario scenario = a.scenario.empty() ? DefaultScenario() : LoadScenario(a.scenario);
    // A browser names worlds and scenarios, never paths (gui/file_access.h).
    gui::FileAccess files;
    files.names_only = true;
    if (!a.worlds.empty()) files.worlds_dir = gui::CanonicalFolder(a.worlds, "--worlds");
    if (!a.scenarios.empty())
      files.scenarios_dir = gui::CanonicalFolder(a.scenarios, "--scenarios");
    factory = [scenario, files] { return MakeSimSession(scenario, files); };
#else
    throw InputError(
        "serve: this ceilsim was built without the simulator's UI (engine/sim and app/gui); "
        "only --ui probe is available");
#endif
  }

  // Beyond loopback a server is never open by accident: without --token it makes one (as
  // Jupyter does) and prints the address that carries it; open takes an explicit --no-token.
  std::string token = a.token;
  const bool generated = !IsLoopback(a.host) && token.empty() && !a.no_token;
  if (generated) token = RandomToken();
  if (!IsLoopback(a.host)) {
    std::cerr << "ceilsim serve: warning: listening on " << a.host
              << ", not 127.0.0.1: other machines can reach this server\n";
    if (a.no_token)
      std::cerr
          << "ceilsim serve: warning: --no-token: anyone on the network can watch and drive the "
             "simulator\n";
  }

  // Signals go to this thread only (sigwait below); every thread started from here inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  ServeOptions so;
  so.host = a.host;
  so.port = a.port;
  so.token = token;
  so.viewers = a.viewers;
  so.guard.header_timeout = std::chrono::milliseconds(std::lround(a.header_timeout * 1000));
  so.guard.max_per_client = a.client_connections;
  so.guard.max_waiting_per_client = std::max(1, a.client_connections / 4);
  FrameHub hub;
  RenderLoop loop(lo, hub);
  WebServer server(so, loop, hub);
  const int port = server.Bind();  // before the (slow) GL start, so a taken port fails at once
  loop.Start(factory);
  std::atomic<bool> listener_done{false};
  std::thread listener([&] {
    if (!server.Listen()) std::cerr << "ceilsim serve: the listener stopped with an error\n";
    listener_done = true;
    kill(getpid(), SIGTERM);  // wakes sigwait when the listener ends on its own
  });
  const std::string shown_host = a.host.find(':') != std::string::npos ? "[" + a.host + "]" : a.host;
  std::cout << "ceilsim serve: http://" << shown_host << ":" << port << "/"
            << (generated       ? "?token=" + token
                : token.empty() ? ""
                                : "?token=<your token>")
            << "  (" << a.ui << " UI, up to " << a.viewers << " viewers; Ctrl-C stops)"
            << std::endl;

  int sig = 0;
  sigwait(&signals, &sig);
  std::cerr << "ceilsim serve: stopping (" << (sig == SIGINT ? "SIGINT" : "SIGTERM") << ")\n";
  // httplib's stop() acts only once the listener runs: repeat until it has returned.
  server.Stop();
  while (!listener_done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    server.Stop();
  }
  listener.join();
  loop.Stop();
  std::cerr << "ceilsim serve: stopped\n";
  return 0;
}

const VerbRegistration kServe{{
    "serve",
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<ServeArgs>();
      sub.add_option("--scenario", args->scenario, "Scenario file (YAML); default: the built-in default scenario");
      sub.add_option("--host", args->host, "Address to listen on (default 127.0.0.1: this machine only)");
      sub.add_option("--port", args->port, "TCP port (default 8080; 0 picks a free one)");
      sub.add_option("--token", args->token,
                     "Require this token on every request (Authorization: Bearer T, or /?token=T once)");
      sub.add_flag("--no-token", args->no_token,
                   "Beyond loopback, run without a token (default there: a random one, printed in "
                   "the address)");
      sub.add_option("--worlds", args->worlds,
                     "Folder whose NAME.yaml worlds a browser may load by name (default: the "
                     "built-in world only)");
      sub.add_option("--scenarios", args->scenarios,
                     "Folder where a browser may save and load scenarios by name (default: none)");
      sub.add_option("--viewers", args->viewers, "Most browsers watching at once (default 4)");
      sub.add_option("--header-timeout", args->header_timeout,
                     "Seconds a client has to send a whole request header (default 4)");
      sub.add_option("--client-connections", args->client_connections,
                     "Connections one client address may hold; a quarter of them waiting for a "
                     "header (default 64)");
      sub.add_option("--ui", args->ui, "sim (the simulator, default) or probe (input diagnostics, no simulation)");
      sub.add_option("--size", args->size, "Frame size until a browser reports its own (default 1280x800)");
      return [args] { return RunServe(*args); };
    },
    "Serve the UI to web browsers (rendered off-screen, no display or GPU needed)"}};

}  // namespace
}  // namespace ceilsim::cli
