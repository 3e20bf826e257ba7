# prism_core: the one library the command line, the tests and the benchmarks link.
add_library(prism_core STATIC
  util/error.cpp
  util/atomic_file.cpp
  util/memory.cpp
  spectrum/data/cie_tables.cpp
  spectrum/data/optical_constants.cpp
  spectrum/data/lamp_tables.cpp
  spectrum/wavelength_range.cpp
  spectrum/spectrum.cpp
  spectrum/cie.cpp
  spectrum/color_space.cpp
  spectrum/rgb_to_spectrum.cpp
  spectrum/named_spectra.cpp
  spectrum/spectrum_io.cpp
  spectrum/wavelength_sampling.cpp
  geometry/transform.cpp
  material/fresnel.cpp
  material/trowbridge_reitz.cpp
  material/diffuse.cpp
  material/conductor.cpp
  material/dielectric.cpp
  material/coated_diffuse.cpp
  material/coated_conductor.cpp
  geometry/embree_scene.cpp
  scene/tokenizer.cpp
  scene/parameters.cpp
  scene/parser.cpp
  scene/ply.cpp
  scene/obj.cpp
  film/image.cpp
  film/image_io.cpp
  film/film.cpp
  camera/camera.cpp
  light/light.cpp
  scene/render_scene.cpp
  scene/scene_builder.cpp
  integrator/integrator.cpp
  integrator/eye_path.cpp
  integrator/photon_kernel.cpp
  integrator/photon_settings.cpp
  integrator/photon_tracer.cpp
  integrator/path_integrator.cpp
  integrator/sppm_integrator.cpp
  integrator/photon_map_integrator.cpp
)
target_include_directories(prism_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prism_core
  PUBLIC prism_options fmt::fmt embree TBB::tbb
  PRIVATE OpenEXR::OpenEXR PNG::PNG tinyobjloader::tinyobjloader)

add_executable(prism
  cli/main.cpp
  cli/color_command.cpp
  cli/demo_command.cpp
  cli/render_command.cpp
  cli/compare_command.cpp
)
target_link_libraries(prism PRIVATE prism_core CLI11::CLI11)
# The binary lands at build/prism, where scripts/demo and the CLI tests look for it.
set_target_properties(prism PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
