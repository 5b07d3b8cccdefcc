// `semrec show-prior FILE --out DIR`: per transition a PNG with the polar
// plot of φ and the Wulff shape in a vertical plane, and a table of costs.
// For an object prior (.vdb) three slices of its volume (priors/object_prior_plot.h).
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/command.h"
#include "engine/core/label_set.h"
#include "priors/object_prior_io.h"
#include "priors/object_prior_mesh.h"
#include "priors/object_prior_plot.h"
#include "priors/prior_plot.h"
#include "priors/prior_set.h"

namespace semrec::app {
namespace {

struct ShowPriorCommandOptions {
  std::string prior;   // prior file
  std::string out;     // PNG folder
  std::string labels;  // label set file naming the labels (else the file's training labels)
  PriorPlotOptions plot;
};

void RunShowObjectPrior(const ShowPriorCommandOptions& o) {
  const ObjectPrior prior = LoadObjectPrior(o.prior);
  ObjectPriorPlotOptions plot;
  plot.out_dir = o.out;
  const auto files = DrawObjectPriorSlices(prior, plot);
  fmt::print("{}", FormatObjectPriorSummary(prior));
  fmt::print("{} slices written to {}\n", files.size(), o.out);
}

void RunShowPrior(const ShowPriorCommandOptions& o) {
  if (std::filesystem::path(o.prior).extension() == ".vdb") return RunShowObjectPrior(o);
  const PriorSet priors = ReadPriorFile(o.prior);
  std::vector<std::string> names;
  if (!o.labels.empty()) {
    const LabelSet labels = LabelSet::Load(o.labels);
    for (const auto& l : labels.labels()) names.push_back(l.name);
  } else {
    names = ReadPriorLabelNames(o.prior);
  }
  if (!names.empty() && static_cast<int>(names.size()) != priors.num_labels())
    names.clear();  // the table and files then use label numbers
  PriorPlotOptions plot = o.plot;
  plot.out_dir = o.out;
  const auto files = DrawPriorPlots(priors, names, plot);
  fmt::print("{}", DescribePrior(priors, names, plot.up_axis));
  fmt::print("{} plots written to {}\n", files.size(), o.out);
}

}  // namespace

void AddShowPriorCommand(CLI::App& app, Commands& commands) {
  auto opts = std::make_shared<ShowPriorCommandOptions>();
  CLI::App* sub = app.add_subcommand("show-prior", "Draw the polar plot of phi and the Wulff shape per transition");
  sub->add_option("prior", opts->prior, "Prior file (JSON, or .vdb object prior)")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", opts->out, "Output folder for the PNGs")->required();
  sub->add_option("--labels", opts->labels, "Label set file naming the labels")->check(CLI::ExistingFile);
  sub->add_option("--up-axis", opts->plot.up_axis, "World axis that points up")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  sub->add_option("--panel-px", opts->plot.panel_px, "Side of each panel, pixels")->capture_default_str();
  commands.Add(sub, [opts] { RunShowPrior(*opts); });
}

}  // namespace semrec::app
