#pragma once
// The HTTP side of `ceilsim serve` (cpp-httplib): fixed routes only.
//   GET  /               the page (embedded), or the "too many viewers" page (503)
//   GET  /stream         multipart/x-mixed-replace JPEG frames, one connection per viewer
//   POST /input          a JSON batch of input events (browser_input.h) -> 204, 400;
//                        ?viewer=ID&seq=N puts a page's batches back in order (input_sequencer.h)
//   POST /bye            the page is going away: end its stream now
//   GET  /viewers        {"viewers": n, "limit": N}
//   GET  /api/widgets         where each named widget was drawn, framebuffer pixels
//   GET  /api/state, /api/range.pfm, /api/range.png, /api/map.ply; POST /api/command
// With a token every request must carry it (access_token.h), else 401. POSTs from another
// origin (a web page the user visits elsewhere) get 403.
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "web/frame_hub.h"
#include "web/guard_options.h"
#include "web/input_sequencer.h"
#include "web/render_loop.h"

namespace httplib {
class Server;
}

namespace ceilsim::web {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;       // 0: any free port (printed)
  std::string token;     // empty: no token
  int viewers = 4;       // simultaneous streams
  size_t max_body = 256 * 1024;  // request bodies (input batches are capped lower)
  GuardOptions guard;            // header/body deadlines, connection caps (connection_guard.h)
};

class WebServer {
 public:
  WebServer(ServeOptions options, RenderLoop& loop, FrameHub& hub);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Binds the listening socket without SO_REUSEPORT; throws InputError naming host and port
  // when it is taken or cannot be bound. Returns the bound port.
  int Bind();
  // Serves until Stop(); returns false when listening failed.
  bool Listen();
  // Ends every stream and the listener (thread-safe, idempotent).
  void Stop();
  int viewers() const;

 private:
  struct Viewer;
  void Routes();
  std::string TempPath(const char* suffix);
  std::string StateBody();

  ServeOptions options_;
  RenderLoop& loop_;
  FrameHub& hub_;
  std::unique_ptr<httplib::Server> server_;
  std::string temp_dir_;
  std::atomic<uint64_t> temp_counter_{0};
  mutable std::mutex viewers_mutex_;
  std::map<std::string, std::shared_ptr<Viewer>> viewers_;
  uint64_t viewer_counter_ = 0;
  InputSequencer sequencer_;
};

}  // namespace ceilsim::web
