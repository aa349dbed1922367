# emvlio_render: OSMesa off-screen snapshots, textured-mesh cameras, PNG, JPEG. Nothing of ours.
# OSMesa's GL headers stay in the .cpp files (tools/check_layering.sh checks the headers).
emvlio_add_library(emvlio_render
  SOURCES
    colormap.cpp demo_scene.cpp gl_util.cpp offscreen_context.cpp overlay.cpp png.cpp
    point_splat.cpp scene.cpp snapshot_geometry.cpp snapshot_renderer.cpp view_camera.cpp
    lens.cpp lens_remap.cpp mesh_renderer.cpp feature_overlay.cpp jpeg.cpp image_resize.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA PNG::PNG JPEG::JPEG Threads::Threads)

# emvlio_export: scene -> glb2/plyb/ply/obj (assimp exporters only) and pcd (our own header).
emvlio_add_library(emvlio_export
  SOURCES mesh_export.cpp pcd_export.cpp
  PUBLIC emvlio_render
  PRIVATE assimp::assimp)
