conetrack_module(core
  SOURCES error.cc random.cc logging.cc progress.cc rotation.cc math.cc data_path.cc memory.cc options.cc
  DEPS Eigen3::Eigen spdlog::spdlog fmt::fmt Boost::headers)
target_compile_definitions(conetrack_core PRIVATE
  CONETRACK_DEFAULT_DATA="${CONETRACK_DEFAULT_DATA}"
  CONETRACK_VERSION="${PROJECT_VERSION}")
