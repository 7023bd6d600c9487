# With SAGMILL_FUZZ the TOML parser is compiled into io from its headers, so that the fuzzer
# sees (and the sanitizers check) its code too; Debian's shared library is not instrumented.
set(_io_toml tomlplusplus::tomlplusplus)
if(SAGMILL_FUZZ)
  set(_io_toml "")
endif()
sagmill_add_module(io
  SOURCES atomic_file.cpp checkpoint_file.cpp config.cpp csv.cpp data_path.cpp input_files.cpp
          output_folder.cpp provenance.cpp vtk_writer.cpp
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${_io_toml})
if(SAGMILL_FUZZ)
  target_include_directories(sagmill_io PRIVATE
    $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(sagmill_io PRIVATE TOML_HEADER_ONLY=1)
endif()
target_compile_definitions(sagmill_io PRIVATE SAGMILL_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
