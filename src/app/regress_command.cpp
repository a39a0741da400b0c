#include "app/regress_command.h"

#include "app/interrupt.h"
#include "app/stats_json.h"
#include "core/error.h"
#include "core/input_file.h"
#include "image/heatmap.h"
#include "image/image_io.h"
#include "lab/regress.h"
#include "lab/regress_report.h"

#include <fcntl.h>
#include <pthread.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

extern char** environ;

namespace whitted {

namespace fs = std::filesystem;

CLI::App* add_regress_command(CLI::App& app, RegressArgs& a) {
  CLI::App* cmd = app.add_subcommand(
      "regress", "Render a suite of scenes and compare each with its reference image");
  cmd->add_option("dir", a.dir, "Suite folder (scenes, NAME.regress.json sidecars, refs/)")
      ->required();
  cmd->add_flag("--update", a.update, "Rewrite the references of the selected scenes");
  cmd->add_option("--report", a.report, "HTML report (default: OUTPUT/report.html)");
  cmd->add_option("--filter", a.filter,
                  "Scene names to run: globs separated by ',', '-GLOB' excludes");
  cmd->add_option("--jobs", a.jobs, "Renders at once (each its own process)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--output-dir", a.output_dir,
                  "Where new renders, previews and logs go (default: regress-out)");
  cmd->add_option("--renderer", a.renderer,
                  "The whitted binary to render with (default: this one)");
  cmd->add_option("--timeout", a.timeout_s,
                  "Seconds a render may take before it is killed and its scene fails "
                  "(0: no limit)")
      ->check(CLI::Range(0.0, 1e7))
      ->capture_default_str();
  return cmd;
}

namespace {

std::string quoted(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) {
    const bool plain = !a.empty() && a.find_first_of(" \t\"'$\\*?;&|<>()") == std::string::npos;
    s += (s.empty() ? "" : " ") + (plain ? a : "'" + a + "'");
  }
  return s;
}

std::string this_binary() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "whitted" : p.string();
}

/// A file of the suite or of a render, only if it is a regular file (a FIFO
/// reference would block the comparison forever).
std::string read_text(const std::string& path) {
  return read_input_file(path);
}

/// A render's log: empty when there is none (the render could not start).
std::string read_log(const std::string& path) {
  try {
    return read_input_file(path);
  } catch (const InputError&) {
    return {};
  }
}

/// The last lines of a log, enough to say why a render failed.
std::string tail(const std::string& text, size_t lines = 6) {
  std::vector<std::string> all;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    out += all[i] + "\n";
  return out;
}

struct Job {
  std::vector<std::string> argv;
  std::string log;
  pid_t pid = -1;
  int status = 0;
  bool spawned = false;
  bool timed_out = false;
  int group_slot = -1;  ///< in the interrupt handler's list of child groups
};

/// Runs every job as a child process, `parallel` at once, stdout and stderr
/// into its log; each job's wait status is recorded. Each child leads its own
/// process group, registered with the interrupt handler, so that a timeout or
/// an interrupted regress stops the render and anything it started.
void run_jobs(std::vector<Job>& jobs, int parallel, double timeout_s) {
  using clock = std::chrono::steady_clock;
  std::map<pid_t, size_t> running;
  std::map<pid_t, clock::time_point> deadline;
  size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      Job& j = jobs[next];
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      posix_spawn_file_actions_addopen(&actions, 1, j.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
      // SIGINT and SIGTERM wait while the child starts and its group is
      // registered: one arriving in between would otherwise find the group
      // unregistered, and the render would outlive regress. The child starts
      // with the mask regress had.
      sigset_t interrupts, before;
      sigemptyset(&interrupts);
      sigaddset(&interrupts, SIGINT);
      sigaddset(&interrupts, SIGTERM);
      pthread_sigmask(SIG_BLOCK, &interrupts, &before);
      posix_spawnattr_t attr;
      posix_spawnattr_init(&attr);
      posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
      posix_spawnattr_setpgroup(&attr, 0);
      posix_spawnattr_setsigmask(&attr, &before);
      std::vector<char*> argv;
      for (std::string& a : j.argv) argv.push_back(a.data());
      argv.push_back(nullptr);
      const int rc = posix_spawnp(&j.pid, argv[0], &actions, &attr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&actions);
      posix_spawnattr_destroy(&attr);
      if (rc == 0) j.group_slot = register_child_group(j.pid);
      pthread_sigmask(SIG_SETMASK, &before, nullptr);  // a pending interrupt lands here
      if (rc == 0) {
        j.spawned = true;
        running[j.pid] = next;
        if (timeout_s > 0)
          deadline[j.pid] = clock::now() + std::chrono::duration_cast<clock::duration>(
                                               std::chrono::duration<double>(timeout_s));
      } else {
        std::ofstream(j.log) << "cannot start " << argv[0] << ": " << std::strerror(rc) << "\n";
      }
      ++next;
    }
    if (running.empty()) continue;
    int status = 0;
    pid_t done;
    if (timeout_s > 0) {
      // Poll so that deadlines are seen; 10 ms is nothing next to a render.
      done = waitpid(-1, &status, WNOHANG);
      if (done == 0) {
        const auto now = clock::now();
        for (auto& [pid, when] : deadline)
          if (now >= when && !jobs[running[pid]].timed_out) {
            jobs[running[pid]].timed_out = true;
            kill(-pid, SIGKILL);
          }
        const timespec pause{0, 10'000'000};
        nanosleep(&pause, nullptr);
        continue;
      }
    } else {
      done = waitpid(-1, &status, 0);
    }
    if (done < 0) break;
    const auto it = running.find(done);
    if (it == running.end()) continue;
    Job& j = jobs[it->second];
    j.status = status;
    kill(-done, SIGKILL);  // anything the render left running in its group
    release_child_group(j.group_slot);
    deadline.erase(done);
    running.erase(it);
  }
}

ImageData with_pixels(const ImageData& like, std::vector<float> pixels) {
  ImageData d = like;
  d.pixels = std::move(pixels);
  return d;
}

/// The linear RGB image as an sRGB PNG preview.
void write_preview(const std::string& path, const ImageData& img) {
  Film film(img.width, img.height);
  film.rgb = linear_rgb(img);
  write_image(path, film, ImageMetadata{});
}

}  // namespace

int run_regress(const RegressArgs& given) {
  RegressArgs args = given;
  // CTest runs `whitted regress` per scene; this is how `ctest -L render` updates.
  if (const char* env = std::getenv("WHITTED_TEST_UPDATE"); env && std::string(env) == "1")
    args.update = true;
  const std::vector<RegressCase> all = load_suite(args.dir);
  std::vector<RegressCase> cases;
  for (const RegressCase& c : all)
    if (filter_selects(args.filter, c.name)) cases.push_back(c);
  if (cases.empty())
    throw InputError(args.dir + ": no scene matches" +
                     (args.filter.empty() ? std::string() : " --filter '" + args.filter + "'"));
  const fs::path out =
      args.output_dir.empty() ? fs::path("regress-out") : fs::path(args.output_dir);
  for (const char* sub : {"new", "previews", "logs"}) fs::create_directories(out / sub);
  const fs::path refs = fs::path(args.dir) / "refs";
  const std::string renderer = args.renderer.empty() ? this_binary() : args.renderer;

  std::printf("[==========] Running %zu scene%s from %s\n", cases.size(),
              cases.size() == 1 ? "" : "s", args.dir.c_str());
  std::fflush(stdout);

  // Every render of every case is one job; they run in parallel processes.
  std::vector<Job> jobs;
  std::vector<size_t> first_job(cases.size());
  for (size_t i = 0; i < cases.size(); ++i) {
    const RegressCase& c = cases[i];
    first_job[i] = jobs.size();
    for (size_t v = 0; v <= c.exact_variants.size(); ++v) {
      const std::string stem = v == 0 ? c.name : c.name + ".exact-" + std::to_string(v);
      Job j;
      j.argv = {renderer,
                "render",
                c.scene,
                "-o",
                (out / "new" / (stem + ".exr")).string(),
                "--stats",
                (out / "new" / (stem + ".stats.json")).string(),
                "-q"};
      const std::vector<std::string>& extra = v == 0 ? c.render_args : c.exact_variants[v - 1];
      j.argv.insert(j.argv.end(), extra.begin(), extra.end());
      j.log = (out / "logs" / (stem + ".log")).string();
      fs::remove(out / "new" / (stem + ".exr"));
      jobs.push_back(std::move(j));
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  run_jobs(jobs, args.jobs, args.timeout_s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<RegressResult> results;
  for (size_t i = 0; i < cases.size(); ++i) {
    const RegressCase& c = cases[i];
    RegressResult r;
    r.test = c;
    const Job& main = jobs[first_job[i]];
    std::vector<std::string> shown = main.argv;
    shown[0] = "whitted";
    r.render_command = quoted(shown);
    r.update_command = quoted({"whitted", "regress", args.dir, "--filter", c.name, "--update"});
    r.new_image = (out / "new" / (c.name + ".exr")).string();
    r.ref_image = (refs / (c.name + ".exr")).string();
    std::printf("[ RUN      ] %s\n", c.name.c_str());

    auto render_failed = [&](const Job& j, const std::string& what) {
      const std::string log = tail(read_log(j.log));
      if (j.timed_out) {
        r.status = RegressStatus::kCrash;
        char buf[96];
        std::snprintf(buf, sizeof buf, " timed out after %g s (--timeout) and was killed",
                      args.timeout_s);
        r.detail = what + buf;
      } else if (!j.spawned || WIFSIGNALED(j.status) ||
                 (WIFEXITED(j.status) && WEXITSTATUS(j.status) == 1)) {
        r.status = RegressStatus::kCrash;
        r.detail = what + (WIFSIGNALED(j.status)
                               ? std::string(" killed by signal ") + strsignal(WTERMSIG(j.status))
                               : std::string(" failed (internal error)"));
      } else {
        r.status = RegressStatus::kNoOutput;
        r.detail = what + " wrote no image (exit " + std::to_string(WEXITSTATUS(j.status)) + ")";
      }
      r.log = log;
    };

    const bool main_ok = main.spawned && WIFEXITED(main.status) && WEXITSTATUS(main.status) == 0 &&
                         fs::exists(r.new_image);
    if (!main_ok) {
      render_failed(main, "render");
    } else
      try {
        const ImageData fresh = read_image(r.new_image);
        const ImageData now = with_pixels(fresh, round_to_half(fresh.pixels));
        r.new_png = (out / "previews" / (c.name + ".new.png")).string();
        write_preview(r.new_png, now);
        const nlohmann::json new_stats = nlohmann::json::parse(
            read_text((out / "new" / (c.name + ".stats.json")).string()), nullptr, false);
        const std::string ref_stats_path = (refs / (c.name + ".stats.json")).string();
        if (args.update) {
          // Only what should not change between runs: no timings.
          nlohmann::json kept = nlohmann::json::object();
          for (const char* key : {"scene", "image", "spp", "max_depth", "lights", "accel",
                                  "primitives", "plan", "rays", "hits", "deepest_depth"})
            if (new_stats.is_object() && new_stats.contains(key)) kept[key] = new_stats[key];
          const std::string stats_text = kept.dump(2) + "\n";
          // An unchanged reference is left alone (its file would differ only in DateTime).
          bool same = fs::exists(r.ref_image) && fs::exists(ref_stats_path) &&
                      read_text(ref_stats_path) == stats_text;
          if (same) {
            const ImageData old = read_image(r.ref_image);
            same = old.width == now.width && old.height == now.height &&
                   old.channels == now.channels && old.pixels == now.pixels;
          }
          if (same) {
            r.status = RegressStatus::kPassed;
            r.detail = "reference unchanged (--update)";
          } else {
            fs::create_directories(refs);
            write_raw_image(r.ref_image, now.width, now.height, now.channels, now.pixels,
                            now.channel_names, /*half=*/true);
            write_text_file(ref_stats_path, stats_text);
            r.status = RegressStatus::kUpdated;
            r.detail = "reference rewritten (--update)";
          }
        } else if (!fs::exists(r.ref_image)) {
          r.status = RegressStatus::kNoReference;
          r.detail = "no reference " + r.ref_image + "; create it with --update";
        } else {
          const ImageData ref = read_image(r.ref_image);
          r.diff = diff_images(ref, now, c.thresholds);
          r.diff_command = quoted({"whitted", "diff", r.ref_image, r.new_image, "--fail",
                                   std::to_string(c.thresholds.fail), "--failpercent",
                                   std::to_string(c.thresholds.fail_percent)});
          r.ref_png = (out / "previews" / (c.name + ".ref.png")).string();
          write_preview(r.ref_png, ref);
          if (r.diff.status == DiffStatus::kSizeMismatch) {
            r.status = RegressStatus::kFailed;
            r.detail = r.diff.message;
          } else {
            r.diff_png = (out / "previews" / (c.name + ".diff.png")).string();
            ImageData rgb_ref = with_pixels(ref, linear_rgb(ref));
            ImageData rgb_now = with_pixels(now, linear_rgb(now));
            rgb_ref.channels = rgb_now.channels = 3;
            write_raw_image(r.diff_png, ref.width, ref.height, 3,
                            difference_image(rgb_ref, rgb_now, true, 16.f), {"R", "G", "B"});
            r.heatmap_png = (out / "previews" / (c.name + ".flip.png")).string();
            write_image(r.heatmap_png, error_heatmap(r.diff.flip.error, ref.width, ref.height),
                        ImageMetadata{});
            const bool failed = r.diff.status == DiffStatus::kFail;
            r.status = failed ? RegressStatus::kFailed : RegressStatus::kPassed;
            char buf[256];
            std::snprintf(
                buf, sizeof buf, "%s: max error %.4g @ (%d, %d), %llu pixels (%.3g%%) over %g",
                status_word(r.diff.status), r.diff.max_error, r.diff.max_x, r.diff.max_y,
                static_cast<unsigned long long>(r.diff.nfail),
                r.diff.pixels ? 100.0 * double(r.diff.nfail) / double(r.diff.pixels) : 0.0,
                c.thresholds.fail);
            r.detail = buf;
          }
          if (fs::exists(ref_stats_path)) {
            const nlohmann::json ref_stats =
                nlohmann::json::parse(read_text(ref_stats_path), nullptr, false);
            r.why = explain_stats(ref_stats, new_stats);
            if (r.why.empty() && r.diff.max_error > 0.0)
              r.why.push_back(
                  "same ray and hit counts as the reference: the change is in shading (materials, "
                  "lights, textures), not in what the rays hit");
          }
        }
        // Exact variants must reproduce the main render bit for bit.
        for (size_t v = 0; v < c.exact_variants.size(); ++v) {
          const Job& j = jobs[first_job[i] + 1 + v];
          const std::string path =
              (out / "new" / (c.name + ".exact-" + std::to_string(v + 1) + ".exr")).string();
          const std::string label = "exact variant (" + c.exact_labels[v] + ")";
          if (!(j.spawned && WIFEXITED(j.status) && WEXITSTATUS(j.status) == 0 &&
                fs::exists(path))) {
            render_failed(j, label);
            break;
          }
          DiffThresholds exact;
          exact.fail = 0.0;
          exact.warn = 0.0;
          const DiffReport d = diff_images(fresh, read_image(path), exact);
          if (d.status != DiffStatus::kPass) {
            r.status = RegressStatus::kFailed;
            char buf[200];
            std::snprintf(buf, sizeof buf,
                          "; %s differs from the main render: max error %.4g, %llu pixels",
                          label.c_str(), d.max_error, static_cast<unsigned long long>(d.nfail));
            r.detail += buf;
          } else {
            r.why.push_back(label + ": identical");
          }
        }
      } catch (const std::exception& e) {
        // An unreadable or absurd reference (or render) fails this scene only;
        // the rest of the suite runs and the report is written.
        r.status = RegressStatus::kFailed;
        r.detail = std::string("cannot compare: ") + e.what();
      }
    r.seconds = seconds;
    const bool good = r.status == RegressStatus::kPassed || r.status == RegressStatus::kUpdated;
    std::printf("%s %s: %s\n",
                good ? (r.status == RegressStatus::kUpdated ? "[  UPDATED ]" : "[       OK ]")
                     : "[  FAILED  ]",
                c.name.c_str(), r.detail.c_str());
    for (const std::string& w : r.why) std::printf("             %s\n", w.c_str());
    if (!good) std::printf("             to reproduce: %s\n", r.render_command.c_str());
    std::fflush(stdout);
    results.push_back(std::move(r));
  }

  sort_failures_first(results);
  const std::string report = args.report.empty() ? (out / "report.html").string() : args.report;
  write_text_file(report, regress_report_html(args.dir, results));

  size_t bad = 0;
  for (const RegressResult& r : results)
    bad += r.status != RegressStatus::kPassed && r.status != RegressStatus::kUpdated;
  std::printf("[==========] %zu scene%s ran (%.1f s).\n", results.size(),
              results.size() == 1 ? "" : "s", seconds);
  std::printf("[  PASSED  ] %zu scene%s.\n", results.size() - bad,
              results.size() - bad == 1 ? "" : "s");
  if (bad) {
    std::printf("[  FAILED  ] %zu scene%s, listed below:\n", bad, bad == 1 ? "" : "s");
    for (const RegressResult& r : results)
      if (r.status != RegressStatus::kPassed && r.status != RegressStatus::kUpdated)
        std::printf("[  FAILED  ] %s (%s)\n", r.test.name.c_str(), status_word(r.status));
    std::printf("To accept the new images: %s\n",
                quoted({"whitted", "regress", args.dir, "--update"}).c_str());
  }
  std::printf("report: %s\n", report.c_str());
  return bad ? 1 : 0;
}

}  // namespace whitted
