#pragma once
// Scene -> mesh files in memory (target emvlio_export): the map as points with vertex colours
// (by height as in the snapshots, or the scene's own colours) and the trajectory as a line
// strip (ground truth as a second one). glb2/plyb/ply/obj go through assimp's exporter; pcd is
// written here (x y z rgb). Only exporters are used: nothing here loads a
// user-supplied mesh (assimp's importers have a long CVE history).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "render/image.hpp"  // RenderError
#include "render/scene.hpp"

namespace emvlio::render {

enum class ExportFormat { kGlb2, kPlyBinary, kPly, kObj, kPcd };
inline const ChoiceNames<ExportFormat> kExportFormatNames = {
    {"glb", ExportFormat::kGlb2}, {"plyb", ExportFormat::kPlyBinary},
    {"ply", ExportFormat::kPly}, {"obj", ExportFormat::kObj}, {"pcd", ExportFormat::kPcd}};

// "glb" | "glb2" | "plyb" | "ply" | "obj" | "pcd"; throws RenderError otherwise.
ExportFormat parse_export_format(std::string_view name);
std::string file_extension(ExportFormat format);  // ".glb", ".ply", ".obj", ".pcd"
std::string mime_type(ExportFormat format);       // for HTTP responses

struct ExportedFile {
  std::vector<std::uint8_t> bytes;
  // obj writes its materials to a second file (<name>.mtl); empty for the other formats.
  std::vector<std::uint8_t> mtl_bytes;
};

// Applies params.max_display_points and colours as render_snapshot does. Throws RenderError.
ExportedFile export_scene(const Scene& scene, ExportFormat format,
                          const RenderParams& params = {});

}  // namespace emvlio::render
