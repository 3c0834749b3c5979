# The jobs the commands run (one tracking run, the benchmark, ...) from
# files, and, later, grids of them (ARCHITECTURE.md: experiment). It reads
# and writes through io, tracks with tracker and renders the benchmark's
# synthetic scenes with synth.
conetrack_module(experiment
  SOURCES resources.cc output_files.cc overlay.cc run_settings.cc track_job.cc bench.cc
          synth_job.cc evaluation_job.cc demo_job.cc labelled_images.cc likelihood_training_job.cc
          failure_training_job.cc
  DEPS conetrack::tracker conetrack::reinit conetrack::eval conetrack::io conetrack::synth conetrack::mocap
       conetrack::likelihood conetrack::prior conetrack::image conetrack::camera conetrack::body
       conetrack::core conetrack_opencv nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_definitions(conetrack_experiment PRIVATE
  CONETRACK_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  CONETRACK_PRIORS_DIR="${PROJECT_SOURCE_DIR}/priors"
  CONETRACK_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
