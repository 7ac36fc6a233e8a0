// The ades command line: one file per subcommand under cli/. Errors are caught here and turned
// into messages and exit codes: 0 success, 1 a run failed (SUMO, rendering, output), 2 bad
// input (scenario file, usage, input data), 3 the run finished but one of the scenario's
// `expect` thresholds was not met.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "ades/harness/input_error.hpp"
#include "ades/pipeline/sign_model.hpp"
#include "ades/renderer/renderer.hpp"
#include "ades/sim/network_builder.hpp"
#include "ades/sim/scenario.hpp"
#include "ades/sim/sumo_session.hpp"
#include "cli/commands.hpp"

namespace {

// The message and exit code of an error thrown by a command.
int report(const std::exception_ptr& error) {
  using ades::cli::kExitBadInput;
  using ades::cli::kExitRunFailed;
  try {
    std::rethrow_exception(error);
  } catch (const ades::sim::ScenarioError& e) {
    std::cerr << e.what() << "\n";  // file:line:column: field: what was expected
    return kExitBadInput;
  } catch (const ades::harness::InputError& e) {
    std::cerr << "ades: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ades::pipeline::ModelFormatError& e) {
    std::cerr << "ades: model: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ades::sim::NetworkBuildError& e) {
    std::cerr << "ades: network: " << e.what() << "\n";
  } catch (const ades::sim::SumoError& e) {
    std::cerr << "ades: SUMO: " << e.what() << "\n";
  } catch (const ades::renderer::RenderError& e) {
    std::cerr << "ades: renderer: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "ades: " << e.what() << "\n";
  }
  return kExitRunFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ades: scenario-based testing of a thesis lane and traffic-sign pipeline (Kurtul 2010) on "
      "SUMO traffic rendered offscreen with OSMesa, scored against geometric ground truth."};
  app.footer("Each command's --help explains it; docs/cli.md documents them all.");
  app.require_subcommand(1);
  int exit_code = ades::cli::kExitOk;
  ades::cli::addRunCommand(app, exit_code);
  ades::cli::addRenderCommand(app, exit_code);
  ades::cli::addStripCommand(app, exit_code);
  ades::cli::addSignsCommand(app, exit_code);
  ades::cli::addDetectCommand(app, exit_code);
  ades::cli::addTrainCommand(app, exit_code);
  ades::cli::addBenchCommand(app, exit_code);
  ades::cli::addMethodsCommand(app, exit_code);
  ades::cli::addSampleCommand(app, exit_code);
  try {
    app.parse(argc, argv);  // runs the chosen command's callback
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : ades::cli::kExitBadInput;  // --help is not an error
  } catch (...) {
    return report(std::current_exception());
  }
  return exit_code;
}
