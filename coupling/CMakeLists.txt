# What joins the engines: scenes, sweeps, fits, predictions, comparisons, the command line.
add_library(rheoband_coupling
  scene.cpp
  scene_keys.cpp
  particle_scene.cpp
  shear_summary.cpp
  steady_state.cpp
  flowcurve.cpp
  ensemble.cpp
  surface_data.cpp
  surface_sweep.cpp
  hdf5_output.cpp
  summary.cpp
  output_folder.cpp
)
# The default scenes are the example files, compiled in (one source; coupling/default_scenes.hpp).
file(READ ${PROJECT_SOURCE_DIR}/examples/shear_default.toml RHEOBAND_SHEAR_DEFAULT_SCENE)
file(READ ${PROJECT_SOURCE_DIR}/examples/pipeline_default.toml RHEOBAND_PIPELINE_DEFAULT_SCENE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/examples/shear_default.toml ${PROJECT_SOURCE_DIR}/examples/pipeline_default.toml)
configure_file(default_scenes.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scenes.cpp @ONLY)
target_sources(rheoband_coupling PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_scenes.cpp)
target_include_directories(rheoband_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rheoband_coupling PUBLIC rheoband_particle rheoband_continuum
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Eigen3::Eigen fmt::fmt
  PRIVATE rheoband_warnings HDF5::HDF5 OpenMP::OpenMP_CXX)

add_executable(rheoband cli/main.cpp cli/cmd_shear.cpp cli/cmd_flowcurve.cpp cli/cmd_surface.cpp)
# The validation suite against the paper (coupling/validate.cpp) and `rheoband validate`.
target_sources(rheoband_coupling PRIVATE validate.cpp paper_campaign.cpp paper_checks.cpp)
target_sources(rheoband PRIVATE cli/cmd_validate.cpp)
target_link_libraries(rheoband PRIVATE rheoband_coupling CLI11::CLI11 OpenMP::OpenMP_CXX rheoband_warnings)

# Constitutive fits of flow curves (coupling/fit*.cpp) and `rheoband fit`.
target_sources(rheoband_coupling PRIVATE fit.cpp fit_models.cpp)
target_sources(rheoband PRIVATE cli/cmd_fit.cpp)

# Continuum prediction (coupling/continuum_scene.cpp) and `rheoband predict`.
target_sources(rheoband_coupling PRIVATE continuum_scene.cpp continuum_prediction.cpp)
target_sources(rheoband PRIVATE cli/cmd_predict.cpp)
target_link_libraries(rheoband PRIVATE HDF5::HDF5)

# Observables on existing LAMMPS dumps: `rheoband analyze`.
if(RHEOBAND_OBSERVABLES)
  target_sources(rheoband_coupling PRIVATE band.cpp band_fraction.cpp pipeline.cpp)
  target_compile_definitions(rheoband_coupling PRIVATE RHEOBAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_sources(rheoband PRIVATE cli/cmd_analyze.cpp cli/cmd_band.cpp cli/cmd_pipeline.cpp cli/cmd_compare.cpp)
  target_compile_definitions(rheoband PRIVATE RHEOBAND_HAVE_ANALYZE)
endif()
