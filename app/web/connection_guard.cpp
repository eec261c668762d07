#include "web/connection_guard.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace ceilsim::web {

using Clock = ConnectionLimiter::Clock;

// --- ConnectionLimiter ---------------------------------------------------------------------

std::shared_ptr<ConnectionLimiter::Connection> ConnectionLimiter::Admit(const std::string& address,
                                                                        Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  int held = 0, waiting = 0;
  if (auto it = by_address_.find(address); it != by_address_.end()) {
    held = int(it->second.size());
    waiting = int(std::count_if(it->second.begin(), it->second.end(),
                                [](const auto& c) { return c->waiting; }));
  }
  const bool address_full =
      held >= options_.max_per_client || waiting >= options_.max_waiting_per_client;
  // Room is made by the longest-waiting header of the same address; only a full server takes
  // it from any address.
  if ((address_full && !EvictOldestWaiting(&address, now)) ||
      (total_ >= options_.max_connections && !EvictOldestWaiting(nullptr, now))) {
    ++refused_;
    return nullptr;
  }
  auto c = std::make_shared<Connection>();
  c->address = address;
  c->since = now;
  by_address_[address].push_back(c);  // looked up again: an eviction may have erased the entry
  ++total_;
  return c;
}

bool ConnectionLimiter::EvictOldestWaiting(const std::string* address, Clock::time_point now) {
  std::shared_ptr<Connection> oldest;
  auto consider = [&](const std::list<std::shared_ptr<Connection>>& list) {
    for (const auto& c : list)
      if (c->waiting && !c->evicted && now - c->since >= options_.evict_after &&
          (!oldest || c->since < oldest->since))
        oldest = c;
  };
  if (address) {
    auto it = by_address_.find(*address);
    if (it != by_address_.end()) consider(it->second);
  } else {
    for (const auto& [a, list] : by_address_) consider(list);
  }
  if (!oldest) return false;
  // It stops counting now (its thread closes it within one poll slice): the slot is free.
  oldest->evicted = true;
  ++evicted_;
  auto& list = by_address_[oldest->address];
  list.remove(oldest);
  --total_;
  if (list.empty()) by_address_.erase(oldest->address);
  return true;
}

void ConnectionLimiter::HeaderReceived(const std::shared_ptr<Connection>& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  c->waiting = false;
}

void ConnectionLimiter::AwaitingHeader(const std::shared_ptr<Connection>& c,
                                       Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  c->waiting = true;
  c->since = now;
}

void ConnectionLimiter::Release(const std::shared_ptr<Connection>& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (c->evicted) return;  // already uncounted
  auto it = by_address_.find(c->address);
  if (it == by_address_.end()) return;
  const size_t before = it->second.size();
  it->second.remove(c);
  if (it->second.size() != before) --total_;
  if (it->second.empty()) by_address_.erase(it);
}

int ConnectionLimiter::Count(const std::string& address) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = by_address_.find(address);
  return it == by_address_.end() ? 0 : int(it->second.size());
}

int ConnectionLimiter::Waiting(const std::string& address) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = by_address_.find(address);
  if (it == by_address_.end()) return 0;
  return int(std::count_if(it->second.begin(), it->second.end(),
                           [](const auto& c) { return c->waiting; }));
}

int ConnectionLimiter::Total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

// --- GrowingPool ---------------------------------------------------------------------------

GrowingPool::~GrowingPool() { shutdown(); }

void GrowingPool::enqueue(std::function<void()> fn) {
  std::lock_guard<std::mutex> lock(mutex_);
  jobs_.push_back(std::move(fn));
  if (idle_ < jobs_.size() && threads_.size() < max_threads_)
    threads_.emplace_back([this] { Worker(); });
  cv_.notify_one();
}

void GrowingPool::shutdown() {
  std::vector<std::thread> threads;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
    threads.swap(threads_);
  }
  cv_.notify_all();
  for (std::thread& t : threads) t.join();
}

void GrowingPool::Worker() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ++idle_;
      cv_.wait(lock, [&] { return shutdown_ || !jobs_.empty(); });
      --idle_;
      if (jobs_.empty()) return;  // shut down with nothing left to do
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job();
  }
}

// --- The guarded connection ----------------------------------------------------------------

namespace {

constexpr size_t kMaxHeader = 16 * 1024;
constexpr auto kSlice = std::chrono::milliseconds(50);  // how often a wait looks at stop / evict

std::string PeerAddress(socket_t sock) {
  sockaddr_storage a{};
  socklen_t n = sizeof a;
  if (getpeername(sock, reinterpret_cast<sockaddr*>(&a), &n) != 0) return "?";
  char text[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(&a)->sin_addr, text, sizeof text);
  } else if (a.ss_family == AF_INET6) {
    const in6_addr& v6 = reinterpret_cast<sockaddr_in6*>(&a)->sin6_addr;
    if (IN6_IS_ADDR_V4MAPPED(&v6))
      inet_ntop(AF_INET, &v6.s6_addr[12], text, sizeof text);
    else
      inet_ntop(AF_INET6, &v6, text, sizeof text);
  }
  return text;
}

void IpAndPort(socket_t sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t n = sizeof a;
  const int rc = peer ? getpeername(sock, reinterpret_cast<sockaddr*>(&a), &n)
                      : getsockname(sock, reinterpret_cast<sockaddr*>(&a), &n);
  ip.clear();
  port = 0;
  if (rc != 0) return;
  char text[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<sockaddr_in*>(&a);
    inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<sockaddr_in6*>(&a);
    inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  }
  ip = text;
}

// A short answer sent without waiting (the client may not read), then the caller closes.
void SendAndForget(socket_t sock, const char* status, const char* text) {
  const std::string body = std::string(text) + "\n";
  const std::string msg = std::string("HTTP/1.1 ") + status +
                          "\r\nContent-Type: text/plain\r\nConnection: close\r\nContent-Length: " +
                          std::to_string(body.size()) + "\r\n\r\n" + body;
  [[maybe_unused]] const ssize_t n =
      send(sock, msg.data(), msg.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

// The socket as httplib's Stream, with the bytes read ahead while waiting for the header
// served first, and every read bounded by one deadline for the whole request.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock, const ConnectionLimiter::Connection& c,
                 const std::atomic<socket_t>& server_socket, std::chrono::milliseconds io_timeout)
      : sock_(sock), connection_(c), server_socket_(server_socket), io_timeout_(io_timeout) {}

  enum class Header { kComplete, kTimeout, kClosed, kTooLarge };

  // Reads until the unread bytes hold a whole header (up to its empty line).
  Header ReadHeader(Clock::time_point deadline) {
    for (;;) {
      if (const size_t n = HeaderLength(); n > 0) {
        body_start_ = consumed_ + n;
        return Header::kComplete;
      }
      if (buf_.size() - pos_ >= kMaxHeader) return Header::kTooLarge;
      if (!Wait(POLLIN, deadline))
        return Clock::now() >= deadline ? Header::kTimeout : Header::kClosed;
      if (!Fill()) return Header::kClosed;
    }
  }
  bool HasUnread() const { return pos_ < buf_.size(); }
  // Bytes handed out since the last complete header ended (its body, as far as it was read).
  uint64_t BodyBytesRead() const { return consumed_ > body_start_ ? consumed_ - body_start_ : 0; }
  // Waits for the first byte of the next request on a kept-alive connection.
  bool WaitNextRequest(Clock::time_point until) { return HasUnread() || Wait(POLLIN, until); }
  void SetReadDeadline(Clock::time_point d) { read_deadline_ = d; }

  bool is_readable() const override {
    if (HasUnread()) return true;
    if (Wait(POLLIN, std::min(read_deadline_, Clock::now() + io_timeout_))) return true;
    read_failed_ = true;
    return false;
  }
  // A read ran out of time (or was stopped): the connection is not to be reused.
  bool read_failed() const { return read_failed_; }
  bool is_writable() const override { return Wait(POLLOUT, Clock::now() + io_timeout_, false); }
  ssize_t read(char* ptr, size_t size) override {
    if (!HasUnread()) {
      if (!is_readable()) return -1;
      if (!Fill()) {
        read_failed_ = true;
        return -1;
      }
    }
    const size_t n = std::min(size, buf_.size() - pos_);
    std::memcpy(ptr, buf_.data() + pos_, n);
    pos_ += n;
    consumed_ += n;
    if (pos_ == buf_.size()) buf_.clear(), pos_ = 0;
    return ssize_t(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    return send(sock_, ptr, size, MSG_NOSIGNAL);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    IpAndPort(sock_, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    IpAndPort(sock_, false, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  // Bytes of the unread data up to and including the header's empty line, 0 if incomplete.
  size_t HeaderLength() const {
    const std::string_view unread(buf_.data() + pos_, buf_.size() - pos_);
    const size_t crlf = unread.find("\n\r\n"), lf = unread.find("\n\n");
    const size_t a = crlf == std::string_view::npos ? crlf : crlf + 3;
    const size_t b = lf == std::string_view::npos ? lf : lf + 2;
    const size_t end = std::min(a, b);
    return end == std::string_view::npos ? 0 : end;
  }
  // Appends what the socket has (it is readable); false at EOF or error.
  bool Fill() {
    char chunk[4096];
    ssize_t n;
    do {
      n = recv(sock_, chunk, sizeof chunk, 0);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return false;
    if (pos_ > 0 && pos_ == buf_.size()) buf_.clear(), pos_ = 0;
    buf_.append(chunk, size_t(n));
    return true;
  }
  // Polls in short slices until `events`, `until`, the server's stop or (reading) eviction.
  bool Wait(short events, Clock::time_point until, bool reading = true) const {
    for (;;) {
      if (server_socket_ == INVALID_SOCKET) return false;
      if (reading && connection_.evicted) return false;
      const auto now = Clock::now();
      if (now >= until) return false;
      const auto slice = std::min<Clock::duration>(until - now, kSlice);
      pollfd p{sock_, events, 0};
      const int ms = int(std::chrono::ceil<std::chrono::milliseconds>(slice).count());
      const int rc = poll(&p, 1, ms);
      if (rc < 0 && errno != EINTR) return false;
      if (rc > 0) return (p.revents & (events | POLLHUP | POLLERR)) != 0 && !(p.revents & POLLNVAL);
    }
  }

  socket_t sock_;
  const ConnectionLimiter::Connection& connection_;
  const std::atomic<socket_t>& server_socket_;
  std::chrono::milliseconds io_timeout_;
  Clock::time_point read_deadline_ = Clock::time_point::max();
  mutable bool read_failed_ = false;
  uint64_t consumed_ = 0, body_start_ = 0;
  std::string buf_;
  size_t pos_ = 0;
};

}  // namespace

GuardedServer::GuardedServer(GuardOptions options) : options_(options), limiter_(options) {
  const size_t threads = size_t(options.max_connections) + 8;  // + room for refusals
  new_task_queue = [threads] { return new GrowingPool(threads); };
}

bool GuardedServer::WidenBacklog(int backlog) {
  const socket_t s = svr_sock_;
  return s != INVALID_SOCKET && ::listen(s, backlog) == 0;
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  auto c = limiter_.Admit(PeerAddress(sock));
  bool ok = false;
  if (!c)
    SendAndForget(
        sock, "503 Service Unavailable",
        "ceilsim serve: too many connections from your address (or in all); try again later");
  else
    ok = Serve(sock, c);
  if (c) limiter_.Release(c);
  shutdown(sock, SHUT_RDWR);
  close(sock);
  return ok;
}

bool GuardedServer::Serve(socket_t sock, const std::shared_ptr<ConnectionLimiter::Connection>& c) {
  const auto io = std::chrono::milliseconds(1000 * read_timeout_sec_ + read_timeout_usec_ / 1000);
  DeadlineStream stream(sock, *c, svr_sock_, io);
  auto header_deadline = c->since + options_.header_timeout;
  for (size_t request = 0; request < keep_alive_max_count_; ++request) {
    if (request > 0) {
      const auto idle_end = Clock::now() + std::chrono::seconds(keep_alive_timeout_sec_);
      limiter_.AwaitingHeader(c);
      if (!stream.WaitNextRequest(idle_end)) return true;  // idle, stopped or evicted: close
      header_deadline = Clock::now() + options_.header_timeout;
    }
    switch (stream.ReadHeader(header_deadline)) {
      case DeadlineStream::Header::kComplete:
        break;
      case DeadlineStream::Header::kTooLarge:
        SendAndForget(sock, "431 Request Header Fields Too Large", "request header over 16 KiB");
        return false;
      case DeadlineStream::Header::kTimeout:
        SendAndForget(sock, "408 Request Timeout", "the request header did not arrive in time");
        return false;
      case DeadlineStream::Header::kClosed:
        return false;
    }
    limiter_.HeaderReceived(c);
    stream.SetReadDeadline(Clock::now() + options_.body_timeout);
    const bool last = request + 1 == keep_alive_max_count_ || Stopping();
    bool closed = false;
    uint64_t body_length = 0;
    bool chunked = false;
    const auto look = [&](httplib::Request& req) {
      body_length = std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10);
      chunked = req.get_header_value("Transfer-Encoding") == "chunked";
    };
    if (!process_request(stream, last, closed, look)) return false;
    if (stream.read_failed()) return false;  // a body cut at its deadline: do not read on
    // A body left unread (a request refused before its body, such as a 401) would be taken for
    // the next request: the connection ends instead.
    if (chunked || stream.BodyBytesRead() < body_length) return true;
    if (closed || last) return true;
  }
  return true;
}

}  // namespace ceilsim::web
