#include "merge/sumo/world.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "child_process.hpp"
#include "merge/sumo/position_map.hpp"
#include "merge/sumo/routes.hpp"

namespace merge::sumo {

namespace fs = std::filesystem;
using protocol::Type;

bool built_with_sumo() {
#if defined(MERGE_STUDIO_WITH_SUMO) && MERGE_STUDIO_WITH_SUMO
  return true;
#else
  return false;
#endif
}

namespace {

constexpr const char* kEgoId = "ego";
constexpr const char* kWorkerName = "merge-studio-sumo-worker";
/// The follower that opens a gap is looked for this far behind the ego [m].
constexpr double kYieldSearchM = 100.0;
/// openGap is renewed every step; each request lasts this long [s].
constexpr double kYieldDurationS = 1.0;

// The worker: $MERGE_STUDIO_SUMO_WORKER, else next to the running program (the build tree), else
// where an install puts it beside the program's bin/ (<prefix>/libexec/merge-studio), else the
// build tree's.
std::vector<std::string> default_worker_command() {
  if (const char* env = std::getenv("MERGE_STUDIO_SUMO_WORKER"); env && *env) return {env};
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> places;
  if (!ec) places.push_back(self.parent_path() / kWorkerName);
#ifdef MERGE_SUMO_WORKER_FROM_BIN
  if (!ec) places.push_back(self.parent_path() / MERGE_SUMO_WORKER_FROM_BIN / kWorkerName);
#endif
#ifdef MERGE_SUMO_WORKER_BUILD_PATH
  places.emplace_back(MERGE_SUMO_WORKER_BUILD_PATH);
#endif
  for (const fs::path& p : places)
    if (fs::exists(p, ec)) return {p.lexically_normal().string()};
  if (!built_with_sumo())
    throw WorldError("built without SUMO: install the Debian packages sumo and sumo-tools "
                     "(scripts/setup.sh) and configure the build again");
  std::string looked;
  for (const fs::path& p : places) looked += (looked.empty() ? "" : ", ") + p.lexically_normal().string();
  throw WorldError(std::string("the SUMO worker ") + kWorkerName + " was not found (looked at " +
                   looked + "); set MERGE_STUDIO_SUMO_WORKER to its path");
}

fs::path make_temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "merge-sumo-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw WorldError("cannot create a temporary folder for SUMO's log");
  return tmpl;
}

bool is_flow_vehicle(const std::string& id) { return id.rfind("flow", 0) == 0; }

/// [m] the bumper gap a vehicle at v_rear_mps needs behind one at v_front_mps (Episode).
double safe_gap_m(const Episode& e, double v_rear_mps, double v_front_mps) {
  const double braking = std::max(0.0, v_rear_mps * v_rear_mps - v_front_mps * v_front_mps);
  return e.clear_gap_m + e.clear_gap_s * v_rear_mps + braking / (2.0 * e.clear_decel_mps2);
}

/// How much room the placed vehicles are given: the safe gap times `scale`, on their own lane
/// and, with `beside`, on the main lanes next to it too.
struct Clearance {
  double scale = 1.0;
  bool beside = false;
};

/// Flow vehicles closer to p than the clearance.
std::vector<std::string> in_the_way(const Episode& e, const WorldState& w, const Placement& p,
                                    Clearance c) {
  const double scale = c.scale;
  std::vector<std::string> out;
  for (const auto& v : w.vehicles) {
    const bool beside = c.beside && v.lane >= 1 && std::abs(v.lane - p.lane) == 1;
    const bool near_lane = v.lane == p.lane || beside;
    if (!is_flow_vehicle(v.id) || !near_lane) continue;
    const bool apart = v.l_m > p.l_m
                           ? v.l_m - v.length_m - p.l_m >= scale * safe_gap_m(e, p.v_mps, v.v_mps)
                           : p.l_m - p.length_m - v.l_m >= scale * safe_gap_m(e, v.v_mps, p.v_mps);
    if (!apart) out.push_back(v.id);
  }
  return out;
}

}  // namespace

WorldState map_snapshot(const Network& n, const protocol::Snapshot& s, const std::string& ego_id,
                        double t0_s) {
  WorldState w;
  w.t_s = s.t_s - t0_s;
  for (const auto& r : s.vehicles) {
    const auto pos = to_road(n, LanePosition{r.edge, r.lane, r.pos_m});
    if (!pos) continue;  // not on the road's lanes (cannot happen without internal lanes)
    VehicleState v{r.id, pos->lane, pos->l_m, r.speed_mps, r.accel_mps2, r.length_m};
    if (r.id == ego_id) {
      w.ego_present = true;
      w.ego = std::move(v);
    } else {
      w.vehicles.push_back(std::move(v));
    }
  }
  for (const auto& c : s.collisions) {
    const auto pos = to_road(n, c.lane_id, c.pos_m);
    w.collisions.push_back({c.collider, c.victim, c.type, pos ? pos->lane : -1, pos ? pos->l_m : c.pos_m});
  }
  return w;
}

struct World::Impl {
  WorldOptions options;
  fs::path dir;
  pid_t pid = -1;
  int fd = -1;
  std::string last_failure;
  std::optional<Episode> episode;
  double t0_s = 0;
  WorldState last;

  fs::path log() const { return dir / "sumo.log"; }
  void start_worker();
  void stop_worker();
  [[noreturn]] void fail(const std::string& what);
  protocol::Snapshot request(Type type, const std::string& payload, double timeout_s, const char* what);
  protocol::Frame receive(double timeout_s, const char* what);
  protocol::StepRequest step_request(const EgoCommand& c) const;
  bool hit_lane_end(const WorldState& before, const WorldState& after, const EgoCommand& c) const;
};

void World::Impl::fail(const std::string& what) {
  const std::string tail = detail::file_tail(log(), 1500);
  last_failure = what + (tail.empty() ? std::string() : "; the end of SUMO's log:\n" + tail);
  if (pid > 0) detail::kill_and_reap(pid);  // a worker that failed is not asked to close
  pid = -1;
  stop_worker();
  throw WorldError(last_failure);
}

void World::Impl::start_worker() {
  const std::vector<std::string> cmd =
      options.worker_command.empty() ? default_worker_command() : options.worker_command;
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw WorldError("cannot create the SUMO worker's socket");
  detail::SpawnSpec spec{cmd, {"SUMO_HOME=" + sumo_home()}, log(), sv[1]};
  try {
    pid = detail::spawn(spec);
  } catch (const std::exception& e) {
    ::close(sv[0]);
    ::close(sv[1]);
    throw WorldError(std::string("SUMO worker: ") + e.what());
  }
  ::close(sv[1]);
  fd = sv[0];
  const protocol::Frame hello = receive(options.start_timeout_s, "the greeting");
  std::int32_t version = -1;
  try {
    if (hello.type == Type::kHello) version = protocol::decode_version_of_hello(hello.payload);
  } catch (const protocol::ProtocolError&) {
  }
  if (version != protocol::kVersion)
    fail(cmd.front() + " is not a SUMO worker of this version (protocol " +
         std::to_string(version) + ", expected " + std::to_string(protocol::kVersion) + ")");
}

void World::Impl::stop_worker() {
  if (pid > 0) {
    if (fd >= 0) protocol::write_frame(fd, Type::kClose, "");
    if (!detail::wait_for_exit(pid, 1.0)) detail::kill_and_reap(pid);
  }
  if (fd >= 0) ::close(fd);
  pid = -1;
  fd = -1;
}

protocol::Frame World::Impl::receive(double timeout_s, const char* what) {
  protocol::Frame f;
  protocol::ReadStatus st = protocol::ReadStatus::kClosed;
  try {
    st = protocol::read_frame(fd, static_cast<int>(std::ceil(timeout_s * 1000.0)), f);
  } catch (const protocol::ProtocolError& e) {
    fail(std::string("SUMO worker: a malformed answer to ") + what + ": " + e.what());
  }
  if (st == protocol::ReadStatus::kTimeout) {
    detail::kill_and_reap(pid);
    pid = -1;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g s", timeout_s);
    fail(std::string("SUMO worker: no answer to ") + what + " within " + buf + "; it was stopped");
  }
  if (st == protocol::ReadStatus::kClosed) {
    auto ended = detail::wait_for_exit(pid, 2.0);
    if (!ended) ended = detail::kill_and_reap(pid);
    pid = -1;
    fail(std::string("SUMO worker ended during ") + what + " (" + ended->describe() + ")");
  }
  return f;
}

protocol::Snapshot World::Impl::request(Type type, const std::string& payload, double timeout_s,
                                        const char* what) {
  if (pid < 0)
    throw WorldError("the SUMO worker is not running" +
                     (last_failure.empty() ? std::string() : " (it failed: " + last_failure + ")"));
  if (!protocol::write_frame(fd, type, payload)) receive(timeout_s, what);  // reports why it is gone
  const protocol::Frame f = receive(timeout_s, what);
  if (f.type != Type::kSnapshot && f.type != Type::kError)
    fail(std::string("SUMO worker: unexpected answer to ") + what);
  try {
    if (f.type == Type::kSnapshot) return protocol::decode_snapshot(f.payload);
    // An Error: the worker goes on; SUMO's own message is in its log.
    const std::string tail = detail::file_tail(log(), 800);
    throw WorldError(std::string("SUMO refused ") + what + ": " + protocol::decode_text(f.payload) +
                     (tail.empty() ? std::string() : "; the end of SUMO's log:\n" + tail));
  } catch (const protocol::ProtocolError& e) {
    fail(std::string("SUMO worker: a malformed answer to ") + what + ": " + e.what());
  }
}

World::World(WorldOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->dir = make_temp_dir();
  try {
    impl_->start_worker();
  } catch (...) {
    std::error_code ec;
    fs::remove_all(impl_->dir, ec);
    throw;
  }
}

World::~World() {
  impl_->stop_worker();
  std::error_code ec;
  fs::remove_all(impl_->dir, ec);
}

pid_t World::worker_pid() const { return impl_->pid; }
fs::path World::log_file() const { return impl_->log(); }

}  // namespace merge::sumo

namespace merge::sumo {

namespace {

protocol::Placement sumo_placement(const Network& n, const Placement& p, const char* type,
                                   double max_speed_mps, bool external) {
  const LanePosition at = to_sumo(n, {p.lane, p.l_m});
  protocol::Placement q;
  q.id = p.id;
  q.type_id = type;
  q.edges = n.route_from(p.lane, p.l_m);
  q.lane = at.lane;
  q.pos_m = at.pos_m;
  q.speed_mps = p.v_mps;
  q.max_speed_mps = max_speed_mps;
  q.length_m = p.length_m;
  q.external = external;
  return q;
}

/// Placing the listed vehicles and the ego: flow vehicles in their way go first.
protocol::InsertRequest placements(const Episode& e, const WorldState& warm, Clearance c) {
  protocol::InsertRequest r;
  auto place = [&](const Placement& p, const char* type, double max_speed, bool external) {
    for (auto& id : in_the_way(e, warm, p, c))
      if (std::find(r.remove.begin(), r.remove.end(), id) == r.remove.end()) r.remove.push_back(id);
    r.add.push_back(sumo_placement(e.network, p, type, max_speed, external));
  };
  // A listed vehicle keeps its initial speed as its desired speed (a stopped one stays stopped).
  for (const auto& v : e.vehicles) place(v, kListedType, std::max(v.v_mps, 0.01), false);
  const bool external = e.driver == EgoDriver::kExternal;
  place(e.ego, external ? kEgoExternalType : kEgoSumoType, 0.0, external);
  return r;
}

}  // namespace

WorldState World::load(const Episode& e) {
  Impl& m = *impl_;
  if (m.pid < 0) m.start_worker();
  m.episode.reset();
  const double t = m.options.load_timeout_s;
  protocol::Snapshot s;
  // SUMO's insertion check may want more room than the safe gap on the vehicle's lane (a vehicle
  // beside it, on the next lane, can block it too): the episode is started again with the main
  // lanes next to the placed vehicles cleared as well, then with the gaps doubled.
  const Clearance tries[] = {{1.0, false}, {1.0, true}, {2.0, true}};
  for (const Clearance& clearance : tries) {
    s = m.request(Type::kStart, protocol::encode(protocol::StartRequest{sumo_arguments(e)}), t, "start");
    if (e.warmup_steps > 0) s = m.request(Type::kAdvance, protocol::encode_steps(e.warmup_steps), t, "the warm-up");
    const WorldState warm = map_snapshot(e.network, s, kEgoId, 0.0);
    protocol::InsertRequest ins;
    try {
      ins = placements(e, warm, clearance);
    } catch (const std::out_of_range& err) {
      throw WorldError(std::string("cannot place a vehicle on the SUMO road: ") + err.what());
    }
    try {
      s = m.request(Type::kInsert, protocol::encode(ins), t, "placing the vehicles");
      break;
    } catch (const WorldError& err) {
      const bool no_room = std::string(err.what()).find("could not be inserted") != std::string::npos;
      if (!no_room || &clearance == &tries[2] || m.pid < 0) throw;
    }
  }
  m.episode = e;
  m.t0_s = s.t_s;
  m.last = map_snapshot(e.network, s, kEgoId, m.t0_s);
  return m.last;
}

protocol::StepRequest World::Impl::step_request(const EgoCommand& c) const {
  protocol::StepRequest r;
  const Episode& e = *episode;
  if (!last.ego_present) return r;
  r.ego_id = kEgoId;
  if (e.driver == EgoDriver::kExternal) {
    r.set_speed = true;
    r.speed_mps = std::max(0.0, c.speed_mps);
    // Only from the acceleration lane (merge edges: SUMO lane 1 is the target lane).
    if (c.change_to_target_lane && last.ego.lane == 0 && last.ego.l_m >= e.network.geometry.merge_start_m) {
      r.change_lane = 1;
      r.lane_change_duration_s = e.step_s;
    }
  }
  const bool beside = last.ego.lane == 0 && last.ego.l_m >= e.network.geometry.merge_start_m;
  if (e.cooperation.enabled && beside) {
    const VehicleState* follower = nullptr;
    for (const auto& v : last.vehicles)
      if (v.lane == 1 && v.l_m <= last.ego.l_m && v.l_m >= last.ego.l_m - kYieldSearchM &&
          (!follower || v.l_m > follower->l_m))
        follower = &v;
    if (follower) {
      r.yield_id = follower->id;
      r.yield_time_gap_s = e.cooperation.time_gap_s;
      r.yield_space_gap_m = e.cooperation.space_gap_m;
      r.yield_duration_s = kYieldDurationS;
      r.yield_max_decel_mps2 = e.cooperation.max_decel_mps2;
    }
  }
  return r;
}

bool World::Impl::hit_lane_end(const WorldState& before, const WorldState& after,
                               const EgoCommand& c) const {
  if (!before.ego_present || !after.ego_present || after.ego.lane != 0) return false;
  const Episode& e = *episode;
  const double end_m = e.network.geometry.lane_end_m;
  if (e.driver == EgoDriver::kExternal) {
    // Ballistic update: the commanded motion, had there been no wall.
    const double free_l = before.ego.l_m + 0.5 * (before.ego.v_mps + std::max(0.0, c.speed_mps)) * e.step_s;
    return free_l > end_m + 1e-9 && after.ego.l_m < free_l - 1e-6;
  }
  return after.ego.l_m >= end_m - 1.0 && after.ego.v_mps < 0.1 && before.ego.v_mps >= after.ego.v_mps;
}

WorldState World::step(const EgoCommand& c) {
  Impl& m = *impl_;
  if (!m.episode) throw WorldError("no episode: call load() first" +
                                   (m.last_failure.empty() ? std::string() : " (the last one failed: " + m.last_failure + ")"));
  const protocol::StepRequest r = m.step_request(c);
  const protocol::Snapshot s = m.request(Type::kStep, protocol::encode(r), m.options.step_timeout_s, "a step");
  WorldState next = map_snapshot(m.episode->network, s, kEgoId, m.t0_s);
  next.ego_stopped_at_lane_end = m.hit_lane_end(m.last, next, c);
  m.last = next;
  return next;
}

}  // namespace merge::sumo
