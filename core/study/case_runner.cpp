#include "study/case_runner.hpp"

#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "io/results_file.hpp"
#include "io/summary_json.hpp"
#include "io/toml_value.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "util/error.hpp"
#include "util/iso_time.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>

namespace shearbox
{
namespace fs = std::filesystem;

CaseFiles::CaseFiles(const fs::path& case_dir)
  : dir(case_dir), config(case_dir / "config.toml"), results(case_dir / "results.h5"),
    curves(case_dir / "curves.csv"), summary(case_dir / "summary.json"), checkpoint(case_dir / "checkpoint.h5"),
    record(case_dir / "status.toml"), log(case_dir / "log.txt"), description(case_dir / "case.toml")
{
}

std::string finished_case_mismatch(const CaseFiles& files, const ResolvedCase& wanted)
{
  std::vector<std::string> differ;
  if (!wanted.parameters)
    differ = {fmt::format("the study's configuration of it is invalid: {}", wanted.error)};
  else
    try
    {
      differ = differing_parameters(load_config(files.config), *wanted.parameters);
    }
    catch (const ConfigError& e)
    {
      differ = {fmt::format("its config.toml cannot be read: {}", e.what())};
    }
  if (differ.empty())
    return {};
  return fmt::format("{} holds a finished case of another configuration ({}); give the study another --out "
                     "directory, or remove that case's directory to run it again",
                     files.dir.string(), fmt::join(differ, "; "));
}

namespace
{
std::string case_description(const StudyCase& c)
{
  toml::table varied;
  for (const auto& [key, value] : c.varied)
    insert_value(varied, key, value);
  toml::table root{{"index", std::int64_t(c.index)}, {"name", c.name},           {"study", c.study},
                   {"case", c.case_name},            {"figure", c.figure},       {"panel_by", c.panel_by},
                   {"series_by", c.series_by},       {"varied", std::move(varied)}};
  std::ostringstream text;
  text << "# Which case of which study this directory holds (shearbox study; read by shearbox report).\n"
       << root << "\n";
  return text.str();
}
} // namespace

void describe_case(const StudyCase& c, const CaseFiles& files)
{
  const std::string text = case_description(c);
  std::ifstream in(files.description, std::ios::binary);
  if (in && std::string(std::istreambuf_iterator<char>(in), {}) == text)
    return;
  in.close();
  write_atomically(files.description, true, [&](const fs::path& temp) { write_text_file(temp, text); });
}

namespace
{
/// The directory is this case's, or new: anything else is refused before a file is touched.
void claim_directory(const StudyCase& c, const CaseFiles& files, const Parameters& parameters)
{
  fs::create_directories(files.dir);
  if (fs::exists(files.config))
  {
    const std::vector<std::string> differ = differing_parameters(load_config(files.config), parameters);
    if (!differ.empty())
      throw ConfigError(fmt::format("{} holds a case of another configuration ({}); give the study another "
                                    "--out directory, or remove that case's directory to run it again",
                                    files.dir.string(), fmt::join(differ, "; ")));
  }
  write_atomically(files.config, true, [&](const fs::path& temp)
                   { write_text_file(temp, "# The resolved configuration of this case (shearbox study).\n" + to_toml(parameters)); });
  describe_case(c, files);
}

std::unique_ptr<DirectShearProtocol> start_or_continue(const CaseFiles& files, const Parameters& parameters,
                                                       RunObserver& observer)
{
  if (fs::exists(files.checkpoint))
  {
    RunCheckpoint c = read_checkpoint(files.checkpoint);
    if (const auto differ = differing_parameters(c.parameters, parameters); !differ.empty())
      throw ConfigError(fmt::format("the checkpoint in {} is of another configuration ({})", files.dir.string(),
                                    fmt::join(differ, "; ")));
    c.parameters.set("solver.threads", parameters.value("solver.threads"));
    c.parameters.set("output.checkpoint_interval", parameters.value("output.checkpoint_interval"));
    observer.on_message(fmt::format("continuing from its checkpoint at step {}", c.state.step));
    return std::make_unique<DirectShearProtocol>(std::move(c), &observer);
  }
  return std::make_unique<DirectShearProtocol>(parameters, &observer);
}

CaseRecord failed(std::string why, double seconds)
{
  CaseRecord r;
  r.status = "failed";
  r.error = std::move(why);
  r.wall_seconds = seconds;
  return r;
}

CaseRecord written(const CaseFiles& files, CaseRecord r)
{
  r.finished = iso_time_now();
  write_case_record(files.record, r);
  return r;
}
} // namespace

CaseRecord run_case(const StudyCase& c, const Parameters& parameters, const CaseFiles& files, RunObserver& observer)
{
  claim_directory(c, files, parameters);
  const auto started = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  std::unique_ptr<DirectShearProtocol> test;
  try
  {
    test = start_or_continue(files, parameters, observer);
  }
  catch (const ResultsFileError& e) // a damaged checkpoint: say so, keep it for a look
  {
    return written(files, failed(fmt::format("cannot continue: {} (remove {} to run the case from its start, "
                                             "then --retry-failed)", e.what(), files.checkpoint.string()),
                                 seconds()));
  }
  catch (const ConfigError& e)
  {
    return written(files, failed(e.what(), seconds()));
  }
  const double interval = parameters.real("output.checkpoint_interval");
  auto last_checkpoint = std::chrono::steady_clock::now();
  auto save = [&](const DirectShearProtocol& t)
  {
    try
    {
      write_checkpoint(files.checkpoint, t.checkpoint());
    }
    catch (const ResultsFileError& e)
    {
      observer.on_message(fmt::format("warning: {} (the case goes on)", e.what()));
    }
  };
  if (interval > 0)
    test->set_chunk_callback(
      [&](const DirectShearProtocol& t)
      {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() < interval)
          return;
        save(t);
        last_checkpoint = std::chrono::steady_clock::now();
      });
  RunResult result;
  try
  {
    result = test->run();
  }
  catch (const std::exception& e) // diverged (SimulationError), out of memory, a fault of our own
  {
    return written(files, failed(e.what(), seconds()));
  }
  CaseRecord r;
  r.status = result.info.status == "complete" ? "complete" : "interrupted";
  r.wall_seconds = result.info.wall_seconds;
  r.particles = result.info.particle_count;
  r.steps = result.info.steps;
  r.warnings = result.info.warnings;
  r.summary = summarize_curve(result.curve);
  if (r.status != "complete")
  {
    save(*test); // continued by the next `shearbox study` of this directory
    return written(files, r);
  }
  if (!c.keep.snapshots)
    result.snapshots.clear();
  if (c.keep.results)
    write_results(files.results, result, true);
  if (c.keep.curves)
    write_curves_csv(files.curves, result.curve, true);
  write_atomically(files.summary, true, [&](const fs::path& temp) { write_text_file(temp, summary_json(result)); });
  r = written(files, r);
  std::error_code ec;
  fs::remove(files.checkpoint, ec);
  return r;
}

CaseRecord copy_case(const StudyCase& c, const Parameters& parameters, const CaseFiles& source, const CaseFiles& files)
{
  claim_directory(c, files, parameters);
  const std::optional<CaseRecord> record = read_case_record(source.record);
  if (!record || record->status != "complete")
    throw ResultsFileError(fmt::format("{} holds no complete case to copy", source.dir.string()));
  for (const auto& [from, to] : {std::pair{source.results, files.results}, std::pair{source.curves, files.curves},
                                 std::pair{source.summary, files.summary}})
  {
    std::error_code ec;
    fs::remove(to, ec);
    if (!fs::exists(from))
      continue;
    fs::create_hard_link(from, to, ec); // the files are never written again: one copy on disk
    if (ec && !fs::copy_file(from, to, ec))
      throw ResultsFileError(fmt::format("cannot copy {} to {}: {}", from.string(), to.string(), ec.message()));
  }
  std::ofstream(files.log, std::ios::app) << fmt::format("the same configuration as {}: its results are this case's\n",
                                                         source.dir.string());
  std::error_code ec;
  fs::remove(files.checkpoint, ec);
  return written(files, *record);
}
} // namespace shearbox
