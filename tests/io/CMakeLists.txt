sagmill_add_gtest(test_io
  SOURCES test_atomic_file.cpp test_checkpoint_file.cpp test_config.cpp test_csv.cpp
          test_output_folder.cpp test_provenance.cpp test_vtk_writer.cpp
  DEPS sagmill::io
  LABELS unit)
