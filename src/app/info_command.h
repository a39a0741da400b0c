#pragma once
// `whitted info SCENE`: what a scene file loads to, without rendering.

#include <CLI/CLI.hpp>

#include <string>

namespace whitted {

struct InfoArgs {
  std::string scene;
  std::string camera;
  std::string json;
};

CLI::App* add_info_command(CLI::App& app, InfoArgs& args);
int run_info(const InfoArgs& args);

}  // namespace whitted
