#include "app/app.h"

#include "app/interrupt.h"

#include "app/diff_command.h"
#include "app/info_command.h"
#include "app/regress_command.h"
#include "app/stress_command.h"
#include "app/sweep_command.h"

#include "app/lab_commands.h"
#include "app/render_command.h"
#include "app/version.h"
#include "core/error.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

namespace whitted {

const char* version_string() {
  static const std::string v =
      std::string("whitted ") + WHITTED_VERSION + " (" + WHITTED_GIT_SHA + ")";
  return v.c_str();
}

namespace {

/// An error is one line on stderr (DESIGN.md 3), whatever a library put in it.
std::string one_line(const char* what) {
  std::string s(what);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ';';
  return s;
}

}  // namespace

int run_app(int argc, const char* const* argv) {
  CLI::App app{
      "whitted: a recursive (Whitted) ray tracer and a laboratory for acceleration structures"};
  app.set_version_flag("--version", version_string());
  app.require_subcommand(1);
  RenderArgs render_args;
  for (int i = 0; i < argc; ++i) render_args.command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App* render_cmd = add_render_command(app, render_args);
  CheckArgs check_args;
  CLI::App* check_cmd = add_check_command(app, check_args);
  BenchArgs bench_args;
  CLI::App* bench_cmd = add_bench_command(app, bench_args);
  InfoArgs info_args;
  CLI::App* info_cmd = add_info_command(app, info_args);
  DiffArgs diff_args;
  CLI::App* diff_cmd = add_diff_command(app, diff_args);
  RegressArgs regress_args;
  CLI::App* regress_cmd = add_regress_command(app, regress_args);
  StressArgs stress_args;
  CLI::App* stress_cmd = add_stress_command(app, stress_args);
  SweepArgs sweep_args;
  sweep_args.command_line = render_args.command_line;
  CLI::App* sweep_cmd = add_sweep_command(app, sweep_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "whitted: %s\n", e.what());
    std::fprintf(stderr, "Run 'whitted --help' for the commands and options.\n");
    return kExitBadInput;
  }

  const InterruptGuard interrupts;  // SIGINT/SIGTERM end every command promptly
  try {
    if (render_cmd->parsed()) return run_render(render_args);
    if (check_cmd->parsed()) return run_check(check_args);
    if (bench_cmd->parsed()) return run_bench(bench_args);
    if (info_cmd->parsed()) return run_info(info_args);
    if (diff_cmd->parsed()) return run_diff(diff_args);
    if (regress_cmd->parsed()) return run_regress(regress_args);
    if (stress_cmd->parsed()) return run_stress(stress_args);
    if (sweep_cmd->parsed()) return run_sweep(sweep_args);
  } catch (const InputError& e) {
    std::fprintf(stderr, "whitted: %s\n", one_line(e.what()).c_str());
    return kExitBadInput;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "whitted: %s\n", one_line(e.what()).c_str());
    return kExitInternal;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "whitted: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "whitted: internal error: %s\n", one_line(e.what()).c_str());
    return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace whitted
