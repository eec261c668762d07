#include "web/web_server.h"

#include <httplib.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "web/access_token.h"
#include "web/assets.h"
#include "web/browser_input.h"
#include "web/connection_guard.h"
#include "web/json_value.h"

namespace ceilsim::web {

namespace {

constexpr const char* kBoundary = "ceilsimframe";
constexpr auto kKeepAlive = std::chrono::milliseconds(2000);

// Why a plain bind of host:port fails, for the message ("Address already in use").
std::string BindError(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0)
    return std::string("cannot resolve the host: ") + gai_strerror(rc);
  std::string why = "unknown error";
  for (addrinfo* a = found; a; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
    if (fd < 0) {
      why = std::strerror(errno);
      continue;
    }
    int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    const int rc = bind(fd, a->ai_addr, a->ai_addrlen);
    const int err = errno;
    close(fd);
    if (rc != 0) {
      why = std::strerror(err);
      break;
    }
  }
  freeaddrinfo(found);
  return why;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Error(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content("{\"error\": " + JsonQuote(message) + "}\n", "application/json");
}

std::string Page(std::string_view name) {
  const auto bytes = assets::Find(name);
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// The page an extra viewer gets instead of the UI.
std::string FullPage(int limit) {
  const std::string n = std::to_string(limit);
  return "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<title>ceilsim: viewer limit reached</title>"
         "<style>body{font:16px "
         "system-ui,sans-serif;background:#1a1a1c;color:#ddd;margin:3em}</style>"
         "</head><body><h1 id=\"full\">This ceilsim session is full</h1><p>It already has " +
         n + " viewer(s), the limit its server was started with (<code>--viewers " + n +
         "</code>). Close another viewer's tab, then <a href=\"/\" style=\"color:#8cf\">try "
         "again</a>.</p>"
         "</body></html>\n";
}

// A POST must come from our own page (or a script, which sends no Origin).
bool SameOrigin(const httplib::Request& req) {
  if (!req.has_header("Origin")) return true;
  const std::string origin = req.get_header_value("Origin");
  const std::string host = req.get_header_value("Host");
  return origin == "http://" + host;
}

}  // namespace

struct WebServer::Viewer {
  std::string id;
  std::atomic<bool> closed{false};
  bool deltas = false;  // ?delta=1: the page draws deltas; else whole frames only
  uint64_t last_sequence = 0;
  uint64_t last_key = 0;  // the whole frame the viewer's picture is built on
  bool started = false;
};

WebServer::WebServer(ServeOptions options, RenderLoop& loop, FrameHub& hub)
    : options_(std::move(options)),
      loop_(loop),
      hub_(hub),
      server_(std::make_unique<GuardedServer>(options_.guard)) {
  char tmpl[] = "/tmp/ceilsim-serve-XXXXXX";
  if (!mkdtemp(tmpl))
    throw std::runtime_error(std::string("cannot create a temporary folder: ") +
                             std::strerror(errno));
  temp_dir_ = tmpl;
  // httplib's default sets SO_REUSEPORT, with which a second server would share the port
  // silently. SO_REUSEADDR alone still refuses a port somebody listens on.
  server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Threads: one a connection, up to the guard's cap (connection_guard.h).
  server_->set_payload_max_length(options_.max_body);
  server_->set_keep_alive_max_count(1000);
  server_->set_keep_alive_timeout(5);
  server_->set_read_timeout(5);
  server_->set_write_timeout(5);  // a stalled viewer loses its stream after 5 s
  Routes();
}

WebServer::~WebServer() {
  Stop();
  std::error_code ec;
  std::filesystem::remove_all(temp_dir_, ec);
}

int WebServer::Bind() {
  int port = options_.port;
  bool ok = false;
  if (port == 0) {
    port = server_->bind_to_any_port(options_.host);
    ok = port > 0;
  } else {
    ok = server_->bind_to_port(options_.host, port);
  }
  if (!ok) {
    const std::string why = BindError(options_.host, options_.port);
    throw InputError("serve: cannot listen on " + options_.host + ":" +
                     std::to_string(options_.port) + ": " + why +
                     (why.find("in use") != std::string::npos
                          ? " (another ceilsim serve or program holds it; choose another --port)"
                          : ""));
  }
  static_cast<GuardedServer&>(*server_).WidenBacklog();
  return port;
}

bool WebServer::Listen() { return server_->listen_after_bind(); }

void WebServer::Stop() {
  hub_.Close();
  {
    std::lock_guard<std::mutex> lock(viewers_mutex_);
    for (auto& [id, v] : viewers_) v->closed = true;
  }
  if (server_->is_running()) server_->stop();
}

int WebServer::viewers() const {
  std::lock_guard<std::mutex> lock(viewers_mutex_);
  return int(viewers_.size());
}

std::string WebServer::StateBody() {
  std::string body;
  RenderStats st;
  // The figures as of this moment between two frames, not after whichever of the frames this
  // call causes happened to render before this thread woke up.
  loop_.Run([&](WebSession& session) {
    body = session.StateJson();
    st = loop_.stats();
  });
  char server[400];
  std::snprintf(
      server, sizeof server,
      "\"server\": {\"viewers\": %d, \"frames_rendered\": %llu, \"frames_published\": %llu, "
      "\"delta_frames\": %llu, \"frame_width\": %d, \"frame_height\": %d, \"render_ms\": %.3f, "
      "\"encode_ms\": %.3f, \"area_percent\": %.1f}, ",
      viewers(), static_cast<unsigned long long>(st.frames_rendered),
      static_cast<unsigned long long>(st.frames_published),
      static_cast<unsigned long long>(st.delta_frames), st.width, st.height, st.last_render_ms,
      st.last_encode_ms, st.last_area_percent);
  // The session's object, with the server's figures as its first member.
  if (!body.empty() && body[0] == '{') body.insert(1, server);
  return body + "\n";
}

std::string WebServer::TempPath(const char* suffix) {
  return temp_dir_ + "/" + std::to_string(temp_counter_++) + suffix;
}

void WebServer::Routes() {
  httplib::Server& s = *server_;

  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Cache-Control", "no-store");
    if (!TokenAccepted(options_.token, req.get_header_value("Authorization"),
                       req.get_param_value("token"), req.get_header_value("Cookie"))) {
      res.status = 401;
      res.set_header("WWW-Authenticate", "Bearer realm=\"ceilsim\"");
      res.set_content(
          "401 Unauthorized: this ceilsim serve needs its token: open /?token=TOKEN or send "
          "'Authorization: Bearer TOKEN'.\n",
          "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.method == "POST" && !SameOrigin(req)) {
      Error(res, 403, "cross-origin request refused");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });

  s.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        try {
          std::rethrow_exception(ep);
        } catch (const AccessDenied& e) {
          Error(res, 403, e.what());
        } catch (const InputError& e) {
          Error(res, 400, e.what());
        } catch (const std::exception& e) {
          Error(res, 500, e.what());
        } catch (...) {
          Error(res, 500, "unknown error");
        }
      });

  s.Get("/", [this](const httplib::Request& req, httplib::Response& res) {
    if (!options_.token.empty() && req.has_param("token")) {
      // Keep the token in a cookie for the page's own requests, and take it out of the address bar.
      res.set_header("Set-Cookie", "ceilsim_token=" + req.get_param_value("token") +
                                       "; Path=/; HttpOnly; SameSite=Strict");
      res.set_redirect("/");
      return;
    }
    if (viewers() >= options_.viewers) {
      res.status = 503;
      res.set_content(FullPage(options_.viewers), "text/html; charset=utf-8");
      return;
    }
    res.set_header("Content-Security-Policy",
                   "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
                   "connect-src 'self'; img-src 'self' blob:");
    res.set_content(Page("page.html"), "text/html; charset=utf-8");
  });

  s.Get("/viewers", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content("{\"viewers\": " + std::to_string(viewers()) +
                        ", \"limit\": " + std::to_string(options_.viewers) + "}\n",
                    "application/json");
  });

  s.Get("/stream", [this](const httplib::Request& req, httplib::Response& res) {
    auto viewer = std::make_shared<Viewer>();
    {
      std::lock_guard<std::mutex> lock(viewers_mutex_);
      if (int(viewers_.size()) >= options_.viewers) {
        Error(res, 503,
              "this session already has " + std::to_string(options_.viewers) +
                  " viewers (the --viewers limit)");
        return;
      }
      std::string id = req.get_param_value("viewer");
      if (id.empty() || id.size() > 64 || viewers_.count(id))
        id = std::string("v").append(std::to_string(++viewer_counter_));
      viewer->id = id;
      viewers_[id] = viewer;
    }
    viewer->deltas = req.get_param_value("delta") == "1";
    if (!viewer->deltas) hub_.AddWholeViewer();
    res.set_header("X-Viewer", viewer->id);
    res.set_content_provider(
        std::string("multipart/x-mixed-replace; boundary=") + kBoundary,
        [this, viewer](size_t, httplib::DataSink& sink) {
          if (!viewer->started) {
            viewer->started = true;
            const std::string open = std::string("--") + kBoundary + "\r\n";
            if (!sink.write(open.data(), open.size())) return false;
          }
          if (viewer->closed || hub_.closed()) {
            sink.done();
            return true;
          }
          auto frame = hub_.WaitNewer(viewer->last_sequence, kKeepAlive);
          if (viewer->closed || hub_.closed()) {
            sink.done();
            return true;
          }
          // Each part is followed at once by the next boundary: a browser shows a part only once
          // it has seen the boundary after it.
          const std::string next = std::string("\r\n--") + kBoundary + "\r\n";
          if (!frame) {  // nothing new: a tiny part that proves the viewer is still there
            const std::string ping =
                "Content-Type: text/plain\r\nContent-Length: 4\r\n\r\nping" + next;
            return sink.write(ping.data(), ping.size());
          }
          auto send = [&](const EncodedFrame& f) {
            std::string head =
                "Content-Type: image/jpeg\r\nContent-Length: " + std::to_string(f.jpeg.size()) +
                "\r\nX-Sequence: " + std::to_string(f.sequence) +
                "\r\nX-Size: " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                "\r\nX-Key: " + std::to_string(f.key());
            if (!f.whole()) {
              head += "\r\nX-Rects:";
              char one[80];
              for (const DeltaRect& r : f.rects) {
                std::snprintf(one, sizeof one, " %d,%d,%d,%d,%d,%d", r.x, r.y, r.w, r.h, r.ax,
                              r.ay);
                head += one;
              }
            }
            head += "\r\n\r\n";
            return sink.write(head.data(), head.size()) &&
                   sink.write(f.jpeg.data(), f.jpeg.size()) && sink.write(next.data(), next.size());
          };
          viewer->last_sequence = frame->sequence;
          // A delta needs its whole frame first; a whole viewer gets only that (the whole frame
          // it asked for follows).
          if (!frame->whole() && frame->key() != viewer->last_key) {
            viewer->last_key = frame->key();
            if (!send(*frame->base)) return false;
          }
          if (!frame->whole() && !viewer->deltas) return true;
          viewer->last_key = frame->key();
          return send(*frame);
        },
        [this, viewer](bool) {
          if (!viewer->deltas) hub_.RemoveWholeViewer();
          std::lock_guard<std::mutex> lock(viewers_mutex_);
          auto it = viewers_.find(viewer->id);
          if (it != viewers_.end() && it->second == viewer) viewers_.erase(it);
        });
  });

  s.Post("/bye", [this](const httplib::Request& req, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(viewers_mutex_);
    auto it = viewers_.find(req.get_param_value("viewer"));
    if (it != viewers_.end()) {
      // Free the slot now (a reload must not find the session full); the stream ends when its
      // wait returns.
      it->second->closed = true;
      viewers_.erase(it);
    }
    sequencer_.Forget(req.get_param_value("viewer"));
    res.status = 204;
  });

  s.Post("/input", [this](const httplib::Request& req, httplib::Response& res) {
    InputBatch batch;
    try {
      batch = ParseInputBatch(req.body);
    } catch (const InputError& e) {
      Error(res, 400, std::string("input: ") + e.what());
      return;
    }
    // The page numbers its batches (?viewer=ID&seq=N) and keeps several in flight; scripts may
    // send unnumbered batches, applied as they come.
    const std::string seq = req.get_param_value("seq");
    if (!seq.empty()) {
      char* end = nullptr;
      const unsigned long long n = std::strtoull(seq.c_str(), &end, 10);
      if (seq.size() > 18 || *end != '\0' || n == 0) {
        Error(res, 400, "input: seq '" + seq.substr(0, 20) + "' is not a positive integer");
        return;
      }
      std::string page = req.get_param_value("viewer");
      if (page.size() > 64) page.resize(64);
      batch.events = sequencer_.Accept(page, n, std::move(batch.events));
    }
    if (!batch.events.empty()) loop_.PushInput(std::move(batch.events));
    res.status = 204;
  });

  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(StateBody(), "application/json");
  });

  s.Get("/api/widgets", [this](const httplib::Request&, httplib::Response& res) {
    std::string body;
    loop_.Run([&](WebSession& session) { body = session.WidgetsJson(); });
    res.set_content(body + "\n", "application/json");
  });

  s.Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) {
    JsonLimits limits;
    limits.max_bytes = 64 * 1024;
    std::string body;
    try {
      const JsonValue command = ParseJson(req.body, limits);
      command.AsObject("command");
      loop_.Run([&](WebSession& session) { session.Command(command); });
    } catch (const AccessDenied& e) {
      Error(res, 403, e.what());
      return;
    } catch (const InputError& e) {
      Error(res, 400, e.what());
      return;
    }
    // A drive runs one step a frame, as in the UI; answer once it has finished.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    for (bool pending = true;
         pending && !hub_.closed() && std::chrono::steady_clock::now() < deadline;) {
      loop_.Run([&](WebSession& session) { pending = session.CommandPending(); });
      if (pending) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    res.set_content(StateBody(), "application/json");
  });

  auto range = [this](httplib::Response& res, bool pfm) {
    ImageF image;
    loop_.Run([&](WebSession& session) { image = session.Range(); });
    if (image.empty()) {
      Error(res, 404, "no measurement yet (POST /api/command {\"measure\": true})");
      return;
    }
    const std::string path = TempPath(pfm ? ".pfm" : ".png");
    if (pfm)
      WritePfm(path, image);
    else
      WritePng16(path, image);
    res.set_content(Slurp(path), pfm ? "application/octet-stream" : "image/png");
    std::filesystem::remove(path);
  };
  s.Get("/api/range.pfm",
        [range](const httplib::Request&, httplib::Response& res) { range(res, true); });
  s.Get("/api/range.png",
        [range](const httplib::Request&, httplib::Response& res) { range(res, false); });

  s.Get("/api/map.ply", [this](const httplib::Request&, httplib::Response& res) {
    PointCloud cloud;
    loop_.Run([&](WebSession& session) { cloud = session.Map(); });
    const std::string path = TempPath(".ply");
    WritePly(path, cloud);
    res.set_content(Slurp(path), "application/octet-stream");
    std::filesystem::remove(path);
  });
}

}  // namespace ceilsim::web
