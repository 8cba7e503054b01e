// rimuctl export --format kf-gins|csv IN.jsonl: the imu outputs of a run as the file a
// navigation tool reads (INTERFACES.md "rimuctl"; docs/consumers.md "Files for navigation
// tools").
//
// IN is what `rimud --replay` or `rimuctl watch --json` writes: JSON lines, of which only
// the `imu` messages are used. `kf-gins` is the IMU text file of KF-GINS and OB_GINS (i2Nav,
// Wuhan University; their README "Data format"): per output one line
//   time  dθx dθy dθz  dvx dvy dvz        (s; rad; m/s; forward-right-down axes)
// `csv` is a table with a header for pandas and spreadsheets. Numbers are written in the
// shortest form that reads back to the same double (std::to_chars), so the file holds
// exactly what the JSON lines held.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "daemon/exit_status.hpp"
#include "config/cli_app.hpp"
#include "tools/cli/number_option.hpp"
#include "tools/rimuctl/body_axes.hpp"
#include "tools/rimuctl/commands.hpp"
#include "tools/rimuctl/imu_record.hpp"

namespace rimu::ctl {
namespace {

constexpr const char* csv_header =
    "t,dth_x,dth_y,dth_z,dv_x,dv_y,dv_z,dth_var_x,dth_var_y,dth_var_z,dv_var_x,dv_var_y,dv_var_z,dt,rm,seq\n";
constexpr double gnss_week_s = 604800.0;
/// KF-GINS and OB_GINS take an increment's dt from the time difference only below this,
/// else 1 / imudatarate (their ImuFileLoader).
constexpr double tools_max_dt_s = 0.1;
constexpr int reported_lines = 10;  ///< malformed lines named one by one; the rest counted

struct ExportOptions {
  std::string in;
  std::string format;
  std::string frame = "flu";
  BodyAxes axes;  ///< parsed from `frame` once the command line has
  double time_offset = 0.0;
  std::optional<double> from, to;
  bool rm_only = false;
  bool frd = false;
  bool strict = false;
};

void append_number(std::string& out, double x) {
  if (x == 0.0) x = 0.0;  // −0 (a zero turned round) as 0
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  if (ec == std::errc()) out.append(buf, end);
}

void append_vector(std::string& out, const Eigen::Vector3d& v, char sep) {
  for (int i = 0; i < 3; ++i) {
    out += sep;
    append_number(out, v[i]);
  }
}

/// One line of the KF-GINS/OB_GINS IMU file: time, dθ, dv in forward-right-down axes.
void append_kf_gins(std::string& out, const ImuRecord& r, const ExportOptions& o) {
  append_number(out, r.t + o.time_offset);
  append_vector(out, o.axes.frd(r.dth), ' ');
  append_vector(out, o.axes.frd(r.dv), ' ');
  out += '\n';
}

/// One CSV row, in B or (with --frd) in forward-right-down axes; unknown variances and an
/// absent seq are empty cells.
void append_csv(std::string& out, const ImuRecord& r, const ExportOptions& o) {
  auto axes = [&](const Eigen::Vector3d& v) { return o.frd ? o.axes.frd(v) : v; };
  auto variance = [&](const std::optional<Eigen::Vector3d>& v) {
    if (!v) {
      out += ",,,";
      return;
    }
    append_vector(out, o.frd ? o.axes.frd_variance(*v) : *v, ',');
  };
  append_number(out, r.t + o.time_offset);
  append_vector(out, axes(r.dth), ',');
  append_vector(out, axes(r.dv), ',');
  variance(r.dth_var);
  variance(r.dv_var);
  out += ',';
  append_number(out, r.dt);
  out += r.rm ? ",1," : ",0,";
  if (r.seq) out += std::to_string(*r.seq);
  out += '\n';
}

/// The messages on stderr: malformed lines (named up to a limit, then counted), time going
/// back, and the notes on what the navigation tools will make of the file.
class Diagnostics {
 public:
  explicit Diagnostics(std::string in) : in_(std::move(in)) {}

  void malformed(std::size_t line, const std::string& why) {
    if (++malformed_ == 1) first_malformed_ = line;
    if (malformed_ <= reported_lines) std::fprintf(stderr, "rimuctl export: %s:%zu: %s; line skipped\n", in_.c_str(), line, why.c_str());
  }
  void fatal(std::size_t line, const std::string& why) const {
    std::fprintf(stderr, "rimuctl export: %s:%zu: %s (--strict: stopped; the output is incomplete)\n", in_.c_str(),
                 line, why.c_str());
  }
  void time_went_back(std::size_t line, double before, double now) {
    if (++backwards_ > 3) return;
    std::fprintf(stderr,
                 "rimuctl export: %s:%zu: warning: t goes back from %.6f to %.6f (the device restarted: event "
                 "stream_restarted); the navigation tools need rising times: export the parts apart\n",
                 in_.c_str(), line, before, now);
  }
  void finish() const {
    if (malformed_ > static_cast<std::size_t>(reported_lines))
      std::fprintf(stderr, "rimuctl export: %s: %zu malformed lines skipped in all (the first at line %zu)\n",
                   in_.c_str(), malformed_, first_malformed_);
    if (backwards_ > 3) std::fprintf(stderr, "rimuctl export: %s: t went back %zu times in all\n", in_.c_str(), backwards_);
  }

 private:
  std::string in_;
  std::size_t malformed_ = 0, first_malformed_ = 0, backwards_ = 0;
};

/// What the tools will make of outputs longer than their dt limit, or of times outside a
/// GNSS week (KF-GINS refuses an end time beyond 604800 s).
void kf_gins_notes(double max_dt, double t_min, double t_max) {
  if (max_dt >= tools_max_dt_s)
    std::fprintf(stderr,
                 "rimuctl export: note: outputs up to %.3f s long: KF-GINS and OB_GINS take an increment's dt from "
                 "successive times only below %.1f s, else 1/imudatarate; export a run of rm.mode \"continuous\" "
                 "(one output a sample) for them\n",
                 max_dt, tools_max_dt_s);
  if (t_min < 0.0 || t_max >= gnss_week_s)
    std::fprintf(stderr,
                 "rimuctl export: note: the times run from %.3f to %.3f s; KF-GINS wants GNSS seconds of week "
                 "(0 to 604800): choose --time-offset\n",
                 t_min, t_max);
}

int run_export(const ExportOptions& o) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (o.in != "-") {
    file.open(o.in);
    if (!file) {
      std::fprintf(stderr, "rimuctl export: cannot open %s: %s\n", o.in.c_str(), std::strerror(errno));
      return EX_NOINPUT;
    }
    in = &file;
  }
  const bool kf_gins = o.format == "kf-gins";
  Diagnostics diag(o.in == "-" ? "stdin" : o.in);
  std::string out;
  bool write_ok = true;
  auto flush = [&] {
    if (!out.empty()) write_ok = std::fwrite(out.data(), 1, out.size(), stdout) == out.size() && write_ok;
    out.clear();
  };

  std::size_t line_no = 0, imu_seen = 0, written = 0;
  std::optional<double> last_t;
  double max_dt = 0.0, t_min = INFINITY, t_max = -INFINITY;
  std::string line, why;
  while (std::getline(*in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    std::optional<ImuRecord> r;
    if (j.is_discarded() || !j.is_object()) {
      why = "not a JSON object (a line cut short, or not JSON lines?)";
    } else if (j.value("type", "") != "imu") {
      continue;  // status, event, imu_raw, …
    } else {
      r = parse_imu_record(j, why);
      if (r) ++imu_seen;
    }
    if (!r) {
      if (o.strict) {
        flush();
        diag.fatal(line_no, why);
        return EXIT_FAILURE;
      }
      diag.malformed(line_no, why);
      continue;
    }
    if ((o.from && r->t < *o.from) || (o.to && r->t > *o.to) || (o.rm_only && !r->rm)) continue;
    if (last_t && r->t <= *last_t) diag.time_went_back(line_no, *last_t, r->t);
    last_t = r->t;
    if (written == 0 && !kf_gins) out += csv_header;
    kf_gins ? append_kf_gins(out, *r, o) : append_csv(out, *r, o);
    ++written;
    max_dt = std::max(max_dt, r->dt);
    t_min = std::min(t_min, r->t + o.time_offset);
    t_max = std::max(t_max, r->t + o.time_offset);
    if (out.size() >= (1u << 16)) flush();
  }
  const bool read_error = in->bad();
  flush();
  write_ok = std::fflush(stdout) == 0 && write_ok;
  diag.finish();
  if (read_error) {
    std::fprintf(stderr, "rimuctl export: read error on %s\n", o.in.c_str());
    return EXIT_FAILURE;
  }
  if (!write_ok) {
    std::fprintf(stderr, "rimuctl export: write error on stdout\n");
    return EX_IOERR;
  }
  if (written == 0) {
    if (imu_seen == 0) {
      std::fprintf(stderr, "rimuctl export: %s has no imu messages (a file of rimud --replay or rimuctl watch --json?)\n",
                   o.in.c_str());
    } else {
      std::fprintf(stderr, "rimuctl export: none of the %zu imu outputs of %s is selected (--from/--to%s)\n",
                   imu_seen, o.in.c_str(), o.rm_only ? ", --rm-only" : "");
    }
    return EXIT_FAILURE;
  }
  if (kf_gins) kf_gins_notes(max_dt, t_min, t_max);
  return EX_OK;
}

CLI::Validator body_axes_check() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::string why;
        return parse_body_axes(text, why) ? std::string() : why;
      },
      "");
}

/// The rules between options that CLI11 cannot say; the frame parsed.
void check_options(ExportOptions& o) {
  std::string why;
  o.axes = *parse_body_axes(o.frame, why);  // the validator has accepted it
  if (o.from && o.to && *o.from > *o.to) {
    std::string from, to;
    append_number(from, *o.from);
    append_number(to, *o.to);
    throw CLI::ValidationError("--from/--to", "--from " + from + " is after --to " + to);
  }
  if (o.frd && o.format != "csv")
    throw CLI::ValidationError("--frd", "only with --format csv (kf-gins is always forward-right-down)");
}

}  // namespace

Command add_export(CLI::App& app) {
  auto* sub = app.add_subcommand("export", "the imu outputs of a run as a file for navigation tools (KF-GINS, OB_GINS, CSV)");
  sub->footer(
      "Reads the JSON lines of rimud --replay or rimuctl watch --json (IN; - for stdin), uses the imu\n"
      "messages and writes to stdout:\n"
      "  kf-gins  the IMU text file of KF-GINS and OB_GINS: per output one line\n"
      "           'time dthx dthy dthz dvx dvy dvz' (s, rad, m/s) in forward-right-down axes;\n"
      "           set imudatalen: 7 and imudatarate to the output rate.\n"
      "  csv      a header and one row per output: t,dth_x..z,dv_x..z,dth_var_x..z,dv_var_x..z\n"
      "           (rad^2, (m/s)^2; empty when unknown), then dt, rm (1/0), seq; in the body frame B\n"
      "           (--frd: forward-right-down).\n"
      "Frames: rimud publishes in B, the platform frame (z the rotation axis, x at magnet 0). How\n"
      "the platform sits on the vehicle is not in the messages: --frame says where B's x, y, z\n"
      "point. With the default flu (axis up, magnet 0 forward) FRD = (x, -y, -z).\n"
      "Time: the output's t (device time, the end of its interval) + --time-offset. --from/--to\n"
      "select by t (before the offset). rm:false (pass-through) outputs are included unless\n"
      "--rm-only: they carry the motion while the platform stands, and a file with holes\n"
      "misleads an integrator. Numbers are written in full (they read back to the same double).\n"
      "A malformed line is reported with its line number and skipped (--strict: exit 1).\n"
      "Exit: 0 ok; 1 nothing to export, a read error or --strict on a bad line; 64 bad command\n"
      "line; 66 IN not found; 74 write error.");
  auto o = std::make_shared<ExportOptions>();
  sub->add_option("IN", o->in, "JSON lines of rimud --replay or rimuctl watch --json; - for stdin")
      ->type_name("IN.jsonl")
      ->required()
      ->check(cli::non_empty());
  sub->add_option("--format", o->format, "kf-gins (the KF-GINS/OB_GINS IMU text file) or csv")
      ->type_name("FORMAT")
      ->required()
      ->check(CLI::IsMember({"kf-gins", "csv"}));
  sub->add_option("--frame", o->frame,
                  "where the body frame's x, y, z point on the vehicle: one letter each\n"
                  "of f/b, l/r, u/d (default flu: axis up, magnet 0 forward;\n"
                  "fdl: axis to the left; dlf: axis forward)")
      ->type_name("AXES")
      ->check(body_axes_check());
  cli::add_number(*sub, "--time-offset", o->time_offset, cli::NumberRange{},
                  "seconds added to t in the time column (KF-GINS: GNSS seconds of\n"
                  "week at device time 0)")
      ->type_name("S");
  cli::add_number(*sub, "--from", o->from, cli::NumberRange{}, "only the outputs with t >= T (device time)")->type_name("T");
  cli::add_number(*sub, "--to", o->to, cli::NumberRange{}, "only the outputs with t <= T (device time)")->type_name("T");
  sub->add_flag("--rm-only", o->rm_only, "skip the rm:false (pass-through) outputs");
  sub->add_flag("--frd", o->frd, "csv: write the vectors in forward-right-down axes (see --frame)");
  sub->add_flag("--strict", o->strict, "stop at the first malformed line (exit 1) instead of skipping it");
  sub->callback([o] { check_options(*o); });
  return {sub, [o] { return run_export(*o); }};
}

}  // namespace rimu::ctl
