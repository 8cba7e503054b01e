// rimu-sim: a simulated rotating MTi-1 with reed switch and bridge (INTERFACES.md "rimu-sim").
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "config/json_reader.hpp"
#include "config/sim_config.hpp"
#include "core/sim/randomize.hpp"
#include "core/sim/simulator.hpp"
#include "daemon/exit_status.hpp"
#include "tools/rimu-sim/cli.hpp"
#include "tools/rimu-sim/live_run.hpp"
#include "tools/rimu-sim/stream_encoder.hpp"
#include "tools/rimu-sim/truth_writer.hpp"

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr && f != stdout) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File open_output(const std::string& path) {
  if (path == "-") return File(stdout);
  return File(std::fopen(path.c_str(), "wb"));
}

int run(const rimu::sim::CommandLine& cl) {
  using namespace rimu;
  // Config: the file over the defaults, then --randomize's draws, then each --set over the effective config (so a set
  // may index into a default list), then --seed.
  sim::SimOptions options;
  try {
    nlohmann::json doc = nlohmann::json::object();
    if (cl.config) {
      const std::optional<std::string> text = config::read_text_file(*cl.config);
      if (!text) {
        std::fprintf(stderr, "rimu-sim: cannot read config file %s\n", cl.config->c_str());
        return EX_NOINPUT;
      }
      doc = config::parse_json_with_comments(*text, *cl.config);
    }
    options = config::load_sim_options(doc);
    if (cl.randomize) {
      options = sim::randomize_imperfections(options, *cl.randomize);
      if (const auto ok = sim::validate(options); !ok) throw config::ConfigError(ok.error().pointer, ok.error().message);
    }
    if (!cl.sets.empty()) {
      nlohmann::json effective = config::sim_options_to_json(options);
      for (const std::string& s : cl.sets) {
        const Expected<void> set = config::apply_set(effective, s);
        if (set) continue;
        if (set.error().kind == ErrorKind::syntax) {  // not KEY=VALUE: the command line is wrong
          std::fprintf(stderr, "rimu-sim: %s\n(see rimu-sim --help)\n", set.error().text().c_str());
          return EX_USAGE;
        }
        throw config::ConfigError(set.error());  // a key the config does not hold so
      }
      options = config::load_sim_options(effective);
    }
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "rimu-sim: %s\n", e.what());
    return EX_CONFIG;
  }
  if (cl.seed) options.seed = *cl.seed;
  const nlohmann::json effective = config::sim_options_to_json(options);

  if (cl.print_config) {
    std::printf("%s\n", effective.dump(2).c_str());
    return EX_OK;
  }

  if (cl.live()) return sim::run_live(cl, options, effective);

  File out = open_output(*cl.out);
  if (!out) {
    std::fprintf(stderr, "rimu-sim: cannot create %s\n", cl.out->c_str());
    return EX_CANTCREAT;
  }
  File truth_file;
  if (cl.truth) {
    truth_file = open_output(*cl.truth);
    if (!truth_file) {
      std::fprintf(stderr, "rimu-sim: cannot create %s\n", cl.truth->c_str());
      return EX_CANTCREAT;
    }
  }

  sim::Simulator simulator(options);
  sim::StreamEncoder encoder(options.output, options.sensor.rate_hz);
  std::unique_ptr<sim::TruthWriter> truth;
  if (truth_file) truth = std::make_unique<sim::TruthWriter>(truth_file.get(), simulator, effective);

  std::vector<std::uint8_t> bytes;
  bytes.reserve(1u << 17);
  bool ok = true;
  auto drain = [&](bool force) {
    if (bytes.size() >= (1u << 16) || (force && !bytes.empty())) {
      ok = ok && std::fwrite(bytes.data(), 1, bytes.size(), out.get()) == bytes.size();
      bytes.clear();
    }
  };
  sim::SimStep step;
  while (ok && simulator.next(step)) {
    encoder.append(step, bytes);
    if (truth) ok = truth->write(step);
    drain(false);
  }
  encoder.finish(bytes);
  drain(true);
  ok = ok && std::fflush(out.get()) == 0;
  if (truth) ok = truth->flush() && ok;
  if (!ok) {
    std::fprintf(stderr, "rimu-sim: write error\n");
    return EX_IOERR;
  }
  return EX_OK;
}

}  // namespace

int main(int argc, char** argv) {
  int exit_status = EX_OK;
  const std::optional<rimu::sim::CommandLine> cl = rimu::sim::parse_command_line(argc, argv, exit_status);
  if (!cl) return exit_status;
  return run(*cl);
}
