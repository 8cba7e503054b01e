// libFuzzer target for the RM engine (core/rm): a byte-driven sequence of operations fed to
// RmEngine as the pipeline's core stage and `rimud --replay` feed it (push_sample,
// push_edge in device-time order, finish at the end).
//
// Input layout: three option bytes, then operations (at most max_ops, and at most
// max_samples samples an input). The engine costs ≈ 3 µs a sample under ASan, UBSan and
// coverage, its closures most of that: 600 samples keep an input near 1.5 ms (650 inputs a
// second; 3000 gave 218), and still hold 6 revolutions at ω = 10 rad/s and 100 Hz, enough to
// lock and calibrate (the seeds named *_fast do).
//   byte 0  bits 0-1 mode (increment, continuous, paper, increment), bits 2-3 points
//           (1, 2, 4, 4), bit 4 reed.index wide, bit 5 bias mean, bits 6-7 coupling
//           (joint, axis, none, joint)
//   byte 1  bits 0-2 magnets (4, 2, 8, 16, 3, 6, 12, 5; rounded up to a multiple of
//           points), bit 3 axial_calibration off, bit 4 magnet_calibration off, bit 5
//           ripple_phase off, bit 6 axial_zupt off, bit 7 saved installation constants
//           (from the next 4 bytes; given to the engine only when they validate)
//   byte 2  bits 0-1 sample rate (100, 50, 200, 400 Hz), bit 2 a smaller sample buffer
//           (200 Hz × 0.5 s, else 400 Hz × 1.5 s), bit 3 latitude and azimuth set, bit 4 debounce 0, bit 5
//           stop_s 0.2, bits 6-7 first sample time (1000, 0, -3, 9e9 s: 285 years, near the
//           end of device time's int64 ns range)
// Each operation is one byte: the low 4 bits the kind, the high 4 bits `p`; some read
// more bytes. A simulated platform (angle θ, rate ω, magnets equally spaced, a reed
// switch closed within ±w of each magnet) makes the samples and the edges, so the engine
// gets real revolutions to lock onto; the other operations break that stream:
//   0-5  run 4·(p+1) samples (edges where θ enters or leaves a closure)
//   6    platform rate ω = rates[p] (from rest, ramps, reversals, absurd rates)
//   7    one raw sample: a mask byte picks which of t, acc, gyr (and the status clip
//        bits) come from the following value bytes (NaN, ±Inf, ±DBL_MAX, ±FLT_MAX,
//        denormals, raw 8-byte doubles, …) instead of the platform
// (The harness keeps its time in seconds; a time enters as device time [ns] through
// from_seconds, saturated at ±292 years: a non-finite one cannot be a device time and is
// not pushed.)
//   8    an extra reed edge (p bit 0: closed) inside the next interval, p>>1 lost before
//   9    a gap: time (and θ) move gaps[p] without samples; p ≥ 8 loses the edges too
//   10   time jump: t += jumps[p] (backwards, forwards, beyond the device's range)
//   11   closure half-width w = widths[p] (magnet 0's is 1.8 w under reed.index wide)
//   12   vehicle motion: body rate and vibration amplitude from p
//   13   a reed edge at a value-byte time (non-finite, in the past, far ahead)
//   14   a sample repeating the previous time (dropped as out of order)
//   15   sample interval jitter: h = h0 · jitter[p]
//
// Invariants checked (a violation aborts, which libFuzzer reports as a crash):
//  - no crash, no sanitizer finding, no exception;
//  - the counters mirror the input: samples, edges, the dropped non-finite and
//    out-of-order samples and edges (the rules of InputConditioner and push_edge);
//  - outputs tile time: the first starts at the first accepted sample, each starts where
//    the previous ended (t − dt), dt ≥ 0, t never decreases and never lies beyond the
//    newest accepted sample; after finish() they end at the last accepted sample;
//  - every output carries the configured mode, a cp in -1..magnets-1 (-1 when rm is
//    false, and in continuous), a revolution count that never decreases;
//  - plausible input — every accepted sample within ±FLT_MAX (what the device's float32
//    data can hold) and times within ±4e9 s of the first input's (127 years, so that no two
//    differ beyond int64 ns; the first itself anywhere in the ±292 years) — gives
//    finite outputs (t, dt, acc, gyr, dv, dth with dv = acc·dt, dth = gyr·dt), finite
//    event times and a finite status (rates, biases, couplings, magnet angles);
//  - no heap allocation inside push_sample / push_edge (rm_engine.hpp: "No heap
//    allocation per sample"); an event may be delivered, the sink here allocates nothing;
//  - installation() after the run validates for the configured magnets (what the daemon
//    saves it must be able to load).
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>

#include "core/device_time.hpp"
#include "core/imu_sample.hpp"
#include "core/output.hpp"
#include "core/reed_edge.hpp"
#include "core/rm/installation.hpp"
#include "core/rm/rm_engine.hpp"
#include "core/rm/rm_options.hpp"
#include "core/rm/rm_status.hpp"

#if __has_include(<sanitizer/allocator_interface.h>)
#include <sanitizer/allocator_interface.h>
#else  // GCC's libasan has the hook (the `dev` build's rm_fuzz_seeds), not the header
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

// Heap allocations while the engine runs (counted only when `counting`), through the
// sanitizer allocator's hook (replacing operator new would clash with ASan's).
namespace {
bool counting = false;
std::uint64_t allocations = 0;
void on_malloc(const volatile void*, std::size_t) {
  if (counting) ++allocations;
}
void on_free(const volatile void*) {}
const int hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace

namespace {

using namespace rimu;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr std::size_t max_ops = 400;
constexpr std::size_t max_samples = 600;
constexpr double plausible_value = FLT_MAX;
constexpr double plausible_time = 4e9;

[[noreturn]] void fail(const char* what, double a = kNaN, double b = kNaN) {
  std::fprintf(stderr, "rm_fuzz invariant violated: %s [%.17g %.17g]\n", what, a, b);
  std::abort();
}

void check(bool ok, const char* what, double a = kNaN, double b = kNaN) {
  if (!ok) fail(what, a, b);
}

struct Reader {
  const std::uint8_t* p;
  std::size_t n, i = 0;
  bool more() const { return i < n; }
  std::uint8_t byte() { return i < n ? p[i++] : 0; }
  /// A value byte: small numbers, the edge cases of double, or a raw 8-byte double.
  double value() {
    const std::uint8_t v = byte();
    if (v < 0xE0) return (static_cast<int>(v) - 0x70) * 0.25;
    switch (v & 0x1F) {
      case 0: return kNaN;
      case 1: return -kNaN;
      case 2: return kInf;
      case 3: return -kInf;
      case 4: return DBL_MAX;
      case 5: return -DBL_MAX;
      case 6: return FLT_MAX;
      case 7: return -FLT_MAX;
      case 8: return 1e300;
      case 9: return -1e300;
      case 10: return 1e-300;
      case 11: return std::numeric_limits<double>::denorm_min();
      case 12: return -0.0;
      case 13: return 1e15;
      case 14: return -1e15;
      case 15: return 1e6;
      case 16: return -1e6;
      case 17: return 9.81;
      case 18: return 2e15;
      case 19: return 1e-9;
      case 20: return DBL_EPSILON;
      case 21: return 1e30;
      case 22: return -1e30;
      case 23: return 35.0;  // ±2000 °/s
      case 24: return -35.0;
      case 25: return 160.0;  // ±16 g
      case 26: return -160.0;
      case 27: return std::numbers::pi;
      case 28: return 1e10;
      case 29: return -1e10;
      case 30: return FLT_MIN;
      default: {
        double d;
        std::uint8_t raw[8];
        for (auto& b : raw) b = byte();
        std::memcpy(&d, raw, sizeof d);
        return d;
      }
    }
  }
};

bool plausible(double v, double bound) { return std::isfinite(v) && std::abs(v) <= bound; }
bool plausible(const Eigen::Vector3d& v) {
  return plausible(v.x(), plausible_value) && plausible(v.y(), plausible_value) && plausible(v.z(), plausible_value);
}
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }
bool finite(const Eigen::Vector2d& v) { return v.allFinite(); }
bool close(double a, double b, double tol) { return std::abs(a - b) <= tol * std::max({1.0, std::abs(a), std::abs(b)}); }

struct Checker final : RmSink {
  RmMode mode = RmMode::increment;
  int magnets = 4;
  bool plausible_input = true;  ///< every accepted sample and edge so far is plausible
  bool have_first = false;
  DeviceNs origin = 0;          ///< first accepted sample; the times below are seconds since it
  double last_t = 0.0;          ///< newest accepted sample
  double end = 0.0;             ///< where the previous output ended
  std::uint64_t outputs = 0;
  std::uint64_t last_rev = 0;
  std::uint64_t events = 0;

  bool trace = false;  ///< RM_FUZZ_VERBOSE=2: every output and event on stderr

  void on_output(const Output& o) override {
    ++outputs;
    if (trace)
      std::fprintf(stderr, "output t %lld ns dt %.17g rm %d cp %d rev %llu\n", static_cast<long long>(o.t_ns), o.dt,
                   o.rm, o.cp, static_cast<unsigned long long>(o.rev));
    const double t = seconds_between(origin, o.t_ns);
    check(have_first, "an output before any accepted sample");
    check(o.mode == mode, "output mode is not the configured one");
    check(o.cp >= -1 && o.cp < magnets, "output cp outside -1..magnets-1", o.cp);
    if (!o.rm || mode == RmMode::continuous) check(o.cp == -1, "cp set on an rm:false or continuous output", o.cp);
    check(o.rev >= last_rev, "revolution count decreased", static_cast<double>(o.rev), static_cast<double>(last_rev));
    last_rev = o.rev;
    if (plausible_input) {
      check(std::isfinite(t) && std::isfinite(o.dt), "non-finite output time", t, o.dt);
      check(finite(o.acc) && finite(o.gyr) && finite(o.dv) && finite(o.dth), "non-finite output value", t);
      const double scale_t = std::max(std::abs(t), 1.0);
      check(o.dt >= 0.0, "negative output interval", t, o.dt);
      check(t >= end - 1e-12 * scale_t, "output time went backwards", t, end);
      // t − dt carries the rounding of t (a few ulps) and of both ends to the ns on top
      const double ulp_t = std::nextafter(scale_t, kInf) - scale_t;
      check(std::abs(t - o.dt - end) <= 1e-9 * std::max(1.0, std::abs(end)) + 4.0 * ulp_t + 2e-9,
            "output does not start where the previous ended", t - o.dt, end);
      check(t <= last_t + 1e-9 * scale_t + 1e-9, "output beyond the newest accepted sample", t, last_t);
      if (o.dt > 0.0) {
        for (int i = 0; i < 3; ++i) {
          const double sv = std::max(std::abs(o.dv(i)), std::abs(o.acc(i) * o.dt)) + 1e-300;
          const double sg = std::max(std::abs(o.dth(i)), std::abs(o.gyr(i) * o.dt)) + 1e-300;
          check(std::abs(o.dv(i) - o.acc(i) * o.dt) <= 1e-9 * sv, "dv != acc * dt", o.dv(i), o.acc(i) * o.dt);
          check(std::abs(o.dth(i) - o.gyr(i) * o.dt) <= 1e-9 * sg, "dth != gyr * dt", o.dth(i), o.gyr(i) * o.dt);
        }
      }
    }
    end = t;
  }

  void on_event(const RmEvent& ev) override {
    ++events;
    if (trace) std::fprintf(stderr, "event t %.17g %s %s\n", ev.t, to_string(ev.kind), to_string(ev.cause));
    check(static_cast<unsigned>(ev.kind) <= static_cast<unsigned>(kLastRmEventKind), "event kind out of range");
    check(static_cast<unsigned>(ev.cause) <= static_cast<unsigned>(kLastRmCause), "event cause out of range");
    if (plausible_input) check(std::isfinite(ev.t), "non-finite event time", ev.t);
    check(ev.magnet >= -1 && ev.magnet < magnets, "event magnet out of range", ev.magnet);
  }
};

void check_status(const RmStatus& st, const Checker& c) {
  check(static_cast<unsigned>(st.state) <= static_cast<unsigned>(RmState::lost), "state out of range");
  check(st.counters.outputs == c.outputs, "counters.outputs differs from the outputs delivered",
        static_cast<double>(st.counters.outputs), static_cast<double>(c.outputs));
  check(st.magnet >= -1 && st.magnet < c.magnets, "status magnet out of range", st.magnet);
  check(st.direction >= -1 && st.direction <= 1, "status direction out of range", st.direction);
  if (!c.plausible_input) return;
  check(std::isfinite(st.period_s) && std::isfinite(st.rate_rad_s), "non-finite status rate/period", st.period_s,
        st.rate_rad_s);
  check(finite(st.acc_bias) && finite(st.gyr_bias) && finite(st.gyr_coupling) && finite(st.acc_coupling),
        "non-finite status bias or coupling");
  check(std::isfinite(st.axial_bias) && std::isfinite(st.axial_scale), "non-finite axial calibration", st.axial_bias,
        st.axial_scale);
  check(std::isfinite(st.last_cp_t) && std::isfinite(st.motion_ratio), "non-finite status time/ratio");
  for (int k = 0; k < c.magnets; ++k)
    check(std::isfinite(st.magnet_angles[static_cast<std::size_t>(k)]), "non-finite magnet angle", k);
}

struct Options {
  RmOptions o;
  double rate_hz = 100.0;
  double t0 = 1000.0;
  bool saved = false;
};

Options read_options(Reader& r) {
  Options x;
  RmOptions& o = x.o;
  const std::uint8_t b0 = r.byte(), b1 = r.byte(), b2 = r.byte();
  static constexpr RmMode modes[] = {RmMode::increment, RmMode::continuous, RmMode::paper, RmMode::increment};
  static constexpr int points[] = {1, 2, 4, 4};
  static constexpr CouplingMethod couplings[] = {CouplingMethod::joint, CouplingMethod::axis, CouplingMethod::none,
                                                 CouplingMethod::joint};
  o.mode = modes[b0 & 3];
  o.points = points[(b0 >> 2) & 3];
  o.index = (b0 & 0x10) ? IndexAcquisition::wide : IndexAcquisition::start;
  o.bias = (b0 & 0x20) ? BiasMethod::mean : BiasMethod::harmonic;
  o.coupling = couplings[b0 >> 6];
  static constexpr int magnets[] = {4, 2, 8, 16, 3, 6, 12, 5};
  int m = std::max(magnets[b1 & 7], o.points);
  m = (m + o.points - 1) / o.points * o.points;
  o.magnets = m;
  o.axial_calibration = !(b1 & 0x08);
  o.magnet_calibration = !(b1 & 0x10);
  o.ripple_phase = !(b1 & 0x20);
  o.axial_zupt = !(b1 & 0x40);
  x.saved = (b1 & 0x80) != 0;
  static constexpr double rates[] = {100.0, 50.0, 200.0, 400.0};
  x.rate_hz = rates[b2 & 3];
  // The sample buffer: 400 Hz × 1.5 s (616 samples), or 200 Hz × 0.5 s; the default 10 016
  // (1000 Hz × 10 s) would cost 1.5 ms an input in allocating alone.
  o.max_sample_rate_hz = (b2 & 0x04) ? 200.0 : 400.0;
  o.max_rev_period_s = (b2 & 0x04) ? 0.5 : 1.5;
  if (b2 & 0x08) {
    o.latitude_deg = 48.0;
    o.axis_azimuth_deg = 30.0;
  }
  if (b2 & 0x10) o.debounce_s = 0.0;
  if (b2 & 0x20) o.stop_s = 0.2;
  static constexpr double starts[] = {1000.0, 0.0, -3.0, 9e9};
  x.t0 = starts[b2 >> 6];
  // shorter calibration windows, so that inputs of a few hundred samples reach them
  o.axial_scale_revs = 2;
  o.coupling_lock_revs = 2;
  o.bias_revs = 2;
  o.standstill_revs = 1.0;
  if (const auto ok = o.validate(); !ok) {
    std::fprintf(stderr, "rm_fuzz: options invalid: %s\n", ok.error().text().c_str());
    std::abort();
  }
  return x;
}

InstallationCalibration read_saved(Reader& r, int magnets) {
  InstallationCalibration c;
  c.magnets = magnets;
  const std::uint8_t b = r.byte();
  const double spacing = kTwoPi / magnets;
  c.magnet_revs = b & 1 ? 1 + (b >> 4) : 0;
  for (int k = 1; k < magnets; ++k)
    c.magnet_angles[static_cast<std::size_t>(k)] = k * spacing + (static_cast<int>(r.byte()) - 128) / 512.0 * spacing;
  c.axial_scale_revs = b & 2 ? 1 + (b >> 4) : 0;
  c.axial_scale = (static_cast<int>(r.byte()) - 128) / 2600.0;  // ±4.9 %
  c.coupling_revs = b & 4 ? 1 + (b >> 4) : 0;
  c.gyr_coupling = {(static_cast<int>(r.byte()) - 128) / 1300.0, (static_cast<int>(r.byte()) - 128) / 1300.0};
  return c;
}

/// The simulated platform and vehicle, and the engine fed from them.
struct Run {
  RmEngine& eng;
  Checker& chk;
  const RmOptions& o;
  double h0, h, t;
  double theta = 0.0, omega = 0.0;
  double half_width = 3.0 * std::numbers::pi / 180.0;
  double body_rate = 0.0, vibration = 0.0;
  bool reed_closed = false;
  std::uint64_t rng = 0x9E3779B97F4A7C15ull;
  std::size_t samples = 0;
  // mirror of the engine's input rules (in its seconds since the first input, RmEngine's epoch)
  bool have_epoch = false;
  DeviceNs epoch = 0;
  bool have = false;
  double last_sample_t = 0.0;
  double last_edge_t = -kInf;
  std::uint64_t n_samples = 0, n_nonfinite = 0, n_out_of_order = 0, n_edges = 0, n_edges_out_of_order = 0;

  Run(RmEngine& e, Checker& c, const RmOptions& opt, double rate_hz, double t0)
      : eng(e), chk(c), o(opt), h0(1.0 / rate_hz), h(h0), t(t0) {}

  double noise() {  // xorshift, in [-1, 1)
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return static_cast<double>(rng >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }

  bool in_closure(double th) const {
    const double spacing = kTwoPi / o.magnets;
    double r = std::fmod(th, spacing);
    if (r < 0) r += spacing;
    // `reed.index wide`: magnet 0's closure is the wide one (1.8×)
    const double w0 = o.index == IndexAcquisition::wide ? 1.8 * half_width : half_width;
    const double k = std::floor(th / spacing + 0.5);
    const long long m = static_cast<long long>(std::fmod(k, o.magnets));
    const double w = (m == 0) ? w0 : half_width;
    return r <= w || spacing - r <= w;
  }

  /// The engine's time of a device time (its epoch the first pushed input's time).
  double engine_t(DeviceNs t_ns) {
    if (!have_epoch) {
      have_epoch = true;
      epoch = t_ns;
    }
    return seconds_between(epoch, t_ns);
  }

  ImuSample platform_sample(double ts) {
    ImuSample s;
    s.t_ns = from_seconds(ts).value_or(0);  // the harness's t is always finite
    const double c = std::cos(theta), sn = std::sin(theta);
    const Eigen::Vector3d f_body(0.3 + vibration * noise(), -0.2 + vibration * noise(), 9.81 + vibration * noise());
    const Eigen::Vector3d w_body(1e-5 + 0.1 * vibration * noise(), -2e-5 + 0.1 * vibration * noise(), body_rate);
    s.acc = Eigen::Vector3d(c * f_body.x() + sn * f_body.y(), -sn * f_body.x() + c * f_body.y(), f_body.z());
    s.acc.head<2>() += Eigen::Vector2d(0.02, -0.015);
    s.gyr = Eigen::Vector3d(c * w_body.x() + sn * w_body.y(), -sn * w_body.x() + c * w_body.y(), w_body.z());
    s.gyr.head<2>() += Eigen::Vector2d(0.003, -0.002) + 0.01 * omega * Eigen::Vector2d(1.0, -0.5);
    s.gyr.z() += 1.001 * omega + 0.002;
    s.gyr += 1e-4 * Eigen::Vector3d(noise(), noise(), noise());
    s.acc += 1e-3 * Eigen::Vector3d(noise(), noise(), noise());
    return s;
  }

  void push_sample(const ImuSample& s) {
    ++n_samples;
    const double ts = engine_t(s.t_ns);
    const bool fin = s.acc.allFinite() && s.gyr.allFinite();
    bool accepted = false;
    if (!fin) ++n_nonfinite;
    else if (have && !(ts > last_sample_t)) ++n_out_of_order;
    else accepted = true;
    if (accepted) {
      if (!plausible(ts, plausible_time) || !plausible(s.acc) || !plausible(s.gyr))
        chk.plausible_input = false;
      if (!chk.have_first) {
        chk.have_first = true;
        chk.origin = s.t_ns;
      }
      have = true;
      last_sample_t = ts;
      chk.last_t = seconds_between(chk.origin, s.t_ns);
    }
    counting = true;
    eng.push_sample(s);
    counting = false;
    after_push();
  }

  void push_edge(const ReedEdge& e) {
    ++n_edges;
    const double te = engine_t(e.t_ns);
    if (te < last_edge_t || (have && te < last_sample_t)) ++n_edges_out_of_order;
    else {
      last_edge_t = te;
      if (!plausible(te, plausible_time)) chk.plausible_input = false;
    }
    counting = true;
    eng.push_edge(e);
    counting = false;
    after_push();
  }

  void after_push() {
    check(allocations == 0, "heap allocation inside push_sample/push_edge", static_cast<double>(allocations));
    const RmCounters& c = eng.status().counters;
    check(c.samples == n_samples, "counters.samples", static_cast<double>(c.samples), static_cast<double>(n_samples));
    check(c.samples_nonfinite == n_nonfinite, "counters.samples_nonfinite", static_cast<double>(c.samples_nonfinite),
          static_cast<double>(n_nonfinite));
    check(c.samples_out_of_order == n_out_of_order, "counters.samples_out_of_order",
          static_cast<double>(c.samples_out_of_order), static_cast<double>(n_out_of_order));
    check(c.edges == n_edges, "counters.edges", static_cast<double>(c.edges), static_cast<double>(n_edges));
    check(c.edges_out_of_order == n_edges_out_of_order, "counters.edges_out_of_order",
          static_cast<double>(c.edges_out_of_order), static_cast<double>(n_edges_out_of_order));
    check_status(eng.status(), chk);
  }

  /// One step of the platform: edges where θ enters or leaves a closure, then the sample.
  void step(bool edges = true) {
    const double t1 = t + h;
    const double th1 = theta + omega * h;
    const bool closed1 = in_closure(th1);
    if (edges && closed1 != reed_closed) {
      ReedEdge e;
      e.t_ns = from_seconds(t + 0.5 * h).value_or(0);
      e.closed = closed1;
      push_edge(e);
    }
    reed_closed = closed1;
    theta = th1;
    t = t1;
    push_sample(platform_sample(t));
    ++samples;
  }

  void raw_sample(Reader& r) {
    const std::uint8_t mask = r.byte();
    t += h;
    theta += omega * h;
    ImuSample s = platform_sample(t);
    double ts = t;
    if (mask & 0x01) ts = r.value();
    if (mask & 0x02) s.acc.x() = r.value();
    if (mask & 0x04) s.acc.y() = r.value();
    if (mask & 0x08) s.acc.z() = r.value();
    if (mask & 0x10) s.gyr.x() = r.value();
    if (mask & 0x20) s.gyr.y() = r.value();
    if (mask & 0x40) s.gyr.z() = r.value();
    if (mask & 0x80) s.status = status_bits::gyr_clip_z | status_bits::clipping;
    ++samples;
    const std::optional<DeviceNs> t_ns = from_seconds(ts);
    if (!t_ns) return;  // no device time: the ingest cannot make such a sample
    s.t_ns = *t_ns;
    push_sample(s);
    t = ts;
  }

  void op(std::uint8_t b, Reader& r) {
    const int p = b >> 4;
    switch (b & 15) {
      case 0: case 1: case 2: case 3: case 4: case 5: {
        const int n = 4 * (p + 1);
        for (int i = 0; i < n && samples < max_samples; ++i) step();
        break;
      }
      case 6: {
        static constexpr double rates[] = {0.0, 2.6, -2.6, 1.0, 5.0, 0.3, 10.0, -1.0,
                                           0.05, 6.3, -6.3, 20.0, 60.0, 0.12, 1e4, -40.0};
        omega = rates[p];
        break;
      }
      case 7: raw_sample(r); break;
      case 8: {
        ReedEdge e;
        e.t_ns = from_seconds(t + h * (0.1 + 0.05 * (p >> 1))).value_or(0);
        e.closed = p & 1;
        e.lost_before = static_cast<std::uint32_t>(p >> 2);
        push_edge(e);
        break;
      }
      case 9: {
        static constexpr double gaps[] = {3.5, 10.0, 50.0, 200.0, 1000.0, 1e4, 1e5, 1e7};
        const double dt = h * gaps[p & 7];
        if (p < 8) {  // the reed switch still reports while the samples are missing
          const double th1 = theta + omega * dt;
          if (in_closure(th1) != reed_closed) {
            ReedEdge e;
            e.t_ns = from_seconds(t + 0.5 * dt).value_or(0);
            e.closed = !reed_closed;
            push_edge(e);
            reed_closed = !reed_closed;
          }
        }
        theta += omega * dt;
        t += dt;
        break;
      }
      case 10: {
        static constexpr double jumps[] = {-1e-9, -0.5, -1.0, -2.0, -1000.0, 1e-9, 1e-6, 100.0,
                                           1e6, 1e12, -1e12, 1e15, -1e15, 1e17, 1e300, 0.0};
        t += p < 4 ? jumps[p] * h : jumps[p];
        if (!std::isfinite(t)) t = 0.0;
        break;
      }
      case 11: {
        static constexpr double widths_deg[] = {3.0, 0.5, 1.0, 2.0, 5.0, 8.0, 12.0, 20.0,
                                                30.0, 44.0, 0.01, 3.0, 4.0, 6.0, 10.0, 90.0};
        half_width = widths_deg[p] * std::numbers::pi / 180.0;
        break;
      }
      case 12:
        body_rate = (p & 3) == 0 ? 0.0 : ((p & 3) - 2) * 0.2;
        vibration = (p >> 2) == 0 ? 0.0 : std::pow(10.0, (p >> 2) - 3);
        break;
      case 13: {
        const std::optional<DeviceNs> t_ns = from_seconds(r.value());
        if (!t_ns) break;  // no device time
        ReedEdge e;
        e.t_ns = *t_ns;
        e.closed = p & 1;
        e.lost_before = p >> 1;
        push_edge(e);
        break;
      }
      case 14: {
        ImuSample s = platform_sample(t);
        push_sample(s);
        break;
      }
      case 15: {
        static constexpr double jitter[] = {1.0, 0.5, 2.0, 0.9, 1.1, 1.01, 0.99, 2.9,
                                            3.1, 0.1, 10.0, 1e-6, 1.0, 1.5, 0.7, 1.3};
        h = h0 * jitter[p];
        break;
      }
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check(hooks_installed != 0, "the sanitizer's malloc hooks are not installed");
  Reader r{data, size};
  const Options opt = read_options(r);
  InstallationCalibration saved;
  bool use_saved = false;
  if (opt.saved) {
    saved = read_saved(r, opt.o.magnets);
    use_saved = saved.any() && saved.validate(opt.o.magnets).has_value();
  }
  Checker chk;
  RmEngine eng(opt.o, chk, use_saved ? &saved : nullptr);
  chk.mode = opt.o.mode;
  chk.magnets = opt.o.magnets;
  const char* verbose = std::getenv("RM_FUZZ_VERBOSE");
  chk.trace = verbose && std::strcmp(verbose, "2") == 0;
  Run run(eng, chk, eng.options(), opt.rate_hz, opt.t0);
  for (std::size_t n = 0; n < max_ops && r.more() && run.samples < max_samples; ++n) run.op(r.byte(), r);

  eng.finish();
  check_status(eng.status(), chk);
  if (chk.plausible_input && run.have)
    check(close(chk.end, chk.last_t, 1e-9), "after finish() the outputs do not end at the last sample", chk.end,
          chk.last_t);
  if (std::getenv("RM_FUZZ_VERBOSE")) {  // for writing seeds: how far an input gets
    const RmStatus& st = eng.status();
    std::fprintf(stderr, "rm_fuzz: %zu samples, state %s, rev %llu, %llu outputs, %llu events, control points %llu, "
                 "bias %d, axial scale %d, coupling %d, magnet revs %d, plausible %d\n",
                 run.samples, to_string(st.state), static_cast<unsigned long long>(st.rev),
                 static_cast<unsigned long long>(chk.outputs), static_cast<unsigned long long>(chk.events),
                 static_cast<unsigned long long>(st.counters.edges_ok), st.bias_valid, st.axial_scale_valid,
                 st.coupling_valid, st.magnet_revs, chk.plausible_input);
  }
  const InstallationCalibration inst = eng.installation();
  if (inst.any()) {
    if (const auto ok = inst.validate(opt.o.magnets); !ok) {
      std::fprintf(stderr, "rm_fuzz: installation(): %s\n", ok.error().text().c_str());
      if (chk.plausible_input) fail("installation() does not validate");
    }
  }
  return 0;
}
