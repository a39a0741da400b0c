#include "app/diff_command.h"

#include "app/stats_json.h"
#include "core/error.h"
#include "core/input_file.h"
#include "image/heatmap.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

namespace whitted {

CLI::App* add_diff_command(CLI::App& app, DiffArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "diff", "Compare two images like idiff (exit 0 pass, 1 warn, 2 fail, 3 size, 4 file)");
  cmd->add_option("a", a.a, "Reference image (idiff's image1)")->required();
  cmd->add_option("b", a.b, "Image to compare (image2)")->required();
  DiffThresholds& t = a.thresholds;
  cmd->add_option("--fail", t.fail, "Failure absolute difference threshold")->capture_default_str();
  cmd->add_option("--failrelative", t.fail_relative, "Failure relative threshold")
      ->capture_default_str();
  cmd->add_option("--failpercent", t.fail_percent, "Allow this percentage of failures")
      ->capture_default_str();
  cmd->add_option("--hardfail", t.hard_fail, "Fail if any one pixel exceeds this error");
  cmd->add_option("--allowfailures", t.allow_failures,
                  "OK for this number of pixels to fail by any amount")
      ->capture_default_str();
  cmd->add_option("--warn", t.warn, "Warning absolute difference threshold")->capture_default_str();
  cmd->add_option("--warnrelative", t.warn_relative, "Warning relative threshold")
      ->capture_default_str();
  cmd->add_option("--warnpercent", t.warn_percent, "Allow this percentage of warnings")
      ->capture_default_str();
  cmd->add_option("--hardwarn", t.hard_warn, "Warn if any one pixel exceeds this error");
  cmd->add_option("-o", a.diff_out, "Write the difference image A - B (.exr or .png)");
  cmd->add_flag("--od", a.diff_only_on_fail, "Write the difference image only when it fails");
  cmd->add_flag("--abs", a.absolute, "Difference image of |A - B|");
  cmd->add_option("--scale", a.scale, "Scale the difference image by this factor")
      ->capture_default_str();
  cmd->add_option("--heatmap", a.heatmap, "Write the FLIP error map as a false-colour PNG");
  cmd->add_option("--json", a.json, "Also write every number as JSON");
  cmd->add_flag("-q,--quiet", a.quiet, "Print only the verdict");
  return cmd;
}

namespace {

nlohmann::json to_json(const DiffArgs& a, const DiffReport& r) {
  nlohmann::json j;
  j["a"] = a.a;
  j["b"] = a.b;
  j["status"] = status_word(r.status);
  j["exit_code"] = static_cast<int>(r.status);
  if (r.status == DiffStatus::kSizeMismatch) {
    j["message"] = r.message;
    return j;
  }
  j["width"] = r.width;
  j["height"] = r.height;
  j["channels"] = r.channels;
  j["mean_error"] = r.mean_error;
  j["rms_error"] = r.rms_error;
  j["psnr"] = std::isfinite(r.psnr) ? nlohmann::json(r.psnr) : nlohmann::json(nullptr);
  j["max_error"] = r.max_error;
  j["max_error_at"] = {r.max_x, r.max_y, r.max_c};
  j["nwarn"] = r.nwarn;
  j["nfail"] = r.nfail;
  j["nfail_by_channel"] = r.nfail_by_channel;
  j["rel_mse"] = r.rel_mse;
  j["flip"] = {{"mean", r.flip.mean},
               {"weighted_median", r.flip.weighted_median},
               {"weighted_quartile_1", r.flip.weighted_q1},
               {"weighted_quartile_3", r.flip.weighted_q3},
               {"min", r.flip.min},
               {"max", r.flip.max}};
  const DiffThresholds& t = a.thresholds;
  j["thresholds"] = {{"fail", t.fail},
                     {"failpercent", t.fail_percent},
                     {"allowfailures", t.allow_failures},
                     {"warn", t.warn},
                     {"warnpercent", t.warn_percent}};
  return j;
}

}  // namespace

int run_diff(const DiffArgs& a) {
  std::printf("Comparing \"%s\" and \"%s\"\n", a.a.c_str(), a.b.c_str());
  ImageData ia, ib;
  try {
    ia = read_image(a.a);
    ib = read_image(a.b);
    // An output naming an input would destroy what is being compared.
    for (const auto& [option, out] : {std::pair<const char*, const std::string&>{"-o", a.diff_out},
                                      {"--heatmap", a.heatmap},
                                      {"--json", a.json}})
      for (const std::string& in : {a.a, a.b})
        if (!out.empty() && same_file(out, in))
          throw InputError(std::string(option) + " " + out + ": is an input of this diff ('" + in +
                           "'); choose another output (nothing was written)");
  } catch (const InputError& e) {
    std::fprintf(stderr, "whitted: %s\n", e.what());
    return static_cast<int>(DiffStatus::kFileError);
  }
  const DiffReport r = diff_images(ia, ib, a.thresholds);
  const std::string report = format_report(r, a.thresholds, ia.channel_names);
  if (a.quiet)
    std::printf("%s\n", status_word(r.status));
  else
    std::fputs(report.c_str(), stdout);
  std::fflush(stdout);
  // An output that cannot be written is a file problem (4), whatever the verdict:
  // a failing comparison must not look like a mere warning (1).
  try {
    if (r.status != DiffStatus::kSizeMismatch) {
      if (!a.diff_out.empty() && (!a.diff_only_on_fail || r.status == DiffStatus::kFail))
        write_raw_image(a.diff_out, ia.width, ia.height, ia.channels,
                        difference_image(ia, ib, a.absolute, a.scale), ia.channel_names);
      if (!a.heatmap.empty())
        write_image(a.heatmap, error_heatmap(r.flip.error, r.width, r.height), ImageMetadata{});
    }
    if (!a.json.empty()) write_text_file(a.json, to_json(a, r).dump(2) + "\n");
  } catch (const OutputError& e) {
    std::fprintf(stderr, "whitted: %s\n", e.what());
    return static_cast<int>(DiffStatus::kFileError);
  }
  return static_cast<int>(r.status);
}

}  // namespace whitted
