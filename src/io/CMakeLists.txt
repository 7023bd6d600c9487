sagmill_add_module(io
  SOURCES atomic_file.cpp checkpoint_file.cpp config.cpp csv.cpp data_path.cpp provenance.cpp vtk_writer.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS tomlplusplus::tomlplusplus)
target_compile_definitions(sagmill_io PRIVATE SAGMILL_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
