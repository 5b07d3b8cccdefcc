// `semrec eval --gt GT --result R.vdb [--json OUT]`: metrics of a result volume
// against ground truth (engine/eval/eval.h, docs/evaluation.md);
// `semrec eval --result R.vdb --views DATASET`: reproj_miou alone, for photos
// with label images and no 3D ground truth.
#include <memory>

#include <fmt/format.h>

#include "apps/command.h"
#include "engine/eval/eval.h"
#include "mvs/sfm/scene_frame.h"

namespace semrec::app {

void AddEvalCommand(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand("eval", "Evaluate a result volume against ground truth");
  sub->add_option("--gt", o->gt,
                  "GT: synthetic dataset folder or .vdb volume (may be left out with --views: "
                  "reproj_miou only)");
  sub->add_option("--result", o->result, "Result volume (.vdb)")->required();
  sub->add_option("--json", o->json_out, "Write the metrics as JSON to FILE");
  sub->add_option("--tau", o->tau_m, "Distance threshold in metres (0 = 2 GT voxels)")->capture_default_str();
  sub->add_option("--views", o->reproj.views,
                  "reproj_miou: render the result into this dataset's views (any dataset semrec reads)");
  sub->add_option("--views-labels", o->reproj.labels_dir,
                  "Folder of the views' label PNGs <image stem>.png (default: the dataset's labels/, "
                  "or ../labels beside a COLMAP model)");
  sub->add_option("--views-label-map", o->reproj.label_map,
                  "Label set JSON whose \"external\" list maps label-image ids to label names, sky "
                  "or ignore (default: the views dataset's label set)");
  sub->add_option("--views-renders", o->reproj.renders_dir,
                  "Also write each view's render as DIR/<image name>.png in the result's label colours");
  sub->add_option("--views-every", o->reproj.view_stride, "Evaluate every N-th view")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  auto views_frame = std::make_shared<std::string>();
  sub->add_option("--views-frame", *views_frame,
                  "scene_frame.json whose aligned_from_input maps the views' world into the result's "
                  "(a photo workspace's dataset/scene_frame.json, to render into the original cameras)");
  commands.Add(sub, [o, views_frame] {
    if (!views_frame->empty()) o->reproj.result_from_views = ReadAlignedFromInput(*views_frame);
    const EvalReport r = RunEval(*o);
    fmt::print("{}", FormatEvalTable(r));
  });
}

}  // namespace semrec::app
