// The pictures that end a run: a Scene made from a run's results in memory, and the views
// `lumen run` writes beside its other outputs (view-model.png, view-external.png,
// view-internal.png) through the same calls as `lumen render`.
#ifndef lumenRunViews_h
#define lumenRunViews_h

#include "lumenPipeline.h"
#include "lumenScene.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace lumen
{
namespace rendering
{

/// The scene of a run: its surface, model copy, textured surface and texture, path and volume.
SceneData SceneFromRun(const pipeline::RunResult& result);

/// Where the run's internal view looks from: a tenth of the way along the path (inside the
/// esophagus on the phantom).
constexpr double RunViewFraction = 0.1;

/// The run's surface coverage (coverage.json: one way, back, both ways, after visiting the unseen
/// patches; ray cast, no display needed) and its unfolded view (view-unfolded.png: the wall
/// laid flat along the path, one row per path sample, one column per degree around it, unseen
/// wall tinted red), written into `folder`, with a line saying what each is.
std::vector<std::pair<std::string, std::string>> WriteRunCoverage(
  const pipeline::RunResult& result, const std::filesystem::path& folder,
  const Progress& progress = {});

/// Writes view-model.png, view-external.png and view-internal.png (width x height) into
/// `folder`, with a line saying what each is. Throws lumen::Error when there is no X display.
std::vector<std::pair<std::string, std::string>> WriteRunViews(const pipeline::RunResult& result,
  const std::filesystem::path& folder, int width = 1024, int height = 768);

} // namespace rendering
} // namespace lumen

#endif
