// The slow-client guard of `ceilsim serve` (app/web/connection_guard.h): the limiter's
// admissions worked out by hand, and a real GuardedServer on loopback against idle, trickling
// and over-the-cap clients. Clients from 127.0.0.2.. stand for other machines (all of 127/8
// is loopback on Linux).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "web/connection_guard.h"

namespace ceilsim::web {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// A sanitizer's build (tests/e2e/CMakeLists.txt: 10 under TSan, where a new thread costs
// milliseconds and 256 admissions take seconds) stretches the real server's limits and the
// tests' bounds alike; the normal build runs them at 1. The limiter's own tests use explicit
// time points and are never scaled.
#ifndef CEILSIM_TEST_TIME_FACTOR
#define CEILSIM_TEST_TIME_FACTOR 1
#endif
constexpr int kTimeFactor = CEILSIM_TEST_TIME_FACTOR;
constexpr std::chrono::milliseconds Scaled(std::chrono::milliseconds d) { return d * kTimeFactor; }

GuardOptions Small() {
  GuardOptions o;
  o.max_per_client = 4;
  o.max_waiting_per_client = 2;
  o.max_connections = 6;
  o.evict_after = 250ms;
  return o;
}

TEST(ConnectionLimiter, WaitingCapRefusesFreshAndEvictsTheOldest) {
  ConnectionLimiter l(Small());
  const auto t0 = Clock::time_point() + 100s;
  auto a1 = l.Admit("a", t0);
  auto a2 = l.Admit("a", t0 + 10ms);
  ASSERT_TRUE(a1 && a2);
  EXPECT_EQ(l.Waiting("a"), 2);
  // Both waited less than 250 ms: the third is refused at once.
  EXPECT_EQ(l.Admit("a", t0 + 100ms), nullptr);
  EXPECT_EQ(l.refused(), 1u);
  // At 300 ms a1 (waited 300 ms) makes room; a2 (290 ms) stays.
  auto a3 = l.Admit("a", t0 + 300ms);
  ASSERT_TRUE(a3);
  EXPECT_TRUE(a1->evicted);
  EXPECT_FALSE(a2->evicted);
  EXPECT_EQ(l.Count("a"), 2);
  EXPECT_EQ(l.evicted(), 1u);
  l.Release(a1);  // its thread closes it later: counted once only
  EXPECT_EQ(l.Total(), 2);
  // Another address is not affected.
  EXPECT_TRUE(l.Admit("b", t0 + 300ms));
  EXPECT_EQ(l.Total(), 3);
}

TEST(ConnectionLimiter, ConnectionsWithAHeaderAreNeverEvicted) {
  ConnectionLimiter l(Small());
  const auto t0 = Clock::time_point() + 100s;
  std::vector<std::shared_ptr<ConnectionLimiter::Connection>> held;
  for (int i = 0; i < 4; ++i) {
    held.push_back(l.Admit("a", t0));
    ASSERT_TRUE(held.back()) << i;
    l.HeaderReceived(held.back());
  }
  EXPECT_EQ(l.Waiting("a"), 0);
  // Four of four held, none waiting: refused however long they have been open.
  EXPECT_EQ(l.Admit("a", t0 + 3600s), nullptr);
  for (const auto& c : held) EXPECT_FALSE(c->evicted);
  // One goes back to waiting (keep-alive idle): after 250 ms it makes room.
  l.AwaitingHeader(held[2], t0 + 10s);
  EXPECT_EQ(l.Admit("a", t0 + 10s + 100ms), nullptr);
  EXPECT_TRUE(l.Admit("a", t0 + 10s + 300ms));
  EXPECT_TRUE(held[2]->evicted);
  l.Release(held[0]);
  EXPECT_EQ(l.Count("a"), 3);
}

TEST(ConnectionLimiter, ServerCapTakesTheOldestWaitingOfAnyAddress) {
  ConnectionLimiter l(Small());  // 6 in all
  const auto t0 = Clock::time_point() + 100s;
  std::vector<std::shared_ptr<ConnectionLimiter::Connection>> c;
  for (const char* a : {"a", "a", "b", "b", "c", "c"}) c.push_back(l.Admit(a, t0));
  for (const auto& x : c) ASSERT_TRUE(x);
  for (int i = 1; i < 6; ++i) l.HeaderReceived(c[i]);  // c[0] still waits
  EXPECT_EQ(l.Admit("d", t0 + 100ms), nullptr);        // c[0] too young
  EXPECT_TRUE(l.Admit("d", t0 + 300ms));
  EXPECT_TRUE(c[0]->evicted);
  EXPECT_EQ(l.Total(), 6);
}

// --- A real server ---------------------------------------------------------------------------

class GuardedServerTest : public ::testing::Test {
 protected:
  virtual GuardOptions Options() const {
    GuardOptions o;
    o.header_timeout = Scaled(400ms);
    o.body_timeout = Scaled(400ms);
    o.evict_after = Scaled(250ms);
    o.max_per_client = 64;
    o.max_waiting_per_client = 16;
    return o;
  }
  void SetUp() override {
    server_ = std::make_unique<GuardedServer>(Options());
    server_->set_read_timeout(5);
    server_->Get("/hi", [](const httplib::Request&, httplib::Response& res) {
      res.set_content("hi", "text/plain");
    });
    server_->Post("/echo", [](const httplib::Request& req, httplib::Response& res) {
      res.set_content(req.body, "text/plain");
    });
    port_ = server_->bind_to_any_port("127.0.0.1");
    ASSERT_GT(port_, 0);
    ASSERT_TRUE(server_->WidenBacklog());
    thread_ = std::thread([this] { server_->listen_after_bind(); });
  }
  void TearDown() override {
    for (int fd : open_) close(fd);
    if (!stopped_) Stop();
  }
  void Stop() {
    while (!server_->is_running()) std::this_thread::sleep_for(1ms);
    server_->stop();
    thread_.join();
    stopped_ = true;
  }

  // A connected socket from `from` (a loopback address), kept until the test ends.
  int Connect(const char* from = "127.0.0.1") {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in me{};
    me.sin_family = AF_INET;
    inet_pton(AF_INET, from, &me.sin_addr);
    EXPECT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&me), sizeof me), 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(uint16_t(port_));
    inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    EXPECT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to), 0);
    open_.push_back(fd);
    return fd;
  }
  static void Send(int fd, const std::string& s) {
    ASSERT_EQ(send(fd, s.data(), s.size(), MSG_NOSIGNAL), ssize_t(s.size()));
  }
  // Everything the server sends until it closes or `limit` passes; *closed tells which.
  static std::string ReadAll(int fd, std::chrono::milliseconds limit, bool* closed = nullptr) {
    std::string got;
    const auto end = Clock::now() + limit;
    if (closed) *closed = false;
    while (Clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      const int ms =
          int(std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count()) +
          1;
      if (poll(&p, 1, ms) <= 0) continue;
      char b[4096];
      const ssize_t n = recv(fd, b, sizeof b, 0);
      if (n <= 0) {
        if (closed) *closed = true;
        break;
      }
      got.append(b, size_t(n));
      if (!closed && got.find("\r\n\r\n") != std::string::npos) break;
    }
    return got;
  }
  // One GET /hi on a fresh connection from 127.0.0.1: the time to the whole answer.
  std::chrono::milliseconds TimeGoodRequest() {
    const auto t = Clock::now();
    const int fd = Connect();
    Send(fd, "GET /hi HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    bool closed = false;
    const std::string answer = ReadAll(fd, Scaled(3000ms), &closed);
    EXPECT_NE(answer.find("200 OK"), std::string::npos)
        << answer << " (waiting from 127.0.0.1: " << server_->limiter().Waiting("127.0.0.1") << ")";
    EXPECT_NE(answer.find("\r\n\r\nhi"), std::string::npos) << answer;
    return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t);
  }

  std::unique_ptr<GuardedServer> server_;
  int port_ = 0;
  std::thread thread_;
  std::vector<int> open_;
  bool stopped_ = false;
};

// The default header deadline (4 s): the attackers are still held while the good requests run.
class GuardedServerUnderAttack : public GuardedServerTest {
 protected:
  GuardOptions Options() const override {
    GuardOptions o;
    o.header_timeout *= kTimeFactor;
    return o;
  }
};

TEST_F(GuardedServerTest, AnswersAndKeepsAlive) {
  const int fd = Connect();
  Send(fd, "GET /hi HTTP/1.1\r\nHost: x\r\n\r\n");
  std::string a = ReadAll(fd, Scaled(2000ms));
  EXPECT_NE(a.find("200 OK"), std::string::npos) << a;
  // A pipelined POST with its body in the same packet as the header.
  Send(fd, "POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\nConnection: close\r\n\r\nhello");
  bool closed = false;
  a = ReadAll(fd, Scaled(2000ms), &closed);
  EXPECT_NE(a.find("\r\n\r\nhello"), std::string::npos) << a;
  EXPECT_TRUE(closed);
}

TEST_F(GuardedServerTest, AnUnreadBodyEndsTheConnection) {
  // A handler that answers without reading the body (as the token check does): the body must
  // not be taken for the next request.
  server_->set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (req.path != "/refuse") return httplib::Server::HandlerResponse::Unhandled;
    res.status = 401;
    return httplib::Server::HandlerResponse::Handled;
  });
  const int fd = Connect();
  const auto t = Clock::now();
  Send(fd, "POST /refuse HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\n\r\n[]");
  bool closed = false;
  const std::string a = ReadAll(fd, Scaled(2000ms), &closed);
  EXPECT_NE(a.find("401"), std::string::npos) << a;
  EXPECT_EQ(a.find("408"), std::string::npos) << "'[]' was read as the next request: " << a;
  EXPECT_TRUE(closed);
  EXPECT_LE(Clock::now() - t, Scaled(200ms));  // at once, not at the header deadline
  // A body that was read keeps the connection (AnswersAndKeepsAlive).
}

TEST_F(GuardedServerTest, TricklingHeaderIsCutAtTheDeadline) {
  const int fd = Connect();
  const auto t = Clock::now();
  // A byte every 50 ms: each recv() would be in time, the header never is.
  const std::string line =
      "GET /hi HTTP/1.1\r\nX-Slow: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa";
  std::string answer;
  for (char ch : line) {
    if (send(fd, &ch, 1, MSG_NOSIGNAL) != 1) break;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) > 0) break;
  }
  bool closed = false;
  answer = ReadAll(fd, Scaled(3000ms), &closed);
  const auto took = Clock::now() - t;
  EXPECT_NE(answer.find("408"), std::string::npos) << answer;
  EXPECT_TRUE(closed);
  EXPECT_GE(took, Scaled(350ms));
  EXPECT_LE(took, Scaled(1500ms));
}

TEST_F(GuardedServerTest, SlowBodyIsCutAtTheDeadline) {
  const int fd = Connect();
  const auto t = Clock::now();
  Send(fd, "POST /echo HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n0123456789");
  bool closed = false;
  ReadAll(fd, Scaled(3000ms), &closed);
  EXPECT_TRUE(closed);
  EXPECT_LE(Clock::now() - t, Scaled(1500ms));
}

TEST_F(GuardedServerUnderAttack, TwoHundredFiftySixIdleAndTricklingClientsDoNotDelayAGoodRequest) {
  // 8 other addresses x 32 connections: half idle, half with part of a header.
  for (int a = 2; a <= 9; ++a) {
    const std::string from = "127.0.0." + std::to_string(a);
    for (int i = 0; i < 32; ++i) {
      const int fd = Connect(from.c_str());
      if (i % 2) send(fd, "GET / HTTP/1.1\r\nHost:", 22, MSG_NOSIGNAL);
    }
  }
  // And 64 more from the good client's own address.
  for (int i = 0; i < 64; ++i) Connect();
  // They hold their connections (a burst of fresh ones is refused until its oldest has waited
  // 250 ms; from then on the longest-waiting one of an address makes room for a newcomer).
  // Each one beyond an address's 16 waiting is refused or evicts one: 8 x 16 + 48 = 176 once
  // all are admitted (on a loaded machine, or under TSan, that takes a while). Then the 16 of
  // our address get older than the eviction age.
  for (int i = 0; i < 2000 && server_->limiter().refused() + server_->limiter().evicted() < 176;
       ++i)
    std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(300ms);
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE("good request " + std::to_string(k));
    EXPECT_LE(TimeGoodRequest(), Scaled(1000ms)) << "request " << k;
    std::this_thread::sleep_for(100ms);
  }
  // Each address holds at most 16 waiting connections; the rest were refused or evicted.
  EXPECT_LE(server_->limiter().Total(), 9 * 16 + 1);
  EXPECT_GT(server_->limiter().refused() + server_->limiter().evicted(), 0u);
}

TEST_F(GuardedServerTest, OverTheCapIsRefusedAtOnce) {
  std::vector<int> idle;
  for (int i = 0; i < 16; ++i) idle.push_back(Connect("127.0.0.5"));
  // All admitted (polled: a loaded or instrumented server accepts more slowly), none old
  // enough to evict (the eviction age: 250 ms, scaled).
  for (int i = 0; i < 20 * kTimeFactor && server_->limiter().Waiting("127.0.0.5") < 16; ++i)
    std::this_thread::sleep_for(10ms);
  EXPECT_EQ(server_->limiter().Waiting("127.0.0.5"), 16);
  const auto t = Clock::now();
  const int extra = Connect("127.0.0.5");
  bool closed = false;
  const std::string answer = ReadAll(extra, Scaled(2000ms), &closed);
  EXPECT_NE(answer.find("503"), std::string::npos) << answer;
  EXPECT_TRUE(closed);
  EXPECT_LE(Clock::now() - t, Scaled(200ms));
  // Once they have waited 250 ms, a newcomer takes the oldest one's place.
  std::this_thread::sleep_for(Scaled(300ms));
  const int newcomer = Connect("127.0.0.5");
  Send(newcomer, "GET /hi HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_NE(ReadAll(newcomer, Scaled(2000ms)).find("200 OK"), std::string::npos);
  ReadAll(idle[0], Scaled(1000ms), &closed);
  EXPECT_TRUE(closed) << "the oldest idle connection was not closed";
}

TEST_F(GuardedServerTest, StopReturnsWhileClientsHoldConnections) {
  for (int i = 0; i < 20; ++i) Connect("127.0.0.7");
  std::this_thread::sleep_for(50ms);
  const auto t = Clock::now();
  Stop();
  EXPECT_LE(Clock::now() - t, Scaled(1000ms));
}

}  // namespace
}  // namespace ceilsim::web
