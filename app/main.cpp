// The aerofit command: one verb per job (docs/case-format.md for `simulate`,
// docs/fit-case.md for `fit` and `replay`, docs/reconstruct.md for `reconstruct`,
// docs/validate.md for `validate`, docs/report.md for `report`, docs/linear-theory.md for
// `lintheory`, docs/disperse.md for `disperse`).
#include <glog/logging.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <tuple>

#include "app/disperse_command.hpp"
#include "app/fit_command.hpp"
#include "app/lintheory_command.hpp"
#include "app/reconstruct_command.hpp"
#include "app/replay_command.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#include "app/terminal_stream.hpp"
#include "app/validate_command.hpp"
#include "data/echo_value.hpp"
#include "data/text_file.hpp"
#include "estimation/toolkit/memory_estimate.hpp"

namespace {

/// A byte count as the --max-input-bytes option or AEROFIT_MAX_INPUT_BYTES give it: a
/// whole number from 1 up, nothing else.
std::optional<std::uintmax_t> ParseByteCount(const std::string& text) {
  std::uintmax_t n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || n == 0) return std::nullopt;
  return n;
}

/// Applies a byte limit given by environment variable `env` and by an option's
/// `option_text` (the option wins): false, with the error printed, when either is not a
/// byte count. An option given empty (`--max-input-bytes ''`) is one that is not a
/// byte count, not one left out; an empty variable is one not set.
template <typename Apply>
bool ApplyByteLimit(const char* env, const std::string& option_text, const CLI::Option* option,
                    Apply apply) {
  const char* env_text = std::getenv(env);
  const std::string name = option->get_name();
  for (const auto& [text, what, given] :
       {std::tuple<std::string, const char*, bool>{env_text ? env_text : "", env, false},
        {option_text, name.c_str(), option->count() > 0}}) {
    if (text.empty() && !given) continue;
    const std::optional<std::uintmax_t> n = ParseByteCount(text);
    if (!n) {
      std::cerr << "aerofit: error: " << what << ": '" << aerofit::data::EchoValue(text)
                << "' is not a byte count (a whole number from 1)\n";
      return false;
    }
    apply(*n);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // Everything printed reaches the terminal escaped (app/terminal_stream.hpp); the
  // streams get their own buffers back before these go.
  aerofit::app::TerminalSafeBuffer safe_out(std::cout.rdbuf()), safe_err(std::cerr.rdbuf());
  struct Restore {
    std::streambuf *out, *err;
    ~Restore() {
      std::cout.flush();
      std::cerr.flush();
      std::cout.rdbuf(out);
      std::cerr.rdbuf(err);
    }
  } restore{std::cout.rdbuf(&safe_out), std::cerr.rdbuf(&safe_err)};
  // Ceres logs through glog; aerofit reports solver outcomes itself (termination
  // reason, cost), so glog's own messages below FATAL are silenced.
  google::InitGoogleLogging("aerofit");
  FLAGS_minloglevel = google::FATAL;
  CLI::App app{"aerofit: 6-DOF flight dynamics and aerodynamic parameter estimation", "aerofit"};
  app.require_subcommand(1);
  // Every input file is read whole, up to this size (docs/decisions.md, "Bounded
  // input files"); given before or after the command's name.
  app.fallthrough();
  std::string max_input_bytes;
  CLI::Option* max_input_option =
      app.add_option("--max-input-bytes", max_input_bytes,
                     "largest input file read, in bytes (default 1073741824 = 1 GiB, or "
                     "AEROFIT_MAX_INPUT_BYTES)")
          ->type_name("N");
  // A fit or reconstruction whose estimated peak memory exceeds this is refused
  // before it runs (docs/decisions.md, "Memory estimate before a fit").
  std::string max_memory_bytes;
  CLI::Option* max_memory_option =
      app.add_option("--max-memory-bytes", max_memory_bytes,
                     "most memory a fit, reconstruction or disperse may take, in bytes "
                     "(default half of this machine's, or AEROFIT_MAX_MEMORY_BYTES)")
          ->type_name("N");
  aerofit::app::SimulateOptions simulate;
  CLI::App* simulate_cmd = aerofit::app::AddSimulateCommand(app, &simulate);
  aerofit::app::FitCommandOptions fit;
  CLI::App* fit_cmd = aerofit::app::AddFitCommand(app, &fit);
  aerofit::app::ReplayOptions replay;
  CLI::App* replay_cmd = aerofit::app::AddReplayCommand(app, &replay);
  aerofit::app::ReconstructCommandOptions reconstruct;
  CLI::App* reconstruct_cmd = aerofit::app::AddReconstructCommand(app, &reconstruct);
  aerofit::app::ReportOptions report;
  CLI::App* report_cmd = aerofit::app::AddReportCommand(app, &report);
  aerofit::app::ValidateOptions validate;
  CLI::App* validate_cmd = aerofit::app::AddValidateCommand(app, &validate);
  aerofit::app::LintheoryOptions lintheory;
  CLI::App* lintheory_cmd = aerofit::app::AddLintheoryCommand(app, &lintheory);
  aerofit::app::DisperseCommandOptions disperse;
  CLI::App* disperse_cmd = aerofit::app::AddDisperseCommand(app, &disperse);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    // A usage error is bad input: one line, like every other.
    std::cerr << "aerofit: error: " << e.what() << " (see aerofit --help)\n";
    return aerofit::app::kExitBadInput;
  }
  if (!ApplyByteLimit("AEROFIT_MAX_INPUT_BYTES", max_input_bytes, max_input_option,
                      [](std::uintmax_t n) { aerofit::data::SetInputSizeLimit(n); }) ||
      !ApplyByteLimit("AEROFIT_MAX_MEMORY_BYTES", max_memory_bytes, max_memory_option,
                      [](std::uintmax_t n) { aerofit::estimation::SetMemoryLimit(n); }))
    return aerofit::app::kExitBadInput;
  if (simulate_cmd->parsed()) return aerofit::app::RunSimulate(simulate, std::cout, std::cerr);
  if (fit_cmd->parsed()) return aerofit::app::RunFit(fit, std::cout, std::cerr);
  if (replay_cmd->parsed()) return aerofit::app::RunReplay(replay, std::cout, std::cerr);
  if (reconstruct_cmd->parsed())
    return aerofit::app::RunReconstruct(reconstruct, std::cout, std::cerr);
  if (report_cmd->parsed()) return aerofit::app::RunReport(report, std::cout, std::cerr);
  if (validate_cmd->parsed()) return aerofit::app::RunValidate(validate, std::cout, std::cerr);
  if (lintheory_cmd->parsed()) return aerofit::app::RunLintheory(lintheory, std::cout, std::cerr);
  if (disperse_cmd->parsed()) return aerofit::app::RunDisperse(disperse, std::cout, std::cerr);
  return aerofit::app::kExitBadInput;
}
