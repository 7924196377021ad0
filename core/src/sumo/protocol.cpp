#include "merge/sumo/protocol.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace merge::sumo::protocol {

namespace {

class Writer {
 public:
  template <class T>
  Writer& raw(const T& x) {
    const auto* p = reinterpret_cast<const char*>(&x);
    out_.append(p, sizeof x);
    return *this;
  }
  Writer& i32(std::int32_t x) { return raw(x); }
  Writer& f64(double x) { return raw(x); }
  Writer& flag(bool x) { return raw(static_cast<std::uint8_t>(x ? 1 : 0)); }
  Writer& str(const std::string& s) {
    raw(static_cast<std::uint32_t>(s.size()));
    out_ += s;
    return *this;
  }
  Writer& strings(const std::vector<std::string>& v) {
    raw(static_cast<std::uint32_t>(v.size()));
    for (const auto& s : v) str(s);
    return *this;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : p_(in.data()), end_(in.data() + in.size()) {}
  template <class T>
  T raw() {
    if (static_cast<std::size_t>(end_ - p_) < sizeof(T)) throw ProtocolError("truncated message");
    T x;
    std::memcpy(&x, p_, sizeof x);
    p_ += sizeof x;
    return x;
  }
  std::int32_t i32() { return raw<std::int32_t>(); }
  double f64() { return raw<double>(); }
  bool flag() { return raw<std::uint8_t>() != 0; }
  std::uint32_t count() {
    const auto n = raw<std::uint32_t>();
    if (n > static_cast<std::size_t>(end_ - p_)) throw ProtocolError("truncated message");
    return n;
  }
  std::string str() {
    const std::uint32_t n = count();
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  std::vector<std::string> strings() {
    std::vector<std::string> v(count());
    for (auto& s : v) s = str();
    return v;
  }
  void done() const {
    if (p_ != end_) throw ProtocolError("trailing bytes in a message");
  }

 private:
  const char* p_;
  const char* end_;
};

}  // namespace

std::string encode(const StartRequest& m) { return Writer().strings(m.sumo_args).take(); }

StartRequest decode_start(const std::string& payload) {
  Reader r(payload);
  StartRequest m{r.strings()};
  r.done();
  return m;
}

std::string encode(const InsertRequest& m) {
  Writer w;
  w.strings(m.remove).raw(static_cast<std::uint32_t>(m.add.size()));
  for (const auto& p : m.add)
    w.str(p.id).str(p.type_id).strings(p.edges).i32(p.lane).f64(p.pos_m).f64(p.speed_mps)
        .f64(p.max_speed_mps).f64(p.length_m).flag(p.external);
  return w.take();
}

InsertRequest decode_insert(const std::string& payload) {
  Reader r(payload);
  InsertRequest m;
  m.remove = r.strings();
  m.add.resize(r.count());
  for (auto& p : m.add) {
    p.id = r.str();
    p.type_id = r.str();
    p.edges = r.strings();
    p.lane = r.i32();
    p.pos_m = r.f64();
    p.speed_mps = r.f64();
    p.max_speed_mps = r.f64();
    p.length_m = r.f64();
    p.external = r.flag();
  }
  r.done();
  return m;
}

std::string encode(const StepRequest& m) {
  return Writer().str(m.ego_id).flag(m.set_speed).f64(m.speed_mps).i32(m.change_lane)
      .f64(m.lane_change_duration_s).str(m.yield_id).f64(m.yield_time_gap_s)
      .f64(m.yield_space_gap_m).f64(m.yield_duration_s).f64(m.yield_max_decel_mps2).take();
}

StepRequest decode_step(const std::string& payload) {
  Reader r(payload);
  StepRequest m;
  m.ego_id = r.str();
  m.set_speed = r.flag();
  m.speed_mps = r.f64();
  m.change_lane = r.i32();
  m.lane_change_duration_s = r.f64();
  m.yield_id = r.str();
  m.yield_time_gap_s = r.f64();
  m.yield_space_gap_m = r.f64();
  m.yield_duration_s = r.f64();
  m.yield_max_decel_mps2 = r.f64();
  r.done();
  return m;
}

std::string encode(const Snapshot& m) {
  Writer w;
  w.f64(m.t_s).raw(static_cast<std::uint32_t>(m.vehicles.size()));
  for (const auto& v : m.vehicles)
    w.str(v.id).str(v.edge).i32(v.lane).f64(v.pos_m).f64(v.speed_mps).f64(v.accel_mps2).f64(v.length_m);
  w.raw(static_cast<std::uint32_t>(m.collisions.size()));
  for (const auto& c : m.collisions) w.str(c.collider).str(c.victim).str(c.type).str(c.lane_id).f64(c.pos_m);
  return w.take();
}

Snapshot decode_snapshot(const std::string& payload) {
  Reader r(payload);
  Snapshot m;
  m.t_s = r.f64();
  m.vehicles.resize(r.count());
  for (auto& v : m.vehicles) {
    v.id = r.str();
    v.edge = r.str();
    v.lane = r.i32();
    v.pos_m = r.f64();
    v.speed_mps = r.f64();
    v.accel_mps2 = r.f64();
    v.length_m = r.f64();
  }
  m.collisions.resize(r.count());
  for (auto& c : m.collisions) {
    c.collider = r.str();
    c.victim = r.str();
    c.type = r.str();
    c.lane_id = r.str();
    c.pos_m = r.f64();
  }
  r.done();
  return m;
}

std::string encode_hello() { return Writer().raw(kMagic).i32(kVersion).take(); }

std::int32_t decode_version_of_hello(const std::string& payload) {
  Reader r(payload);
  if (r.raw<std::uint32_t>() != kMagic) throw ProtocolError("not a SUMO worker (bad greeting)");
  const std::int32_t v = r.i32();
  r.done();
  return v;
}

std::string encode_steps(std::int32_t steps) { return Writer().i32(steps).take(); }
std::int32_t decode_steps(const std::string& payload) {
  Reader r(payload);
  const std::int32_t n = r.i32();
  r.done();
  return n;
}

std::string encode_text(const std::string& text) { return Writer().str(text).take(); }
std::string decode_text(const std::string& payload) {
  Reader r(payload);
  std::string s = r.str();
  r.done();
  return s;
}

bool write_frame(int fd, Type type, const std::string& payload) {
  std::string frame;
  const auto n = static_cast<std::uint32_t>(payload.size() + 1);
  frame.append(reinterpret_cast<const char*>(&n), sizeof n);
  frame.push_back(static_cast<char>(type));
  frame += payload;
  std::size_t off = 0;
  while (off < frame.size()) {
    const ssize_t w = ::send(fd, frame.data() + off, frame.size() - off, MSG_NOSIGNAL);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    off += static_cast<std::size_t>(w);
  }
  return true;
}

namespace {

/// Reads exactly n bytes before the deadline (none: wait for ever).
ReadStatus read_exactly(int fd, char* p, std::size_t n,
                        std::optional<std::chrono::steady_clock::time_point> deadline) {
  while (n > 0) {
    int wait_ms = -1;
    if (deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          *deadline - std::chrono::steady_clock::now()).count();
      if (left < 0) return ReadStatus::kTimeout;
      wait_ms = static_cast<int>(left) + 1;
    }
    pollfd pfd{fd, POLLIN, 0};
    const int pr = ::poll(&pfd, 1, wait_ms);
    if (pr < 0 && errno == EINTR) continue;
    if (pr < 0) return ReadStatus::kClosed;
    if (pr == 0) continue;  // the deadline check above ends the wait
    const ssize_t got = ::recv(fd, p, n, 0);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return ReadStatus::kClosed;
    p += got;
    n -= static_cast<std::size_t>(got);
  }
  return ReadStatus::kOk;
}

}  // namespace

ReadStatus read_frame(int fd, int timeout_ms, Frame& out) {
  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (timeout_ms >= 0) deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  std::uint32_t n = 0;
  ReadStatus st = read_exactly(fd, reinterpret_cast<char*>(&n), sizeof n, deadline);
  if (st != ReadStatus::kOk) return st;
  if (n == 0 || n > kMaxFrameBytes) throw ProtocolError("bad frame length " + std::to_string(n));
  std::string body(n, '\0');
  st = read_exactly(fd, body.data(), n, deadline);
  if (st != ReadStatus::kOk) return st;
  out.type = static_cast<Type>(static_cast<std::uint8_t>(body[0]));
  out.payload.assign(body, 1, std::string::npos);
  return ReadStatus::kOk;
}

}  // namespace merge::sumo::protocol
