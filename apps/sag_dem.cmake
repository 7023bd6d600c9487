sagmill_add_app(sag_dem SOURCES sag_dem.cpp DEPS sagmill::dem sagmill_app_common)
# The PNG snapshot is drawn by scripts/plot_dem.py (Debian's python3-matplotlib); the
# environment variable SAGMILL_PLOT_DEM points elsewhere.
target_compile_definitions(sag_dem PRIVATE SAGMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
